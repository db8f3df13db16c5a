#include "rigcal/pose/model_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "planar_pnp.h"
#include "rigcal/util/error.h"
#include "rigcal/util/parallel.h"

namespace rigcal {
namespace {

using ViewKey = std::pair<std::string, int>;  // frame id, board id

// Sum of squared residuals (px^2) and corner count of one held-out view.
struct ViewError {
  double sum_squares = 0.0;
  int corners = 0;
};

// Localises every board view of `heldout` under `camera` (intrinsics fixed) and
// records its residuals in `errors`; views that cannot be localised are left out.
void EvaluateHeldOut(const Camera& camera, const CameraObservations& heldout, int min_corners,
                     std::map<ViewKey, ViewError>* errors) {
  for (const FrameObservations& frame : heldout.frames) {
    for (const BoardObservation& board : frame.result.boards) {
      if (board.NumCorners() < min_corners) continue;
      Rigid3 T;
      Eigen::VectorXd residuals;
      if (!internal::PlanarPnp(camera, board.corners, &T) ||
          !internal::RefinePose(camera, board.corners, {}, 50, &T) ||
          !internal::ResidualsAndJacobian(camera, board.corners, T, &residuals, nullptr)) {
        continue;
      }
      (*errors)[{frame.frame_id, board.board_id}] = {residuals.squaredNorm(), board.NumCorners()};
    }
  }
}

std::string Px(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g px", value);
  return text;
}

}  // namespace

std::vector<CameraModelId> DefaultModelCandidates() {
  return {CameraModelId::kDoubleSphere,       CameraModelId::kExtendedUnified,
          CameraModelId::kPinholeRadtan,      CameraModelId::kPinholeEquidistant,
          CameraModelId::kPinholeRadtan5,     CameraModelId::kPinholeRational};
}

ModelSelectionResult SelectCameraModel(const CameraObservations& observations,
                                       const IntrinsicsCalibrationOptions& intrinsics_options,
                                       const ModelSelectionOptions& options) {
  RIGCAL_CHECK_GE(options.folds, 2);
  RIGCAL_CHECK(!options.candidates.empty());
  ModelSelectionResult result;
  result.chosen = options.fallback;
  const int num_frames = static_cast<int>(observations.frames.size());
  if (num_frames < std::max(options.min_frames, options.folds)) {
    result.summary = std::to_string(num_frames) + " frames are too few to cross-validate (" +
                     std::to_string(options.min_frames) + " needed): " +
                     CameraModelName(options.fallback) + " is used";
    return result;
  }
  IntrinsicsCalibrationOptions fold_options = intrinsics_options;
  fold_options.compute_covariance = false;
  std::vector<CameraObservations> train(options.folds), heldout(options.folds);
  for (int f = 0; f < options.folds; ++f) {
    train[f].camera_name = heldout[f].camera_name = observations.camera_name;
    train[f].width = heldout[f].width = observations.width;
    train[f].height = heldout[f].height = observations.height;
  }
  for (int k = 0; k < num_frames; ++k) {
    for (int f = 0; f < options.folds; ++f) {
      (k % options.folds == f ? heldout[f] : train[f]).frames.push_back(observations.frames[k]);
    }
  }
  std::vector<std::map<ViewKey, ViewError>> errors(options.candidates.size());
  result.candidates.resize(options.candidates.size());
  ParallelFor(static_cast<int>(options.candidates.size()), options.num_threads, [&](int m) {
    ModelCandidateResult& c = result.candidates[m];
    c.model = options.candidates[m];
    c.num_params = CameraModelNumParams(c.model);
    const IntrinsicsCalibrationResult all = CalibrateIntrinsics(c.model, observations, fold_options);
    if (!all.success) {
      c.verdict = "failed: " + all.message;
      return;
    }
    c.rms_px = all.rms_px;
    c.fitted = true;
    IntrinsicsCalibrationOptions warm = fold_options;
    warm.initial_camera = all.camera;
    for (int f = 0; f < options.folds; ++f) {
      const IntrinsicsCalibrationResult r = CalibrateIntrinsics(c.model, train[f], warm);
      if (!r.success) {
        c.fitted = false;
        c.verdict = "failed on fold " + std::to_string(f + 1) + ": " + r.message;
        return;
      }
      EvaluateHeldOut(r.camera, heldout[f], intrinsics_options.min_corners_per_frame, &errors[m]);
    }
  });
  // A candidate that cannot localise held-out views others do (corners beyond its field
  // of view, say) is rejected for it: scoring it on the views it manages would favour it.
  size_t most_views = 0;
  for (size_t m = 0; m < result.candidates.size(); ++m) {
    if (result.candidates[m].fitted) most_views = std::max(most_views, errors[m].size());
  }
  std::vector<bool> covered(result.candidates.size(), false);
  for (size_t m = 0; m < result.candidates.size(); ++m) {
    ModelCandidateResult& c = result.candidates[m];
    if (!c.fitted) continue;
    covered[m] = errors[m].size() >= 0.98 * most_views;
    if (!covered[m]) {
      c.verdict = "rejected: localises " + std::to_string(errors[m].size()) + " of the " +
                  std::to_string(most_views) +
                  " held-out board views another model localises (corners outside its field "
                  "of view?)";
    }
  }
  // The views every remaining candidate localised: the scores compare the same corners.
  std::set<ViewKey> common;
  bool first = true;
  for (size_t m = 0; m < result.candidates.size(); ++m) {
    if (!covered[m]) continue;
    std::set<ViewKey> keys;
    for (const auto& [key, e] : errors[m]) keys.insert(key);
    if (first) {
      common = std::move(keys);
      first = false;
    } else {
      std::set<ViewKey> both;
      std::set_intersection(common.begin(), common.end(), keys.begin(), keys.end(),
                            std::inserter(both, both.begin()));
      common = std::move(both);
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (size_t m = 0; m < result.candidates.size(); ++m) {
    ModelCandidateResult& c = result.candidates[m];
    if (!covered[m]) continue;
    double sum = 0.0;
    int corners = 0;
    for (const ViewKey& key : common) {
      sum += errors[m].at(key).sum_squares;
      corners += errors[m].at(key).corners;
    }
    if (corners == 0) continue;
    c.heldout_rms_px = std::sqrt(sum / corners);
    c.heldout_corners = corners;
    best = std::min(best, c.heldout_rms_px);
  }
  if (!std::isfinite(best)) {
    result.summary = "no candidate model could be fitted and cross-validated: " +
                     CameraModelName(options.fallback) + " is used";
    return result;
  }
  const double limit = best * (1.0 + options.tolerance);
  const ModelCandidateResult* chosen = nullptr;
  for (const ModelCandidateResult& c : result.candidates) {
    if (c.heldout_rms_px < 0.0 || c.heldout_rms_px > limit) continue;
    if (chosen == nullptr || c.num_params < chosen->num_params ||
        (c.num_params == chosen->num_params && c.heldout_rms_px < chosen->heldout_rms_px)) {
      chosen = &c;
    }
  }
  RIGCAL_CHECK(chosen != nullptr);
  result.cross_validated = true;
  result.chosen = chosen->model;
  char tolerance[32];
  std::snprintf(tolerance, sizeof(tolerance), "%.0f%%", 100.0 * options.tolerance);
  for (size_t m = 0; m < result.candidates.size(); ++m) {
    ModelCandidateResult& c = result.candidates[m];
    if (!covered[m]) continue;
    if (c.heldout_rms_px < 0.0) {
      c.verdict = "failed: no held-out view localised";
    } else if (&c == chosen) {
      c.verdict = "chosen";
    } else if (c.heldout_rms_px > limit) {
      char ratio[32];
      std::snprintf(ratio, sizeof(ratio), "%.3g", c.heldout_rms_px / best);
      c.verdict = "rejected: held-out RMS " + Px(c.heldout_rms_px) + " is " + ratio +
                  "x the best's " + Px(best) + " (more than " + tolerance + " above it)";
    } else {
      c.verdict = "not needed: within " + std::string(tolerance) + " of the best, but " +
                  (c.num_params > chosen->num_params
                       ? std::to_string(c.num_params) + " parameters against " +
                             std::to_string(chosen->num_params)
                       : std::string("a higher held-out RMS at as many parameters"));
    }
  }
  result.summary = CameraModelName(chosen->model) + ": the simplest model whose held-out RMS (" +
                   Px(chosen->heldout_rms_px) + " over " + std::to_string(chosen->heldout_corners) +
                   " corners, " + std::to_string(options.folds) +
                   "-fold cross-validation by frame) is within " + tolerance + " of the best (" +
                   Px(best) + ")";
  return result;
}

}  // namespace rigcal
