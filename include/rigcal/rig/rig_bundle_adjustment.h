// Pixel-level maximum likelihood for a rig of N cameras: a joint bundle adjustment of the
// extrinsics, the board poses of every frame and, optionally, the intrinsics and the
// board-to-board transforms, over every detected corner of every camera. This is what
// cv::stereoCalibrate does for two cameras (Model A, AX=B), for any number of cameras, and with
// several rigidly connected boards it is Model B (AX=YB) at pixel level.
//
// Frames and unknowns (README "Conventions" naming, T_a_b maps points in b into a):
//   T_camk_cam0  per camera k >= 1: the extrinsics, camera 0's frame into camera k's
//                (camchain.yaml's T_cn_cnm1 for k = 1; identity for k = 0, not estimated);
//   T_cam0_ref   per frame (and per board with BoardTopology::kIndependent): the pose of the
//                reference board `ref` in camera 0 at that instant (for frames that only
//                camera k sees it is still expressed in camera 0, through T_camk_cam0);
//   T_ref_board  per board other than the reference (kRigid only): the board-to-board
//                transform, static over the sequence (Model B's Y = T_w_v with w = ref);
//   intrinsics   per camera, fixed or free.
// Corner i of board b seen by camera k in frame f has the residual (RigReprojectionError)
//   r_i = ( Project(K_k, T_camk_cam0 * T_cam0_ref(f) * T_ref_b * p_i) - u_i ) / sigma_k.
// In the paper's terms for the pair (cam0, camk): A = P_w_a = T_cam0_ref^-1 (w = ref board),
// X = T_a_b = T_camk_cam0^-1, B = P_w_b; Model B's Y = T_ref_board.
//
// Covariance: the inverse of the Gauss-Newton information J^T W J at the estimate (robust loss
// not applied), marginalised over the board poses and, when free, over the intrinsics and the
// board-to-board transforms (Schur complement; the same numbers as ceres::Covariance over the
// Se3LeftManifold tangents, see the tests). Each transform's 6x6 covariance is over [omega; v]
// of the LEFT perturbation T = ExpSE3(delta) * T_hat (rad, m), README, "Conventions". With
// PixelNoiseModel::kResiduals the pixel sigma of each camera is estimated from its residuals, so
// the covariance includes the measured scatter.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/data/board_pose.h"

namespace rigcal {

// How the boards of a TargetSet relate to each other over the sequence.
enum class BoardTopology {
  // Boards fixed to each other (one rigid target, or Model B's two boards): per frame one pose
  // of the reference board, per other board one static T_ref_board.
  kRigid,
  // Boards move independently: one pose per frame and board, no board-to-board unknowns.
  kIndependent,
};
// "rigid" or "independent".
const char* BoardTopologyName(BoardTopology topology);

struct RigBundleAdjustmentOptions {
  // Which cameras' intrinsics are refined: empty = none (all fixed); one entry = the same for
  // every camera; otherwise one entry per camera.
  std::vector<bool> refine_intrinsics;
  BoardTopology board_topology = BoardTopology::kRigid;
  // Board id of the reference board of kRigid (its T_ref_board is the identity); -1 = the
  // board with the most corners in camera 0's views (Model B's w: camera a's board).
  int reference_board_id = -1;

  // Pixel noise: kResiduals estimates sigma from the residuals, sigma^2 = sum |r|^2 / (2N - P)
  // (per camera when per_camera_sigma, with the global dof ratio; P = free parameters), and
  // weights every corner by it; kDetectorSigma uses each corner's sigma_px; kFixed uses
  // fixed_sigma_px for every corner.
  PixelNoiseModel noise_model = PixelNoiseModel::kResiduals;
  bool per_camera_sigma = true;
  double fixed_sigma_px = 0.2;       // > 0, pixels
  double min_residual_sigma_px = 0;  // >= 0, pixels: floor of the kResiduals sigma

  // Huber loss scale, pixels (> 0), or 0 for plain least squares. Applied to each corner's
  // residual in pixels; the covariance is computed without it.
  double huber_loss_px = 1.0;

  // Outlier corners: after a solve, corners whose squared whitened residual exceeds the
  // chi2(2) quantile with upper-tail probability p = min(outlier_probability, 0.1 / corners)
  // (-2 ln p; 23.0 for 1e-5; the cap keeps the expected number of good corners rejected by
  // chance below 0.1 on large problems) are rejected, largest first, at most
  // max_outlier_fraction of all corners, and the problem is solved again; up to
  // max_rejection_rounds rounds.
  bool reject_outliers = true;
  double outlier_probability = 1e-5;  // (0, 1)
  double max_outlier_fraction = 0.1;  // [0, 1)
  // Outlier views (one camera, frame and board): RMS > max(view_outlier_min_rms_px,
  // view_outlier_rms_factor * median view RMS) rejects the whole view in the same rounds.
  double view_outlier_rms_factor = 4.0;  // > 1
  double view_outlier_min_rms_px = 2.0;  // > 0
  int max_rejection_rounds = 3;          // >= 0

  // Views with fewer corners are not used (>= 4).
  int min_corners_per_view = 6;
  // Ceres Levenberg-Marquardt limits per solve.
  int max_iterations = 100;  // >= 1
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  int num_threads = 1;  // >= 1

  // Compute the covariances and the observability diagnosis.
  bool compute_covariance = true;
  // Thresholds on the eigenvalues of the normalised information of each T_camk_cam0 (see
  // RigCameraResult::observability): below `unobservable` the status is kUnobservable.
  double unobservable_eigenvalue = 1e-4;
  double weak_eigenvalue = 1e-2;

  // Throws InputError (field = the member's name) naming the value and the broken constraint.
  void Check() const;
};

// Starting values. T_cam_cam0 and board_poses are required (one per camera; entry 0 of
// T_cam_cam0 ignored); the maps may be empty: missing board-to-board transforms and frame
// poses are initialised from each view's single-view pose (board_poses) chained through the
// extrinsics (a frame seen only by camera k gets
// T_cam0_ref = T_camk_cam0^-1 T_camk_board T_ref_board^-1).
struct RigInitialGuess {
  std::vector<Rigid3> T_cam_cam0;        // T_camk_cam0, e.g. from InitializeRigExtrinsics
  // Required, one per camera (not owned): the camera's single-view board poses, as
  // EstimateBoardPoses (pose/board_pose.h) computes them with cameras[k] from observations[k],
  // the caller's per-camera state. They start the views' poses; a view whose pose is missing,
  // failed or kFlipped is rejected before the adjustment. Nothing here estimates them again.
  std::vector<const CameraBoardPoses*> board_poses;
  std::map<int, Rigid3> T_ref_board;     // board id -> T_ref_board (kRigid)
  std::map<std::pair<std::string, int>, Rigid3> T_cam0_board;  // (frame id, board id)
};

// A view (camera, frame, board) left out of the adjustment, and why.
struct RigRejectedView {
  int camera = 0;
  std::string frame_id;
  int board_id = 0;
  std::string reason;   // e.g. "too few corners (4 < 6)", "RMS 5.1 px > 2.0 px"
  double rms_px = 0.0;  // at rejection (0 when never adjusted)
};

struct RigCameraResult {
  std::string camera_name;
  // Final camera (refined intrinsics when free, else the input's).
  Camera camera;
  bool intrinsics_refined = false;
  // Covariance of camera.params in storage order (pixels^2 for fx..cy), marginal over every
  // other unknown; empty when the intrinsics are fixed or no covariance was computed.
  Eigen::MatrixXd intrinsics_cov;
  // T_camk_cam0 and its 6x6 left-perturbation covariance over [omega; v] (rad, m), marginal
  // over everything else. Identity and NaN for camera 0.
  Rigid3 T_cam_cam0;
  Matrix6d cov = Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN());
  // Pixel sigma that weighted this camera's corners (kResiduals: the estimate), pixels.
  double sigma_px = 0.0;
  // sqrt(sum |r_i|^2 / N) over the used corners, pixels (cv::calibrateCamera's definition).
  double rms_px = 0.0;
  int num_corners = 0;
  int num_corners_rejected = 0;  // by the outlier test (rejected views not included)
  int num_views = 0;
  // Eigenvalues of the normalised information of T_camk_cam0 (6x6, marginal): F_n = S F S / K
  // with S = diag(s_rot I3, s_trans I3) the RMS single-view pose sigmas of camera k's views
  // and K their number, as estimation_result.h. Empty for camera 0.
  ObservabilityDiagnosis observability;
  // s_rot (rad) and s_trans (m) of that normalisation: RMS per-axis sigmas of the single-view
  // board poses T_camk_board at this camera's sigma_px.
  double view_sigma_rot = 0.0;
  double view_sigma_trans = 0.0;
};

// T_ref_board of one board (kRigid), with its covariance (same convention; NaN for the
// reference board).
struct RigBoardResult {
  int board_id = 0;
  Rigid3 T_ref_board;
  Matrix6d cov = Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// One adjusted board pose: T_cam0_ref of `frame_id` (kIndependent: T_cam0_board of board_id).
struct RigFramePose {
  std::string frame_id;
  int board_id = 0;  // the reference board for kRigid
  Rigid3 T_cam0_board;
  int num_corners = 0;
};

struct RigBundleAdjustmentResult {
  EstimationStatus status = EstimationStatus::kFailed;
  std::string message;
  std::vector<RigCameraResult> cameras;
  int reference_board_id = -1;
  std::vector<RigBoardResult> boards;  // kRigid: every board, the reference first
  std::vector<RigFramePose> frame_poses;
  // Joint covariance of [delta_1; ...; delta_{N-1}] of T_camk_cam0, k = 1..N-1 (6(N-1) square).
  Eigen::MatrixXd extrinsics_cov;
  // Over all cameras: RMS as above; chi2 = sum of squared whitened residuals (no robust loss),
  // dof = 2 N_corners - free parameters.
  double rms_px = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof = 0.0;
  int num_corners_used = 0;
  int num_corners_rejected = 0;
  int num_frames_used = 0;
  std::vector<std::string> used_frames;
  std::vector<RigRejectedView> rejected_views;
  int iterations = 0;  // summed over all solves
  std::string termination;
  double solve_seconds = 0.0;

  bool IsUsable() const { return status == EstimationStatus::kOk; }
  // The pair (camera a, camera b) as an estimator result: T_a_b = T_cama_camb (maps camera b's
  // points into camera a), its covariance from extrinsics_cov, xi norm and sigma, chi2, and the
  // observability of the pair. For results.json's pair (cam(n-1), camn) call Pair(n-1, n) and
  // write T_a_b.Inverse() as T_cn_cnm1.
  EstimationResult Pair(int a, int b) const;
  // Multi-line summary: status, per camera RMS, sigma, extrinsics with sigmas, rejections.
  std::string BriefReport() const;
};

// Runs the adjustment. cameras[k] and observations[k] belong to camera k; observations of
// boards that `targets` lacks are ignored. Expected failures (no usable view, solver failure,
// boards not connected) give kFailed with a message; singular or weak information gives
// kUnobservable with the diagnosis. Throws CheckError when options.Check() fails or the sizes
// disagree, InputError for an invalid camera.
RigBundleAdjustmentResult RunRigBundleAdjustment(
    const std::vector<Camera>& cameras, const std::vector<CameraObservations>& observations,
    const TargetSet& targets, const RigInitialGuess& initial,
    const RigBundleAdjustmentOptions& options = RigBundleAdjustmentOptions());

}  // namespace rigcal
