// Everything `rigcal calibrate` found, as plain data: the reporter's only
// input (console summary, results.json, camchain.yaml, the OpenCV stereo file
// and report.html are all written from this struct).
//
// Frames: pair i relates camera a = cam(i) and camera b = cam(i+1). The
// estimators return T_a_b (maps points of camera b into camera a); files
// written for users carry Kalibr's T_cn_cnm1 = T_b_a = T_a_b^-1
// (README, "Conventions"), with the covariance transported accordingly.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/calibration/calibrate_options.h"
#include "rigcal/camera/camera.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/extrinsic_model.h"
#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/uncertainty/table1_prediction.h"

namespace rigcal {

// Why a model has no estimate, or what its estimate is worth.
enum class ModelStatus {
  kOk,             // estimated; passed the consistency test; the covariance is trustworthy
  kNotApplicable,  // the data has no measurements of this model's kind
  kUnobservable,   // measurements exist but cannot determine the extrinsics
  kFailed,         // the estimator failed (see reason)
  kInconsistent,   // estimated, but its residuals reject the noise model (chi-square test):
                   // the data contradict the model's assumptions; never recommended
};
// "ok", "not_applicable", "unobservable", "failed", "inconsistent" (results.json strings).
const char* ModelStatusName(ModelStatus status);

// The chi-square test of a model's pose-level residuals (after outlier rejection) against
// the noise model, whose pixel sigma each camera's own per-view board fits measured
// (pose/board_pose.h, PixelNoiseModel::kResiduals): chi2 is compared with the
// (1 - alpha) quantile of chi2(dof). A model that fails it is `inconsistent` when the
// excess is gross (chi2/dof above max_variance_factor), or when more than half of its
// measurements were rejected.
// A moderate excess is what unmodelled per-view errors (lens model, board flatness,
// timing jitter) produce on real recordings: the estimate is kept, flagged
// noise_underestimated, and its sigmas are too small by about sqrt(chi2/dof).
struct ConsistencyTest {
  bool evaluated = false;
  double chi2 = 0.0;
  int dof = 0;
  double threshold = 0.0;  // chi2(dof) quantile at 1 - alpha
  double alpha = 0.0;      // the test's level (false-alarm probability)
  double max_variance_factor = 0.0;
  int num_rejected = 0;    // measurements the estimator's outlier test left out
  int num_measurements = 0;
  bool passed = true;                // chi2 <= threshold
  bool noise_underestimated = false; // failed, but within max_variance_factor: kept
};

struct ModelReport {
  ExtrinsicModel model = ExtrinsicModel::kA;
  ModelStatus status = ModelStatus::kNotApplicable;
  std::string reason;          // why not applicable / unobservable / failed; empty when ok
  EstimationResult estimate;   // valid unless kNotApplicable
  TableIPrediction prediction; // the paper's Table I on the same data
  int num_measurements = 0;    // pose pairs (A, B) or motions (C) given to the estimator
  // Rotation magnitudes of the data (rad): C the motions of camera a, B the rotations of
  // camera a's board poses relative to their mean; empty for A.
  std::vector<double> theta;
  // Models A and B are refined at pixel level (a joint bundle adjustment of both cameras'
  // corners, intrinsics refined when they were calibrated): the two cameras as adjusted
  // and their reprojection RMS. Empty when the estimate is pose-level only.
  std::vector<Camera> adjusted_cameras;
  std::vector<double> adjusted_rms_px;
  std::vector<Eigen::MatrixXd> adjusted_intrinsics_cov;
  // Frames the measurements were made from, of the frames in which both cameras see the
  // boards used (Model C keeps at most --model-c-max-frames); 0 when not counted. Why frames
  // were left out, empty when all were used.
  int frames_used = 0;
  int frames_available = 0;
  std::string frame_selection;
  // How the estimate was made, e.g. "pixel-level bundle adjustment".
  std::string method;
  // Model C with a camera on monocular visual odometry: the estimated scale of that
  // camera's odometry (metres per VO unit) and its standard deviation; NaN otherwise.
  double scale = std::numeric_limits<double>::quiet_NaN();
  double sigma_scale = std::numeric_limits<double>::quiet_NaN();
  // Where each camera's motions came from, e.g. "board (cam0), visual (cam1)"; Model C only.
  std::string odometry;
  // Frames the estimate left out as outliers, "frame: reason" (pose level: the measurements
  // the chi-square test rejected; pixel level: the views the bundle adjustment rejected,
  // naming the camera, "a" or "b", and the board).
  std::vector<std::string> rejected_frames;
  // The consistency gate (status kInconsistent when it fails) and, when it failed, the
  // likely causes, most likely first, each with the evidence found in the data.
  ConsistencyTest consistency;
  std::vector<std::string> diagnosis;
};

// A camera's monocular visual odometry (cameras that see no board, Model C).
struct VisualOdometryReport {
  std::string status;   // VoStatusName: "ok", "no_texture", "no_parallax", "lost", ...
  std::string message;  // one sentence: what happened, with the figures that decided
  VoTrackStats stats;
  std::vector<std::string> skipped_images;  // "path: reason"
  // Per frame, in frame order (the report's plots): features tracked from the previous frame,
  // whether the frame was localised and whether it is a keyframe; and the camera centres of
  // the localised frames in the odometry's world frame (VO units: the scale is Model C's).
  std::vector<int> tracked_features;
  std::vector<double> reprojection_rms_px;  // final adjustment, pixels; -1: not localised
  std::vector<bool> localised;
  std::vector<bool> keyframe;
  std::vector<Eigen::Vector3d> centres;
};

// Whether a camera's calibrated intrinsics are determined by its views (trust gate).
enum class IntrinsicsStatus {
  kOk,            // every parameter well determined, plausible values
  kWeak,          // usable, but some parameters are poorly determined (named)
  kUnobservable,  // not determined by the views: no calibration is written (exit 3)
  kGiven,         // given with --intrinsics (their fit to the images is checked by the models)
  kFailed,        // the calibration itself failed
};
// "ok", "weak", "unobservable", "given", "failed".
const char* IntrinsicsStatusName(IntrinsicsStatus status);

struct IntrinsicsAssessment {
  IntrinsicsStatus status = IntrinsicsStatus::kOk;
  // Standard deviations relative to the scale they are judged on: sigma_fx / fx,
  // sigma_fy / fy, sigma_cx / width, sigma_cy / height (NaN without a covariance).
  double rel_sigma_fx = 0.0, rel_sigma_fy = 0.0, rel_sigma_cx = 0.0, rel_sigma_cy = 0.0;
  // Range (max - min) over the used views of the board's tilt about the camera's x and
  // y axes (angle of the board normal), degrees.
  double tilt_range_x_deg = 0.0, tilt_range_y_deg = 0.0;
  // Fraction of a 8 x 6 grid of image cells that hold at least one used corner.
  double coverage = 0.0;
  // Reprojection RMS over the detector's expected RMS (sqrt(2) x the median corner
  // sigma): about 1 when the camera model fits.
  double rms_over_expected = 0.0;
  std::vector<std::string> weak_parameters;    // e.g. "fx", "cy"
  std::vector<std::string> reasons;            // one sentence each, with the figures
  std::string advice;                          // what views would fix it; empty when ok
};

struct CameraReport {
  std::string name;       // "cam0", or the dataset's name ("left")
  Camera camera;          // intrinsics used (given or calibrated)
  bool intrinsics_given = false;
  // Standard deviations of the calibrated parameters (storage order); empty when given.
  std::vector<double> params_sigma;
  double reprojection_rms_px = 0.0;
  int num_images = 0;          // images of this camera in the dataset
  int num_frames_used = 0;     // frames whose board poses were used
  int num_corners = 0;         // corners used
  std::vector<std::string> rejected_frames;  // "frame: reason"
  IntrinsicsAssessment intrinsics;           // the trust gate on calibrated intrinsics
  // Where the camera's relative motions for Model C come from: "board" (its board poses) or
  // "visual" (monocular visual odometry on its images; `vo` then holds the figures).
  std::string odometry = "board";
  VisualOdometryReport vo;
  // `--models auto`: every candidate's scores and the verdicts (pose/model_selection.h).
  std::optional<ModelSelectionResult> model_selection;
  // For the plots: reprojection residuals (px) and observed corner pixels (subsampled);
  // residual_pixels[i] is the corner of residuals[i] (only corners with a usable pose).
  std::vector<Eigen::Vector2d> residuals;
  std::vector<Eigen::Vector2d> residual_pixels;
  std::vector<Eigen::Vector2d> corner_pixels;
  // Radial structure left in the residuals (empty when none): the warning's text.
  std::string radial_structure;
  // Per frame with a board pose, in frame order: the largest reprojection RMS of its board
  // poses (px) and whether every one of them is usable (the per-frame error plot).
  std::vector<std::string> frame_ids;
  std::vector<double> frame_rms_px;
  std::vector<bool> frame_usable;
};

struct PairReport {
  int camera_a = 0;  // the lower camera index (cam(n-1) for a consecutive pair)
  int camera_b = 1;  // the higher one
  std::vector<ModelReport> models;  // A, B, C in that order
  std::optional<ExtrinsicModel> recommended;  // none when no model is usable
  // Set when each camera sees its own print of one board (same tag ids): camera b's copy
  // was treated as a separate board and Model B solved; says how that was decided.
  std::string board_copies;
  // True when the pair was not estimated because a camera's intrinsics are unobservable.
  bool intrinsics_untrusted = false;
  std::string recommendation;       // one or two sentences: why
  // Where Table I and the estimator's sigma part by more than 2x, and why.
  std::vector<std::string> notes;

  const ModelReport* Model(ExtrinsicModel m) const;
  const ModelReport* Recommended() const { return recommended ? Model(*recommended) : nullptr; }
};

struct StageTimes {
  double detection_s = 0.0;
  double intrinsics_s = 0.0;
  double extrinsics_s = 0.0;
  double report_s = 0.0;
};

// One edge of the camera graph: a pair of cameras and what its models found.
struct RigEdgeReport {
  int camera_a = 0, camera_b = 0;  // a < b
  int pair = -1;                   // index into CalibrationReport::pairs
  std::optional<ExtrinsicModel> model;  // the pair's recommended model; none: no edge
  // Frames in which both cameras see a board (any), and a common board.
  int covisible_frames = 0;
  int common_board_frames = 0;
  // The edge's weight, the recommended model's s_t = sqrt(trace Cov(t)) (m), and its rotation
  // sigma sqrt(trace Cov(omega)) (deg); Table I's sigma of |xi| beside them (m).
  double sigma_t_m = std::numeric_limits<double>::infinity();
  double sigma_rot_deg = std::numeric_limits<double>::infinity();
  double predicted_sigma_xi_m = std::numeric_limits<double>::quiet_NaN();
  bool in_tree = false;    // in the spanning tree of the initialisation
  bool attaches = false;   // joins two parts of the rig that share no board view (its model's
                           // estimate enters the solution directly)
};

// One cycle of the graph: the pairs' own estimates composed around it should give the identity.
struct RigCycleReport {
  std::vector<int> cameras;  // c0 -> c1 -> ... -> c(k-1) -> c0
  double rotation_deg = 0.0, translation_m = 0.0;              // |omega|, |v| of Log(T)
  double sigma_rotation_deg = 0.0, sigma_translation_m = 0.0;  // sqrt(trace) of its blocks
  double mahalanobis2 = 0.0;  // delta^T Cov^-1 delta, chi2 with 6 dof if the edges are right
  double threshold = 0.0;     // chi2(6) at the 3-sigma level (p = 0.0027)
  bool flagged = false;       // mahalanobis2 > threshold: an edge of the cycle is wrong
};

struct RigCameraPose {
  bool connected = false;
  Rigid3 T_cam_ref;  // maps the reference camera's points into this camera's
  // 6x6 left-perturbation covariance over [omega; v] (rad, m); zero for the reference.
  Matrix6d cov = Matrix6d::Zero();
  std::string via;  // how it was estimated: "reference", "joint adjustment", "cam1 -> cam3 (Model C)"
};

// The rig as a whole. One camera: the reference alone. Two: the pair's recommended model.
// Three or more: the camera graph, a joint pixel-level adjustment of every camera linked by
// board views, cameras linked only by motions (Model C) attached through their best edge,
// and the cycle checks.
struct RigReport {
  int reference_camera = 0;
  std::string method;
  std::vector<RigCameraPose> cameras;  // one per camera
  // Joint covariance of the cameras other than the reference, in camera order (6 per camera,
  // [omega; v] of T_cam_ref). Empty when some camera is not connected.
  Eigen::MatrixXd cov;
  std::vector<RigEdgeReport> edges;
  std::vector<RigCycleReport> cycles;
  // covisibility(i, j): frames in which cameras i and j see a common board; (i, i): frames in
  // which camera i sees one (board odometry cameras; zero for visual odometry).
  Eigen::MatrixXi covisibility;
  // The joint adjustment (three or more cameras).
  bool joint_run = false;
  std::string joint_summary;  // one line: cameras, frames, corners, RMS, chi2/dof, topology
  std::vector<std::string> joint_rejected_views;
  std::vector<std::string> diagnosis;  // one per camera that could not be connected
  std::vector<std::string> notes;

  bool AllConnected() const;
};

// How a run was made, for results.json's "provenance". Calibrate fills `version`; the
// program that calls it (`rigcal calibrate`) fills the command line and its options.
struct RunProvenance {
  std::string version;                    // rigcal::Version() of the library that ran
  std::vector<std::string> command_line;  // the arguments as given, program name first
  // The run's options under the keys `rigcal calibrate --config` reads (its flags without
  // the dashes), resolved: defaults filled in, "auto" thread counts made concrete.
  struct Option {
    std::string key;
    std::vector<std::string> values;  // one entry, or one per value for a list option
    bool list = false;                // written as a list even with one value
    bool number = false;              // written as a number, not a string
  };
  std::vector<Option> options;
};

struct CalibrationReport {
  std::string dataset;      // dataset folder or observations folder
  std::string target_file;  // target.yaml used
  // The options the run was made with, checked and resolved (num_threads: the threads used),
  // so that a run can be described and repeated.
  CalibrateOptions options;
  RunProvenance provenance;
  std::vector<CameraReport> cameras;
  // Every pair that was estimated: the consecutive pairs cam(i) -> cam(i+1) and, with three or
  // more cameras, every other pair whose cameras see a common board; sorted by (a, b).
  std::vector<PairReport> pairs;
  RigReport rig;
  std::vector<std::string> warnings;  // skipped files, frames only some cameras have, ...
  StageTimes times;

  // True when every pair has a recommended model.
  bool AllPairsCalibrated() const;
  // Why no calibration may be written (exit status 3), one sentence each: cameras whose
  // intrinsics are unobservable, pairs without a usable model. Empty when all is well.
  std::vector<std::string> Refusals() const;
};

// The rig's transform mapping camera `from` into camera `to`, when both are connected.
std::optional<Rigid3> RigTransform(const CalibrationReport& report, int to, int from);

// T_cn_cnm1 and its covariance from an estimator's T_a_b and covariance.
Rigid3 ToCnCnm1(const EstimationResult& estimate);
Matrix6d ToCnCnm1Covariance(const EstimationResult& estimate);

}  // namespace rigcal
