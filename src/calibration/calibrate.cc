#include "rigcal/calibration/calibrate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "pair_models.h"
#include "rig_graph.h"
#include "trust_gates.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/util/version.h"
#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"
#include "rigcal/util/parallel.h"
#include "rigcal/util/progress.h"
#include "rigcal/util/enum_names.h"

namespace rigcal {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Given intrinsics for camera `index`, checked against the images.
Camera GivenCamera(const CalibrateOptions& options, const CameraObservations& obs, int index) {
  const Camchain& chain = *options.intrinsics;
  const std::string cam = "cam" + std::to_string(index);
  if (index >= static_cast<int>(chain.cameras.size())) {
    throw InputError(options.intrinsics_file, cam,
                     "is missing: the dataset has more cameras than the camchain (" +
                         std::to_string(chain.cameras.size()) +
                         "); give intrinsics for every camera or none");
  }
  const Camera camera = ToCamera(chain.cameras[index].intrinsics, options.intrinsics_file);
  if (obs.width > 0 && (camera.width != obs.width || camera.height != obs.height)) {
    throw InputError(options.intrinsics_file, cam + ".resolution",
                     "is [" + std::to_string(camera.width) + ", " +
                         std::to_string(camera.height) + "] but " + obs.camera_name +
                         "'s images are " + std::to_string(obs.width) + "x" +
                         std::to_string(obs.height) +
                         "; use the camchain made for these images");
  }
  return camera;
}

int CountFramesWithBoard(const CameraObservations& c) {
  int n = 0;
  for (const FrameObservations& f : c.frames) n += !f.result.boards.empty();
  return n;
}

// Whether camera `index` gets its Model C motions from visual odometry
// (OdometrySource), checking that it can: throws InputError when the camera
// needs visual odometry but has no given intrinsics or no images, or when it
// sees no board and visual odometry is off.
bool UsesVisualOdometry(const CalibrationInput& input, const CalibrateOptions& options,
                        int index) {
  const CameraObservations& obs = input.cameras[index];
  const int with_board = CountFramesWithBoard(obs);
  bool visual = false;
  switch (options.odometry) {
    case OdometrySource::kAuto:
      visual = with_board == 0;
      break;
    case OdometrySource::kVisual:
      visual = with_board < 3;
      break;
    case OdometrySource::kBoard:
      visual = false;
      break;
  }
  if (!visual && with_board == 0) {
    throw InputError(input.dataset, obs.camera_name,
                     "no board was detected in any of its " + std::to_string(obs.frames.size()) +
                         " images; check that the target file describes the printed board "
                         "(rigcal board TARGET.yaml) and that the board is in view, or use " +
                         OptionName("CalibrateOptions::odometry") +
                         " auto for a camera that sees only the scene");
  }
  if (!visual) return false;
  const std::string why = with_board == 0 ? "sees no board" : "sees a board in fewer than 3 frames";
  if (!options.intrinsics) {
    const std::string intrinsics = OptionName("CalibrateOptions::intrinsics");
    throw InputError(input.dataset, obs.camera_name,
                     with_board == 0
                         ? "no board was detected in any of its " +
                               std::to_string(obs.frames.size()) +
                               " images; check that the target file describes the printed board "
                               "(rigcal board TARGET.yaml) and that the board is in view, or, "
                               "for a camera that sees only the scene (visual odometry), give "
                               "its intrinsics with " + intrinsics + " camchain.yaml"
                         : why + ", so its intrinsics cannot be calibrated and its motions "
                                 "must come from visual odometry; give its intrinsics with " +
                               intrinsics + " camchain.yaml");
  }
  if (index >= static_cast<int>(input.images.size()) || input.images[index].paths.empty()) {
    throw InputError(input.dataset, obs.camera_name,
                     why + " and visual odometry needs its images; calibrate the image folder "
                           "instead of " + OptionName("CalibrationInput (observations only)"));
  }
  return true;
}

// Residuals and corner pixels of the usable poses, subsampled for the plots.
void FillPlotData(const Camera& camera, const CameraObservations& obs,
                  const CameraBoardPoses& poses, const TargetSet& targets, CameraReport* out) {
  (void)targets;
  constexpr size_t kMaxPoints = 4000;
  size_t total = 0;
  for (const FrameObservations& f : obs.frames) {
    for (const BoardObservation& b : f.result.boards) total += b.corners.size();
  }
  const size_t step = std::max<size_t>(1, total / kMaxPoints);
  size_t k = 0;
  for (const FrameObservations& f : obs.frames) {
    double frame_rms = -1.0;
    bool frame_usable = true;
    for (const BoardObservation& b : f.result.boards) {
      const BoardPose* pose = poses.Find(f.frame_id, b.board_id);
      if (pose != nullptr && pose->HasPose()) {
        frame_rms = std::max(frame_rms, pose->rms_px);
        frame_usable = frame_usable && pose->IsUsable();
      }
      for (const CornerObservation& c : b.corners) {
        if (k++ % step != 0) continue;
        out->corner_pixels.push_back(c.pixel);
        if (pose == nullptr || !pose->IsUsable()) continue;
        Eigen::Vector2d predicted;
        if (camera.Project(pose->T_cam_board * c.point_in_board, &predicted)) {
          out->residuals.push_back(c.pixel - predicted);
          out->residual_pixels.push_back(c.pixel);
        }
      }
    }
    if (frame_rms >= 0.0) {
      out->frame_ids.push_back(f.frame_id);
      out->frame_rms_px.push_back(frame_rms);
      out->frame_usable.push_back(frame_usable);
    }
  }
}

// Radial structure left in a camera's residuals: the radial component of the residuals
// (outward positive) averaged in 8 bins of equal counts by distance from the principal
// point. A bin whose mean exceeds 5 of its standard errors, a quarter of the residual RMS
// and 0.02 px is a distortion the model did not capture. Returns the warning's text, or
// empty when no bin does (or there are fewer than 400 residuals).
std::string RadialStructure(const Camera& camera, const std::vector<Eigen::Vector2d>& residuals,
                            const std::vector<Eigen::Vector2d>& pixels) {
  constexpr int kBins = 8;
  if (residuals.size() < 400 || residuals.size() != pixels.size()) return "";
  const Eigen::Vector2d centre(camera.cx(), camera.cy());
  std::vector<std::pair<double, double>> by_radius;  // (radius px, radial residual px)
  double sum_squares = 0.0;
  for (size_t i = 0; i < residuals.size(); ++i) {
    const Eigen::Vector2d d = pixels[i] - centre;
    const double r = d.norm();
    sum_squares += residuals[i].squaredNorm();
    if (r < 1e-6) continue;
    by_radius.emplace_back(r, residuals[i].dot(d) / r);
  }
  std::sort(by_radius.begin(), by_radius.end());
  const double rms = std::sqrt(sum_squares / residuals.size());
  double worst_z = 0.0;
  std::string text;
  for (int b = 0; b < kBins; ++b) {
    const size_t lo = by_radius.size() * b / kBins, hi = by_radius.size() * (b + 1) / kBins;
    const double n = static_cast<double>(hi - lo);
    if (n < 20) continue;
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = lo; i < hi; ++i) {
      sum += by_radius[i].second;
      sum2 += by_radius[i].second * by_radius[i].second;
    }
    const double mean = sum / n;
    const double sem = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1));
    const double z = std::abs(mean) / std::max(sem, 1e-12);
    if (z > 5.0 && std::abs(mean) > 0.25 * rms && std::abs(mean) > 0.02 && z > worst_z) {
      worst_z = z;
      char line[256];
      std::snprintf(line, sizeof(line),
                    "the residuals still show radial structure: mean radial residual %+.3g px at "
                    "%.0f-%.0f px from the principal point (%.0f standard errors; RMS %.3g px); "
                    "the lens needs a richer model than %s (try --models auto)",
                    mean, by_radius[lo].first, by_radius[hi - 1].first, z, rms,
                    CameraModelName(camera.model_id).c_str());
      text = line;
    }
  }
  return text;
}

// Where a pair's recommended model was adjusted at pixel level with the
// intrinsics refined, its intrinsics are the ones consistent with the
// extrinsics written: they replace the per-camera calibration (each camera
// takes them from the first such pair it belongs to, unless `adopted` says it has its
// intrinsics from the rig's joint adjustment already).
void AdoptAdjustedIntrinsics(std::vector<bool> adopted, CalibrationReport* report) {
  for (const PairReport& p : report->pairs) {
    const ModelReport* m = p.Recommended();
    if (m == nullptr || m->adjusted_cameras.size() != 2) continue;
    const int index[2] = {p.camera_a, p.camera_b};
    for (int k = 0; k < 2; ++k) {
      CameraReport& cam = report->cameras[index[k]];
      if (adopted[index[k]] || cam.intrinsics_given) continue;
      adopted[index[k]] = true;
      cam.camera = m->adjusted_cameras[k];
      cam.reprojection_rms_px = m->adjusted_rms_px[k];
      const Eigen::MatrixXd& cov = m->adjusted_intrinsics_cov[k];
      if (cov.rows() == static_cast<int>(cam.camera.params.size())) {
        cam.params_sigma.clear();
        for (int i = 0; i < cov.rows(); ++i) cam.params_sigma.push_back(std::sqrt(cov(i, i)));
      }
    }
  }
}

// A camera of `model` sized as the images, focal length the image width, principal point
// at the centre, no distortion: what the report shows for a camera whose calibration failed
// before it had an initial estimate.
Camera PlaceholderCamera(CameraModelId model, const CameraObservations& obs) {
  Camera c;
  c.model_id = model;
  c.width = std::max(obs.width, 1);
  c.height = std::max(obs.height, 1);
  c.params.assign(CameraModelNumParams(model), 0.0);
  c.params[0] = c.params[1] = c.width;
  c.params[2] = 0.5 * c.width;
  c.params[3] = 0.5 * c.height;
  return c;
}

// Empty when both cameras' intrinsics can be trusted; else why not (the pair is then not
// estimated: extrinsics computed through undetermined intrinsics mean nothing).
std::string UntrustedIntrinsics(const CalibrationReport& report, int a, int b) {
  std::string why;
  for (int i : {a, b}) {
    const CameraReport& c = report.cameras[i];
    if (c.intrinsics.status == IntrinsicsStatus::kUnobservable ||
        c.intrinsics.status == IntrinsicsStatus::kFailed) {
      why += (why.empty() ? "" : "; ") + c.name + "'s intrinsics are " +
             IntrinsicsStatusName(c.intrinsics.status);
    }
  }
  return why;
}

PairReport RefusedPair(int a, int b, const std::string& why) {
  PairReport pair;
  pair.camera_a = a;
  pair.camera_b = b;
  pair.intrinsics_untrusted = true;
  for (ExtrinsicModel model : {ExtrinsicModel::kA, ExtrinsicModel::kB, ExtrinsicModel::kC}) {
    ModelReport m;
    m.model = model;
    m.status = ModelStatus::kUnobservable;
    m.reason = "not estimated: " + why + " (see cameras)";
    pair.models.push_back(m);
  }
  pair.recommendation = "no model is estimated: " + why + ".";
  return pair;
}

// One camera's stage: its intrinsics (calibrated, or given and checked), board poses and,
// for a camera on visual odometry, its odometry. Reads only its own camera.
struct CameraStage {
  CameraReport report;
  CameraBoardPoses poses;
  Eigen::MatrixXd intrinsics_cov;  // empty: given (exact) intrinsics
  VisualOdometryResult vo;
  std::vector<std::string> warnings;
};

// Each camera's state as every model reads it (pair_models.h): pointers into the report, the
// input and the camera stages' results, which outlive the states.
std::vector<internal::CameraState> CameraStates(const CalibrationInput& input,
                                                const CalibrationReport& report,
                                                const std::vector<CameraBoardPoses>& poses,
                                                const std::vector<Eigen::MatrixXd>& intrinsics_cov,
                                                const std::vector<VisualOdometryResult>& vo,
                                                const std::vector<bool>& uses_vo,
                                                const FrameSynchronization& frames) {
  std::vector<internal::CameraState> states(input.cameras.size());
  for (size_t i = 0; i < states.size(); ++i) {
    states[i].index = static_cast<int>(i);
    states[i].frames = &frames;
    states[i].camera = &report.cameras[i].camera;
    states[i].observations = &input.cameras[i];
    states[i].poses = &poses[i];
    states[i].intrinsics_cov = intrinsics_cov[i];
    states[i].intrinsics_given = report.cameras[i].intrinsics_given;
    states[i].vo = uses_vo[i] ? &vo[i] : nullptr;
  }
  return states;
}

// What the report shows of a camera's visual odometry.
VisualOdometryReport ReportOf(const VisualOdometryResult& vo) {
  VisualOdometryReport r;
  r.status = VoStatusName(vo.status);
  r.message = vo.message;
  r.stats = vo.stats;
  r.skipped_images = vo.skipped_images;
  r.tracked_features = vo.tracked_features;
  r.reprojection_rms_px = vo.reprojection_rms_px;
  r.localised = vo.localised;
  r.keyframe = vo.keyframe;
  for (size_t f = 0; f < vo.T_world_cam.size() && f < vo.localised.size(); ++f) {
    if (vo.localised[f]) r.centres.push_back(vo.T_world_cam[f].translation);
  }
  return r;
}

CameraStage CalibrateCamera(const CalibrationInput& input, const CalibrateOptions& options,
                            int i, bool uses_vo) {
  CameraStage st;
  const CameraObservations& obs = input.cameras[i];
  CameraReport cam;
  cam.name = obs.camera_name;
  cam.num_images = static_cast<int>(obs.frames.size());
  if (uses_vo) {
    cam.camera = GivenCamera(options, obs, i);
    cam.intrinsics_given = true;
    cam.intrinsics.status = IntrinsicsStatus::kGiven;
    cam.odometry = "visual";
    st.poses = EstimateBoardPoses(cam.camera, obs, options.pose_options);
    st.poses.camera_name = obs.camera_name;
    const CalibrationInput::CameraImages& images = input.images[i];
    st.vo = RunMonocularOdometry(cam.camera, images.frame_ids, images.paths,
                                 options.visual_odometry_options);
    cam.vo = ReportOf(st.vo);
    cam.reprojection_rms_px = st.vo.stats.reprojection_rms_px;
    cam.num_frames_used = st.vo.stats.frames_localised;
    st.report = std::move(cam);
    return st;
  }
  if (options.intrinsics) {
    cam.camera = GivenCamera(options, obs, i);
    cam.intrinsics_given = true;
    st.poses = EstimateBoardPoses(cam.camera, obs, options.pose_options);
    cam.intrinsics.status = IntrinsicsStatus::kGiven;
    cam.intrinsics.rms_over_expected = internal::RmsOverExpected(obs, st.poses);
    for (const BoardPose& p : st.poses.poses) {
      if (!p.IsUsable()) {
        cam.rejected_frames.push_back(p.frame_id + ": " + BoardPoseQualityName(p.quality) +
                                      (p.message.empty() ? "" : " (" + p.message + ")"));
      }
    }
  } else {
    CameraModelId model =
        options.camera_models.size() == 1 ? options.camera_models[0] : options.camera_models[i];
    if (options.select_camera_models) {
      cam.model_selection =
          SelectCameraModel(obs, options.intrinsics_options, options.model_selection_options);
      model = cam.model_selection->chosen;
      if (!cam.model_selection->cross_validated) {
        st.warnings.push_back(obs.camera_name + ": --models auto: " + cam.model_selection->summary);
      }
    }
    const IntrinsicsCalibrationResult r =
        CalibrateIntrinsics(model, obs, options.intrinsics_options);
    if (!r.success) {
      st.warnings.push_back(obs.camera_name + ": intrinsics calibration failed: " +
                                r.message);
      cam.camera = r.initial_camera;
      if (cam.camera.width <= 0 ||
          static_cast<int>(cam.camera.params.size()) != CameraModelNumParams(model)) {
        cam.camera = PlaceholderCamera(model, obs);  // for the report only
      }
      cam.intrinsics.status = IntrinsicsStatus::kFailed;
      cam.intrinsics.reasons.push_back(r.message);
      st.report = std::move(cam);
      return st;
    }
    cam.camera = r.camera;
    st.intrinsics_cov = r.covariance;
    const Eigen::VectorXd sd = r.StdDev();
    cam.params_sigma.assign(sd.data(), sd.data() + sd.size());
    for (const RejectedFrame& f : r.rejected) cam.rejected_frames.push_back(f.frame_id + ": " + f.reason);
    // Board poses of every frame with the calibrated intrinsics (the
    // rejected frames come out flagged and are not used).
    st.poses = EstimateBoardPoses(cam.camera, obs, options.pose_options);
    cam.intrinsics = internal::AssessIntrinsics(cam.camera, r.covariance, obs, st.poses);
  }
  st.poses.camera_name = obs.camera_name;
  cam.reprojection_rms_px = st.poses.RmsPx();
  std::set<std::string> frames_used;  // a frame with two boards in view counts once
  for (const BoardPose& p : st.poses.poses) {
    if (!p.IsUsable()) continue;
    frames_used.insert(p.frame_id);
    cam.num_corners += p.num_corners;
  }
  cam.num_frames_used = static_cast<int>(frames_used.size());
  FillPlotData(cam.camera, obs, st.poses, input.targets, &cam);
  if (!cam.intrinsics_given) {
    cam.radial_structure = RadialStructure(cam.camera, cam.residuals, cam.residual_pixels);
    if (!cam.radial_structure.empty()) {
      st.warnings.push_back(obs.camera_name + ": " + cam.radial_structure);
    }
  }
  st.report = std::move(cam);
  return st;
}

}  // namespace

const char* OdometrySourceName(OdometrySource source) {
  switch (source) {
    case OdometrySource::kAuto:
      return "auto";
    case OdometrySource::kBoard:
      return "board";
    case OdometrySource::kVisual:
      return "visual";
  }
  return "auto";
}

const char* BoardCopiesName(BoardCopies copies) {
  switch (copies) {
    case BoardCopies::kAuto:
      return "auto";
    case BoardCopies::kShared:
      return "shared";
    case BoardCopies::kPerCamera:
      return "per-camera";
  }
  return "auto";
}

std::optional<OdometrySource> ParseOdometrySource(const std::string& name) {
  return ParseByName(name, {OdometrySource::kAuto, OdometrySource::kBoard, OdometrySource::kVisual},
                     OdometrySourceName);
}

std::optional<BoardCopies> ParseBoardCopies(const std::string& name) {
  return ParseByName(name, {BoardCopies::kAuto, BoardCopies::kShared, BoardCopies::kPerCamera},
                     BoardCopiesName);
}

void CalibrateOptions::Check() const {
  if (camera_models.empty()) {
    throw InputError("", OptionName("CalibrateOptions::camera_models"), "is empty; expected pinhole-radtan or pinhole-equi");
  }
  if (!(prediction_disagreement_factor > 1.0)) {
    throw InputError("", "prediction_disagreement_factor", "must be > 1");
  }
  if (!(chi2_inflation_threshold >= 1.0)) {
    throw InputError("", "chi2_inflation_threshold", "must be >= 1");
  }
  if (!(consistency_alpha > 0.0 && consistency_alpha < 0.5)) {
    throw InputError("", "consistency_alpha", "must be in (0, 0.5)");
  }
  if (!(consistency_max_variance_factor > 1.0)) {
    throw InputError("", "consistency_max_variance_factor", "must be > 1");
  }
  intrinsics_options.Check();
  pose_options.Check();
  odometry_options.Check();
  estimator_options.Check();
  visual_odometry_options.Check();
}

CalibrationReport Calibrate(const CalibrationInput& input, const CalibrateOptions& options) {
  options.Check();
  const int n = static_cast<int>(input.cameras.size());
  if (n < 1) throw InputError(input.dataset, "", "has no camera");
  if (options.camera_models.size() != 1 && static_cast<int>(options.camera_models.size()) != n) {
    throw InputError("", OptionName("CalibrateOptions::camera_models"),
                     "names " + std::to_string(options.camera_models.size()) +
                         " models for " + std::to_string(n) + " cameras; give one or one per camera");
  }
  CalibrationReport report;
  report.dataset = input.dataset;
  report.target_file = input.target_file;
  report.warnings = input.warnings;

  const Clock::time_point t_intrinsics = Clock::now();
  std::vector<CameraStage> stages(n);
  std::vector<bool> uses_vo(n, false);
  for (int i = 0; i < n; ++i) uses_vo[i] = UsesVisualOdometry(input, options, i);  // may throw
  // Cameras in parallel, each camera's board poses on the threads left over.
  const int threads = ResolveThreads(options.num_threads);
  report.options = options;
  report.options.num_threads = threads;
  report.provenance.version = Version();
  CalibrateOptions per_camera = options;
  per_camera.pose_options.num_threads = std::max(1, threads / std::min(n, threads));
  per_camera.model_selection_options.num_threads = per_camera.pose_options.num_threads;
  Progress camera_progress("calibrate", n, "cameras (intrinsics, board poses)",
                           options.show_progress);
  ParallelFor(n, threads, [&](int i) {
    stages[i] = CalibrateCamera(input, per_camera, i, uses_vo[i]);
    camera_progress.Tick();
  });
  std::vector<CameraBoardPoses> poses(n);
  std::vector<Eigen::MatrixXd> intrinsics_cov(n);  // empty: given (exact) intrinsics
  std::vector<VisualOdometryResult> vo(n);
  for (int i = 0; i < n; ++i) {
    report.cameras.push_back(std::move(stages[i].report));
    for (std::string& w : stages[i].warnings) report.warnings.push_back(std::move(w));
    poses[i] = std::move(stages[i].poses);
    intrinsics_cov[i] = std::move(stages[i].intrinsics_cov);
    vo[i] = std::move(stages[i].vo);
  }
  report.times.intrinsics_s = SecondsSince(t_intrinsics);

  const Clock::time_point t_extrinsics = Clock::now();
  const FrameSynchronization frames = SynchronizeFrames(input.cameras);
  const std::vector<internal::CameraState> camera_states =
      CameraStates(input, report, poses, intrinsics_cov, vo, uses_vo, frames);
  // The pairs of the camera graph: consecutive ones, and with three or more cameras every
  // pair that sees a common board. Pairs in parallel (and, inside a pair, its models).
  Eigen::MatrixXi any_board, common_board;
  internal::CountCovisibility(camera_states, &any_board, &common_board);
  const std::vector<std::pair<int, int>> pairs = internal::CandidatePairs(common_board);
  const int num_pairs = static_cast<int>(pairs.size());
  report.pairs.resize(num_pairs);
  Progress model_progress("calibrate", 3 * num_pairs, "models (A, B, C per camera pair)",
                          options.show_progress);
  ParallelFor(num_pairs, threads, [&](int i) {
    const auto [a, b] = pairs[i];
    const std::string untrusted = UntrustedIntrinsics(report, a, b);
    for (int k = 0; k < 3 && !untrusted.empty(); ++k) model_progress.Tick();
    report.pairs[i] =
        untrusted.empty()
            ? internal::CalibratePair(input.targets, camera_states[a], camera_states[b], options,
                                      &model_progress)
            : RefusedPair(a, b, untrusted);
  });
  std::vector<bool> adopted;
  internal::BuildRig(input, options, camera_states, uses_vo, any_board, common_board, &report,
                     &adopted);
  AdoptAdjustedIntrinsics(adopted, &report);
  report.times.extrinsics_s = SecondsSince(t_extrinsics);
  return report;
}

}  // namespace rigcal
