#include "pair_models.h"

#include "trust_gates.h"

#include <algorithm>
#include <limits>
#include <cstdio>
#include <map>
#include <set>

#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_xb.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/rig/rig_bundle_adjustment.h"
#include "rigcal/uncertainty/table1_prediction.h"
#include "rigcal/util/parallel.h"
#include "rigcal/util/option_names.h"

namespace rigcal::internal {
namespace {

// Frames (ids) in which camera `c` has a usable pose of each board.
std::map<int, std::set<std::string>> UsableFramesByBoard(const CameraBoardPoses& c) {
  std::map<int, std::set<std::string>> frames;
  for (const BoardPose& p : c.poses) {
    if (p.IsUsable()) frames[p.board_id].insert(p.frame_id);
  }
  return frames;
}

struct BoardPair {
  int board_a = -1, board_b = -1;
  int num_frames = 0;  // frames in which a sees board_a and b sees board_b
};

int CountCommon(const std::set<std::string>& x, const std::set<std::string>& y);

// The boards (camera a's, camera b's) with the most frames seen by both;
// with `different_boards` only pairs of two different boards (Model B).
BoardPair BestBoardPair(const CameraBoardPoses& a, const CameraBoardPoses& b,
                        bool different_boards);

int CountCommon(const std::set<std::string>& x, const std::set<std::string>& y) {
  int n = 0;
  for (const auto& f : x) n += y.count(f) > 0;
  return n;
}

ModelStatus StatusOf(const EstimationResult& e) {
  switch (e.status) {
    case EstimationStatus::kOk:
      return ModelStatus::kOk;
    case EstimationStatus::kUnobservable:
      return ModelStatus::kUnobservable;
    case EstimationStatus::kFailed:
      return ModelStatus::kFailed;
  }
  return ModelStatus::kFailed;
}

// The reason line of an unusable estimate: its diagnosis and advice.
std::string ReasonOf(const EstimationResult& e) {
  std::string r;
  for (const auto& d : e.observability.directions) r += (r.empty() ? "" : "; ") + d;
  if (r.empty()) r = e.message;
  if (!e.observability.advice.empty()) r += ". " + e.observability.advice;
  return r;
}

BoardPair BestBoardPair(const CameraBoardPoses& a, const CameraBoardPoses& b,
                        bool different_boards) {
  const auto fa = UsableFramesByBoard(a), fb = UsableFramesByBoard(b);
  BoardPair best;
  for (const auto& [p, frames_p] : fa) {
    for (const auto& [q, frames_q] : fb) {
      if (different_boards && p == q) continue;
      const int n = CountCommon(frames_p, frames_q);
      if (n > best.num_frames) best = {p, q, n};
    }
  }
  return best;
}

// Minimum number of measurements each model needs before it is attempted.
constexpr int kMinPosePairs = 1;
constexpr int kMinPosePairsB = 2;

// Pixel-level maximum likelihood for Models A (kIndependent: a board pose per
// frame) and B (kRigid: static boards, the board-to-board transform an
// unknown): a joint bundle adjustment over both cameras' corners, started
// from the pose-level estimate, with the intrinsics refined when they were
// calibrated. Its covariance accounts for the intrinsics' uncertainty, which
// the pose-level estimate (poses conditioned on fixed intrinsics) cannot.
// Leaves `m` as it is when the adjustment fails (reported in the message).
void RefineAtPixelLevel(const TargetSet& targets, const CameraState& a, const CameraState& b,
                        BoardTopology topology, int reference_board, ModelReport* m) {
  RigBundleAdjustmentOptions ro;
  ro.board_topology = topology;
  ro.reference_board_id = reference_board;
  ro.refine_intrinsics = {!a.intrinsics_given, !b.intrinsics_given};
  RigInitialGuess guess;
  guess.T_cam_cam0 = {Rigid3::Identity(), m->estimate.T_a_b.Inverse()};
  guess.board_poses = {a.poses, b.poses};  // computed once per camera, with these intrinsics
  const RigBundleAdjustmentResult r = RunRigBundleAdjustment(
      {*a.camera, *b.camera}, {*a.observations, *b.observations}, targets, guess, ro);
  if (!r.IsUsable()) {
    m->estimate.message += " Pixel-level adjustment not used: " + r.message;
    return;
  }
  const std::string pose_level = m->estimate.message;
  const Rigid3 closed_form = m->estimate.T_a_b_closed_form;
  const Rigid3 T_w_v = m->estimate.T_w_v;
  const Matrix6d cov_w_v = m->estimate.cov_w_v;
  m->estimate = r.Pair(0, 1);
  m->estimate.T_a_b_closed_form = closed_form;
  if (topology == BoardTopology::kRigid) {
    // T_w_v: the pose-level value (the adjustment's board transform is reported in its message).
    m->estimate.T_w_v = T_w_v;
    m->estimate.cov_w_v = cov_w_v;
    for (const RigBoardResult& board : r.boards) {
      if (board.board_id != r.reference_board_id) {
        m->estimate.T_w_v = board.T_ref_board;
        m->estimate.cov_w_v = board.cov;
        break;
      }
    }
  }
  // No timings here: results.json must be the same for the same input.
  char summary[256];
  std::snprintf(summary, sizeof(summary),
                "pixel-level bundle adjustment: %d frames, %d corners (%d rejected), RMS %.3f "
                "px, chi2/dof %.2f, intrinsics %s",
                r.num_frames_used, r.num_corners_used, r.num_corners_rejected, r.rms_px,
                r.chi2_per_dof, a.intrinsics_given && b.intrinsics_given ? "fixed" : "refined");
  m->estimate.message = std::string(summary) + " (pose level: " + pose_level + ")";
  m->method = "pixel-level bundle adjustment";
  for (const RigCameraResult& c : r.cameras) {
    m->adjusted_cameras.push_back(c.camera);
    m->adjusted_rms_px.push_back(c.rms_px);
    m->adjusted_intrinsics_cov.push_back(c.intrinsics_cov);
  }
  m->status = StatusOf(m->estimate);
  m->reason = m->status == ModelStatus::kOk ? "" : ReasonOf(m->estimate);
  // The adjustment judged every view again: its rejections replace the pose level's.
  m->rejected_frames.clear();
  for (const RigRejectedView& v : r.rejected_views) {
    m->rejected_frames.push_back(v.frame_id + ": camera " + (v.camera == 0 ? "a" : "b") +
                                 ", board " + std::to_string(v.board_id) + ", " + v.reason);
  }
}

ModelReport RunModelA(const TargetSet& targets, const CameraState& ca, const CameraState& cb,
                      const CalibrateOptions& options) {
  const CameraBoardPoses& a = *ca.poses;
  const CameraBoardPoses& b = *cb.poses;
  ModelReport m;
  m.model = ExtrinsicModel::kA;
  m.method = "pose-level maximum likelihood";
  const auto fa = UsableFramesByBoard(a), fb = UsableFramesByBoard(b);
  std::vector<PosePair> pairs;
  std::vector<std::string> names;  // names[k]: the frame of pairs[k]
  for (const auto& [board, frames] : fa) {
    if (fb.count(board) == 0) continue;
    std::vector<PosePair> p = MakePosePairs(a, board, b, board, ca.frames);
    pairs.insert(pairs.end(), p.begin(), p.end());
    for (const PosePair& pp : p) names.push_back(ca.frames->frame_ids.at(pp.frame));
  }
  m.num_measurements = static_cast<int>(pairs.size());
  if (static_cast<int>(pairs.size()) < kMinPosePairs) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "the two cameras never see the same board in the same frame";
    return m;
  }
  const Rigid3 X = SetEstimate(EstimateModelA(pairs, options.estimator_options), &m);
  ListRejected(names, &m);
  ApplyConsistencyGate(options, &m);
  m.prediction = PredictModelA(pairs, X);
  if (m.status == ModelStatus::kOk && options.pixel_level) {
    RefineAtPixelLevel(targets, ca, cb, BoardTopology::kIndependent, -1, &m);
  }
  return m;
}

ModelReport RunModelB(const TargetSet& targets, const CameraState& ca, const CameraState& cb,
                      const CalibrateOptions& options) {
  const CameraBoardPoses& a = *ca.poses;
  const CameraBoardPoses& b = *cb.poses;
  ModelReport m;
  m.model = ExtrinsicModel::kB;
  m.method = "pose-level maximum likelihood";
  // The pair of different boards (a sees p, b sees q) with the most common frames.
  const BoardPair boards = BestBoardPair(a, b, /*different_boards=*/true);
  const int best_p = boards.board_a, best_q = boards.board_b, best_n = boards.num_frames;
  if (best_n < kMinPosePairsB) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = best_n == 0 ? "the cameras never see two different boards in the same frame"
                           : "only one frame in which each camera sees its own board";
    m.num_measurements = best_n;
    return m;
  }
  std::vector<std::string> names;
  const std::vector<PosePair> pairs = MakePosePairs(a, best_p, b, best_q, ca.frames);
  for (const PosePair& pp : pairs) names.push_back(ca.frames->frame_ids.at(pp.frame));
  m.num_measurements = static_cast<int>(pairs.size());
  const Rigid3 X = SetEstimate(EstimateModelB(pairs, options.estimator_options), &m);
  ListRejected(names, &m);
  ApplyConsistencyGate(options, &m);
  m.prediction = PredictModelB(pairs, X, m.estimate.T_w_v);
  m.theta = m.prediction.theta;
  if (m.status == ModelStatus::kOk && options.pixel_level) {
    RefineAtPixelLevel(targets, ca, cb, BoardTopology::kRigid, best_p, &m);
  }
  return m;
}

ModelReport RunModelC(const CameraState& ca, const CameraState& cb,
                      const CalibrateOptions& options) {
  const CameraBoardPoses& a = *ca.poses;
  const CameraBoardPoses& b = *cb.poses;
  ModelReport m;
  m.model = ExtrinsicModel::kC;
  m.method = "maximum likelihood on board odometry";
  // The boards (any, equal or not) with the most frames seen by both cameras.
  const BoardPair boards = BestBoardPair(a, b, /*different_boards=*/false);
  const int best_p = boards.board_a, best_q = boards.board_b, best_n = boards.num_frames;
  if (best_n < kMinMotions + 1) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 3 frames with board poses in both cameras: no relative motions";
    return m;
  }
  const ModelCInput in = MakeMotionPairs(a, best_p, b, best_q, *ca.frames,
                                         options.odometry_options, ca.intrinsics_cov,
                                         cb.intrinsics_cov);
  m.num_measurements = static_cast<int>(in.motions.size());
  m.frames_used = static_cast<int>(in.frames.size());
  m.frames_available = in.num_common_frames;
  if (m.frames_used < m.frames_available) {
    m.frame_selection = std::to_string(m.frames_used) + " of " +
                        std::to_string(m.frames_available) +
                        " frames, spread evenly over the rig's accumulated rotation (near-"
                        "duplicate frames dropped first; the budget is " +
                        OptionName("BoardOdometryOptions::max_frames") + " " +
                        std::to_string(options.odometry_options.max_frames) + ")";
  }
  for (const MotionPair& mp : in.motions) m.theta.push_back(RotationAngle(mp.a.pose));
  if (m.num_measurements < kMinMotions) {
    m.status = ModelStatus::kNotApplicable;
    m.reason = "fewer than 2 relative motions";
    return m;
  }
  const Rigid3 X = SetEstimate(EstimateModelC(in.motions, options.estimator_options, in.joint), &m);
  std::vector<std::string> names;
  for (const MotionPair& mp : in.motions) {
    names.push_back(ca.frames->frame_ids.at(mp.from) + "->" + ca.frames->frame_ids.at(mp.to));
  }
  ListRejected(names, &m);
  ApplyConsistencyGate(options, &m);
  m.prediction = PredictModelC(in.motions, X);
  return m;
}

}  // namespace

Rigid3 SetEstimate(EstimationResult estimate, ModelReport* m) {
  m->estimate = std::move(estimate);
  m->status = StatusOf(m->estimate);
  if (m->status != ModelStatus::kOk) m->reason = ReasonOf(m->estimate);
  return m->estimate.IsUsable() ? m->estimate.T_a_b : m->estimate.T_a_b_closed_form;
}

void ListRejected(const std::vector<std::string>& names, ModelReport* m) {
  for (int k : m->estimate.rejected) {
    if (k < 0 || k >= static_cast<int>(names.size())) continue;
    const double chi2 = k < static_cast<int>(m->estimate.measurement_chi2.size())
                            ? m->estimate.measurement_chi2[k]
                            : 0.0;
    char why[96];
    std::snprintf(why, sizeof(why), ": outlier (chi2 %.1f with 6 dof)", chi2);
    m->rejected_frames.push_back(names[k] + why);
  }
}

PairReport CalibratePair(const TargetSet& targets, const CameraState& a, const CameraState& b,
                         const CalibrateOptions& options, Progress* progress) {
  PairReport pair;
  pair.camera_a = a.index;
  pair.camera_b = b.index;
  const int shared = SharedBoard(a, b);
  const bool declared = shared >= 0 && options.board_copies == BoardCopies::kPerCamera;
  pair.models.resize(3);
  ParallelFor(3, options.num_threads, [&](int k) {
    ModelReport& m = pair.models[k];
    if (k == 0 && declared) {
      m.model = ExtrinsicModel::kA;
      m.status = ModelStatus::kNotApplicable;
      m.reason = OptionName("CalibrateOptions::board_copies") + " per-camera: each camera sees its own print of board " +
                 std::to_string(shared) + ", so there is no common board";
    } else if (k == 0) {
      m = RunModelA(targets, a, b, options);
    } else if (k == 1) {
      m = RunModelB(targets, a, b, options);
    } else {
      m = a.vo || b.vo ? RunModelCVisual(a, b, options) : RunModelC(a, b, options);
    }
    if (progress != nullptr) progress->Tick();
  });
  PairEvidence evidence;
  if (shared >= 0 && (declared || (options.board_copies == BoardCopies::kAuto &&
                                   pair.models[0].status == ModelStatus::kInconsistent))) {
    // Camera b's view of the shared board as a second print: Model B on it.
    const BoardCopySplit split(targets, b, shared);
    ModelReport model_b = RunModelB(split.targets, a, split.camera, options);
    evidence.copies_tested = true;
    evidence.copies_model_b_status = model_b.status;
    evidence.copies_model_b_chi2_per_dof = model_b.consistency.evaluated && model_b.consistency.dof > 0
                                      ? model_b.consistency.chi2 / model_b.consistency.dof
                                      : std::numeric_limits<double>::quiet_NaN();
    if (declared || model_b.status == ModelStatus::kOk) {
      pair.board_copies =
          (declared ? "declared (" + OptionName("CalibrateOptions::board_copies") + " per-camera)"
                    : std::string("detected")) +
          ": each camera sees its own print of board " + std::to_string(shared) +
          " (same tag ids); " + b.observations->camera_name + "'s print is solved as a second board, id " +
          std::to_string(split.copy_id) + ", by Model B";
      pair.models[1] = std::move(model_b);
    }
  }
  const ModelReport& ma = pair.models[0];
  if (shared >= 0 && ma.status == ModelStatus::kInconsistent && pair.board_copies.empty() &&
      ma.consistency.dof > 0) {
    evidence.synchronisation = SynchronisationEvidence(
        a, b, shared, options, ma.consistency.chi2 / ma.consistency.dof);
  }
  for (ModelReport& m : pair.models) {
    if (m.status == ModelStatus::kInconsistent) Diagnose(targets, a, b, options, evidence, &m);
  }
  Recommend(options, &pair);
  return pair;
}

}  // namespace rigcal::internal
