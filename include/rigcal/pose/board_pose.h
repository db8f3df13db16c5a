// Board poses: for one camera, frame and board, the transform T_cam_board
// (maps board points into the camera frame: p_cam = T_cam_board * p_board),
// estimated from the detected corners with a known camera, with its 6x6
// covariance, reprojection RMS and a quality flag.
//
// Direction: rigcal stores T_cam_board (what PnP estimates). The estimators of
// Models A/B/C take the camera's pose in the board frame, T_board_cam (the
// paper's P_wa with w = the board); BoardPose::BoardFromCam() gives it with the
// covariance transported (covariance_propagation.h).
//
// Covariance: over the tangent [omega; v] (radians, then metres) of a LEFT
// perturbation, T_cam_board = ExpSE3(delta) * T^_cam_board (README, "Conventions"),
// i.e. delta is expressed in the camera frame. First order:
//   cov = (sum_i J_i^T W_i J_i)^-1,  J_i = d r_i / d delta = Dpi(p_i) [ -hat(p_i)  I ],
// p_i = T^_cam_board * point_in_board, W_i = I / sigma_i^2 with the pixel noise sigma_i
// of PixelNoiseModel.
//
// Intrinsics: `cov` treats the camera parameters as exact. When they were
// calibrated (with their covariance Sigma_K), their error moves every pose of
// the camera and correlates the poses of different frames. To first order
// (implicit function theorem on the pose's normal equations at the optimum,
// J_p^T W r = 0):
//   delta = J_K dK,  J_K = -(J_p^T W J_p)^-1 J_p^T W J_k   (6 x N, N camera params),
// J_k = d r / d params. BoardPose::d_pose_d_intrinsics holds J_K; the poses of
// one camera then have the joint covariance
//   C_ij = delta_ij cov_i + J_K,i Sigma_K J_K,j^T
// (JointCovarianceWithIntrinsics). When Sigma_K comes from a bundle
// adjustment over the same frames (intrinsics_calibration.h), this is exactly
// the adjustment's first-order joint covariance of the poses (the Schur
// complement of its information matrix).
//
// Algorithm: undistort the corners to the normalised plane, planar PnP
// (OpenCV IPPE, the better of its two solutions), then Ceres Levenberg-Marquardt
// on the pixel residuals through the camera model (BoardReprojectionError).
#pragma once

#include <string>
#include <vector>

#include "rigcal/camera/camera.h"
#include "rigcal/data/board_pose.h"
#include "rigcal/data/observation.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

struct BoardPoseOptions {
  // Fewer corners than this: no pose (kTooFewCorners). >= 4.
  int min_corners = 6;
  PixelNoiseModel noise_model = PixelNoiseModel::kResiduals;
  // Pixel sigma of PixelNoiseModel::kFixed, pixels, > 0.
  double fixed_sigma_px = 0.2;
  // Lower bound on the sigma of kResiduals, pixels, >= 0. Sub-pixel corner
  // fits have systematic errors of about 0.01 px (test_images/README.md) that
  // are correlated between neighbouring corners: the pose fit absorbs them, so
  // they hardly show in the residuals but do move the pose. Measured on the
  // rendered stereo sets (corner RMS ~0.011 px, residual sigma 0.008-0.010
  // px): NEES 6.7-13.8 per camera without the floor, 5.3 and 6.5 per set with
  // it (the value was chosen on those sets). Inactive on real data (0.1-0.3 px).
  double min_residual_sigma_px = 0.011;
  // Ill-conditioned (kIllConditioned) when the ratio of the largest to the
  // smallest singular value of the Jacobian, with its translation columns
  // multiplied by the board's mean depth (so both halves are in radians),
  // exceeds this. > 1. (Measured: 37-60 for a full AprilGrid at ~1 m, synthetic
  // and EuRoC; ~870 for a single tag's four corners at 6 m.)
  double max_condition_number = 500.0;
  // kHighResidual when the reprojection RMS exceeds this, pixels, > 0.
  double max_rms_px = 3.0;
  // Levenberg-Marquardt iterations of the refinement, >= 1.
  int max_iterations = 50;
  // Threads over the views in EstimateBoardPoses (0: all cores); the poses do not depend on it.
  int num_threads = 1;

  // Throws InputError (field = the member's name) naming the value and the
  // broken constraint.
  void Check() const;
};

// Estimates T_cam_board from one board observation with the known `camera`.
// `initial`, if given, replaces the PnP initialisation. Expected failures
// are reported in the result's quality; throws CheckError when options.Check()
// fails or the camera is invalid.
BoardPose EstimateBoardPose(const Camera& camera, const BoardObservation& observation,
                            const BoardPoseOptions& options = BoardPoseOptions(),
                            const Rigid3* initial = nullptr);

// EstimateBoardPose for every frame and board of `observations`. Afterwards,
// per board, the poses whose board normal points the other way from the
// majority's (the board's +z seen from the back, as a mirrored corner order
// produces: it fits the corners exactly but is the wrong pose) are flagged
// kFlipped.
CameraBoardPoses EstimateBoardPoses(const Camera& camera, const CameraObservations& observations,
                                    const BoardPoseOptions& options = BoardPoseOptions());

// Marginal covariance of T_cam_board including the intrinsics' uncertainty:
// cov + J_K Sigma_K J_K^T (left perturbation, [omega; v]). `intrinsics_cov` is
// the N x N covariance of the camera params the pose was computed with (storage
// order, e.g. IntrinsicsCalibrationResult::covariance); empty = exact
// intrinsics (returns cov). Throws CheckError when the pose has no
// d_pose_d_intrinsics or the sizes disagree.
Matrix6d CovarianceWithIntrinsics(const BoardPose& pose, const Eigen::MatrixXd& intrinsics_cov);

// Which transform a joint covariance is over.
enum class PoseDirection {
  kCamFromBoard,  // T_cam_board, perturbation in the camera frame (BoardPose::cov)
  kBoardFromCam,  // T_board_cam, perturbation in the board frame (BoardPose::BoardFromCam)
};

// Joint 6P x 6P covariance of P poses of ONE camera (all computed with the same
// intrinsics) over the stacked left perturbations [delta_0; delta_1; ...]:
//   C_ij = delta_ij cov_i + J_K,i Sigma_K J_K,j^T
// (transported to T_board_cam for kBoardFromCam: blocks A_i C_ij A_j^T,
// A_i = -Ad(T_board_cam,i)). Empty `intrinsics_cov`: block-diagonal (poses of
// different frames independent, exact intrinsics). `intrinsics_cov` must be
// symmetric positive semi-definite; it is symmetrised and its negative
// eigenvalues (round-off) clipped to 0, so the result is positive definite
// whenever every cov_i is. Throws CheckError for a pose without a pose or
// mismatched sizes.
Eigen::MatrixXd JointCovarianceWithIntrinsics(const std::vector<const BoardPose*>& poses,
                                              const Eigen::MatrixXd& intrinsics_cov,
                                              PoseDirection direction = PoseDirection::kCamFromBoard);

// Normalised estimation error squared of `estimate` against the true
// T_cam_board: e^T cov^-1 e with e = LogSE3(T_est * T_true^-1) (the left
// perturbation). Its mean over many poses is 6 when the covariances are right.
double BoardPoseNees(const BoardPose& estimate, const Rigid3& T_cam_board_true);
// As BoardPoseNees with the covariance CovarianceWithIntrinsics(estimate, intrinsics_cov).
double BoardPoseNees(const BoardPose& estimate, const Rigid3& T_cam_board_true,
                     const Eigen::MatrixXd& intrinsics_cov);

}  // namespace rigcal
