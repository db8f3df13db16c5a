// Intrinsic calibration of one camera from its board observations.
//
// 1. Initialisation: cv::initCameraMatrix2D (Zhang's closed form from the
//    boards' homographies, principal point at the image centre), zero
//    distortion; each frame's board pose by planar PnP (board_pose.h).
// 2. Frames whose board is seen from the other side than in the majority of
//    frames (a mirrored corner order, e.g. a flipped checkerboard) are rejected.
// 3. Ceres bundle adjustment of the intrinsics and every frame's T_cam_board
//    (BoardReprojectionError, Se3LeftManifold), residuals in pixels with a
//    Huber loss.
// 4. Frames whose reprojection RMS exceeds max(outlier_min_rms_px,
//    outlier_rms_factor * median frame RMS) are rejected and the adjustment
//    re-run, up to max_rejection_rounds times.
// 5. Intrinsics covariance: sigma^2 (J^T J)^-1 marginalised over the poses
//    (ceres::Covariance), sigma^2 = sum |r|^2 / (2N - P) (N corners, P free parameters).
//
// Every corner is one observation (frames are per board: a frame seeing two
// boards gives two "frames" with the same frame_id).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/pose/board_pose.h"

namespace rigcal {

struct IntrinsicsCalibrationOptions {
  // Huber loss scale, pixels (> 0), or 0 for plain least squares.
  double huber_loss_px = 1.0;
  // Frame rejection: RMS > max(outlier_min_rms_px, outlier_rms_factor * median RMS).
  double outlier_rms_factor = 3.0;   // > 1
  double outlier_min_rms_px = 1.0;   // > 0, pixels
  int max_rejection_rounds = 3;      // >= 0
  // Reject frames whose board faces the other way from the majority.
  bool reject_flipped = true;
  // Frames with fewer corners are not used (>= 4).
  int min_corners_per_frame = 8;
  // Fewer usable frames: the calibration fails (>= 2).
  int min_frames = 3;
  // Ceres iterations per adjustment (>= 1).
  int max_iterations = 200;
  // Compute the intrinsics' covariance (ceres::Covariance).
  bool compute_covariance = true;
  // Start from this camera instead of the closed-form initialisation (used when
  // its model and image size are the calibration's; model selection warm-starts
  // its cross-validation folds from the fit on all frames).
  std::optional<Camera> initial_camera;
  // Options of the final board poses (the pose covariances are conditioned on
  // the calibrated intrinsics).
  BoardPoseOptions pose_options;

  // Throws InputError (field = the member's name) naming the value and the broken constraint.
  void Check() const;
};

struct RejectedFrame {
  std::string frame_id;
  int board_id = 0;
  std::string reason;   // e.g. "RMS 4.1 px > 1.2 px (3 x median 0.4 px)"
  double rms_px = 0.0;  // at rejection (0 when no pose could be computed)
};

struct IntrinsicsCalibrationResult {
  bool success = false;
  std::string message;  // why it failed, or a one-line summary
  Camera initial_camera;
  Camera camera;  // calibrated (model, size from the input)
  // Covariance of camera.params in their storage order (pixels^2 for fx, fy,
  // cx, cy; unitless for distortion), or empty when not computed / singular.
  Eigen::MatrixXd covariance;
  // Per-corner RMS over the used frames, pixels: sqrt(sum |r_i|^2 / N), as cv::calibrateCamera.
  double rms_px = 0.0;
  int num_frames_used = 0;
  int num_corners_used = 0;
  // Final board poses of the used frames (from EstimateBoardPose with the
  // calibrated intrinsics, pose_options).
  std::vector<BoardPose> poses;
  std::vector<RejectedFrame> rejected;

  // Square roots of the covariance's diagonal (empty when there is none).
  Eigen::VectorXd StdDev() const;
  // Multi-line: model, parameters with sigmas, RMS, frames used, rejected frames.
  std::string BriefReport() const;
};

// Calibrates a `model_id` camera of size observations.width x height from
// every board observation. Expected failures (too few frames, diverged
// adjustment) are reported in the result; throws CheckError when
// options.Check() fails or the image size is not positive.
IntrinsicsCalibrationResult CalibrateIntrinsics(
    CameraModelId model_id, const CameraObservations& observations,
    const IntrinsicsCalibrationOptions& options = IntrinsicsCalibrationOptions());

}  // namespace rigcal
