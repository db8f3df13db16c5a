#include "rigcal/data/board_pose.h"

#include <cmath>
#include <sstream>

#include "rigcal/geometry/covariance_propagation.h"

namespace rigcal {

const char* PixelNoiseModelName(PixelNoiseModel model) {
  switch (model) {
    case PixelNoiseModel::kResiduals:
      return "residuals";
    case PixelNoiseModel::kDetectorSigma:
      return "detector";
    case PixelNoiseModel::kFixed:
      return "fixed";
  }
  return "unknown";
}

const char* BoardPoseQualityName(BoardPoseQuality quality) {
  switch (quality) {
    case BoardPoseQuality::kOk:
      return "ok";
    case BoardPoseQuality::kTooFewCorners:
      return "too few corners";
    case BoardPoseQuality::kFailed:
      return "failed";
    case BoardPoseQuality::kIllConditioned:
      return "ill-conditioned";
    case BoardPoseQuality::kHighResidual:
      return "high residual";
    case BoardPoseQuality::kFlipped:
      return "flipped";
  }
  return "unknown";
}

bool BoardPose::HasPose() const {
  return quality != BoardPoseQuality::kTooFewCorners && quality != BoardPoseQuality::kFailed;
}

PoseWithCovariance BoardPose::BoardFromCam() const {
  return {T_cam_board.Inverse(), InverseCovariance(T_cam_board, cov)};
}

Eigen::Matrix<double, 6, Eigen::Dynamic> BoardPose::BoardFromCamIntrinsicsJacobian() const {
  if (d_pose_d_intrinsics.cols() == 0) return d_pose_d_intrinsics;
  return -Adjoint(T_cam_board.Inverse()) * d_pose_d_intrinsics;
}

int CameraBoardPoses::NumUsable() const {
  int count = 0;
  for (const BoardPose& pose : poses) count += pose.IsUsable() ? 1 : 0;
  return count;
}

double CameraBoardPoses::RmsPx() const {
  double sum = 0.0;
  int n = 0;
  for (const BoardPose& pose : poses) {
    if (!pose.IsUsable()) continue;
    sum += pose.rms_px * pose.rms_px * pose.num_corners;
    n += pose.num_corners;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

const BoardPose* CameraBoardPoses::Find(const std::string& frame_id, int board_id) const {
  for (const BoardPose& pose : poses) {
    if (pose.frame_id == frame_id && pose.board_id == board_id) return &pose;
  }
  return nullptr;
}

std::string CameraBoardPoses::BriefReport() const {
  std::ostringstream s;
  for (const BoardPose& pose : poses) {
    if (pose.IsUsable()) continue;
    s << camera_name << " frame " << pose.frame_id << " board " << pose.board_id << ": "
      << BoardPoseQualityName(pose.quality) << " (" << pose.message << ")\n";
  }
  s << camera_name << ": " << NumUsable() << " of " << poses.size()
    << " board poses usable, reprojection RMS " << RmsPx() << " px\n";
  return s.str();
}

}  // namespace rigcal
