// Board poses as plain data: for one camera, frame and board, T_cam_board
// (maps board points into the camera frame: p_cam = T_cam_board * p_board)
// with its 6x6 covariance, reprojection RMS and a quality flag, as
// EstimateBoardPoses (pose/board_pose.h, which explains the covariance and how
// the intrinsics' uncertainty enters) computes them and every estimator reads
// them.
//
// Direction: rigcal stores T_cam_board (what PnP estimates). The estimators of
// Models A/B/C take the camera's pose in the board frame, T_board_cam (the
// paper's P_wa with w = the board); BoardPose::BoardFromCam() gives it with the
// covariance transported (covariance_propagation.h).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/data/measurements.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// Where the pixel noise sigma that scales a pose covariance comes from.
enum class PixelNoiseModel {
  // sigma^2 = sum_i |r_i|^2 / (2N - 6) of the pose's own fit (N corners): the
  // measured scatter, including model and print errors the detector ignores.
  kResiduals,
  // Each corner's CornerObservation::sigma_px (the detector's estimate); the
  // refinement is then weighted by 1 / sigma_px^2 as well.
  kDetectorSigma,
  // BoardPoseOptions::fixed_sigma_px for every corner.
  kFixed,
};
// "residuals", "detector", "fixed".
const char* PixelNoiseModelName(PixelNoiseModel model);


enum class BoardPoseQuality {
  kOk,
  kTooFewCorners,    // fewer than min_corners: no pose
  kFailed,           // PnP or the refinement failed (e.g. corners behind the camera): no pose
  kIllConditioned,   // pose and cov given, but some direction is barely determined
  kHighResidual,     // pose and cov given, RMS > max_rms_px: wrong correspondences or intrinsics
  kFlipped,          // board seen from the side opposite to the camera's other views of it
                     // (mirrored corner order); set by EstimateBoardPoses
};
// "ok", "too few corners", "failed", "ill-conditioned", "high residual", "flipped".
const char* BoardPoseQualityName(BoardPoseQuality quality);


struct BoardPose {
  std::string frame_id;  // FrameObservations::frame_id
  int board_id = 0;
  // Maps board points into the camera frame. Identity when there is no pose.
  Rigid3 T_cam_board;
  // 6x6 left-perturbation covariance of T_cam_board over [omega; v] (rad, m),
  // see the file comment. Zero when there is no pose.
  Matrix6d cov = Matrix6d::Zero();
  int num_corners = 0;
  // sqrt(sum_i |r_i|^2 / N), pixels: the RMS of the corners' reprojection
  // error vectors (the definition of cv::calibrateCamera's return value).
  double rms_px = 0.0;
  // J_K = d delta / d params (6 x N, N = camera.params.size(), params in their
  // storage order; rows [omega; v] of the left perturbation of T_cam_board): how
  // the pose moves when it is re-estimated with intrinsics params + dK (see the
  // file comment). Empty when there is no pose.
  Eigen::Matrix<double, 6, Eigen::Dynamic> d_pose_d_intrinsics;
  // The pixel sigma that scaled `cov` (for kDetectorSigma: the RMS of the corners' sigma_px).
  double sigma_px = 0.0;
  // Singular-value ratio of the depth-scaled Jacobian (see max_condition_number).
  double condition_number = 0.0;
  BoardPoseQuality quality = BoardPoseQuality::kFailed;
  std::string message;  // why the quality is not kOk

  // A pose and covariance exist (every quality except kTooFewCorners, kFailed).
  bool HasPose() const;
  // Usable for calibration: quality kOk.
  bool IsUsable() const { return quality == BoardPoseQuality::kOk; }
  // {T_cam_board, cov}.
  PoseWithCovariance CamFromBoard() const { return {T_cam_board, cov}; }
  // {T_board_cam, its covariance}: the camera's pose in the board frame (the
  // paper's P_wa, w = board), cov = Ad(T_board_cam) cov Ad(T_board_cam)^T, the
  // left-perturbation covariance in the board frame.
  PoseWithCovariance BoardFromCam() const;
  // J_K of T_board_cam, the left perturbation in the board frame:
  // -Ad(T_board_cam) d_pose_d_intrinsics (6 x N; empty when there is no pose).
  Eigen::Matrix<double, 6, Eigen::Dynamic> BoardFromCamIntrinsicsJacobian() const;
};


// Every board pose of one camera.
struct CameraBoardPoses {
  std::string camera_name;
  // One per (frame, board) observed, in the order of the input frames and boards.
  std::vector<BoardPose> poses;

  int NumUsable() const;
  // Pooled RMS of the usable poses, pixels (sqrt of the total squared error
  // over the total number of corners); 0 when none.
  double RmsPx() const;
  // The pose of `board_id` in `frame_id`, or nullptr.
  const BoardPose* Find(const std::string& frame_id, int board_id) const;
  // One line per non-usable pose and a summary line.
  std::string BriefReport() const;
};


}  // namespace rigcal
