#include "rigcal/pose/board_pose.h"

#include <cmath>
#include <map>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "planar_pnp.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/util/error.h"
#include "rigcal/util/parallel.h"

namespace rigcal {
namespace {

std::string Field(const char* name) { return std::string("BoardPoseOptions.") + name; }

// Fills cov, sigma_px, condition_number and rms_px of `pose` from the final fit.
bool ComputeCovariance(const Camera& camera, const BoardObservation& observation,
                       const BoardPoseOptions& options, BoardPose* pose) {
  const auto& corners = observation.corners;
  const int n = static_cast<int>(corners.size());
  Eigen::VectorXd residuals;
  Eigen::Matrix<double, Eigen::Dynamic, 6> jacobian;
  if (!internal::ResidualsAndJacobian(camera, corners, pose->T_cam_board, &residuals,
                                      &jacobian)) {
    return false;
  }
  const double sum_squares = residuals.squaredNorm();
  pose->rms_px = std::sqrt(sum_squares / n);
  Eigen::VectorXd weights(2 * n);  // 1 / sigma_i^2 per residual
  switch (options.noise_model) {
    case PixelNoiseModel::kResiduals: {
      const int dof = std::max(1, 2 * n - 6);
      pose->sigma_px = std::max(std::sqrt(sum_squares / dof), options.min_residual_sigma_px);
      weights.setConstant(1.0 / (pose->sigma_px * pose->sigma_px));
      break;
    }
    case PixelNoiseModel::kFixed:
      pose->sigma_px = options.fixed_sigma_px;
      weights.setConstant(1.0 / (pose->sigma_px * pose->sigma_px));
      break;
    case PixelNoiseModel::kDetectorSigma: {
      double sum_var = 0.0;
      for (int i = 0; i < n; ++i) {
        const double var = corners[i].sigma_px * corners[i].sigma_px;
        weights.segment<2>(2 * i).setConstant(1.0 / var);
        sum_var += var;
      }
      pose->sigma_px = std::sqrt(sum_var / n);
      break;
    }
  }
  const Matrix6d information = jacobian.transpose() * weights.asDiagonal() * jacobian;
  // Condition number with the translation columns in radians (times the mean depth).
  double mean_depth = 0.0;
  for (const CornerObservation& corner : corners) {
    mean_depth += (pose->T_cam_board * corner.point_in_board).norm() / n;
  }
  Eigen::Matrix<double, Eigen::Dynamic, 6> scaled = jacobian;
  scaled.rightCols<3>() *= mean_depth;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled);
  const auto& s = svd.singularValues();
  pose->condition_number = s(5) > 0.0 ? s(0) / s(5) : std::numeric_limits<double>::infinity();
  const Eigen::LDLT<Matrix6d> ldlt(information);
  if (ldlt.info() != Eigen::Success || !(s(5) > 0.0)) return false;
  Matrix6d cov = ldlt.solve(Matrix6d::Identity());
  pose->cov = 0.5 * (cov + cov.transpose());
  // Implicit function theorem on J_p^T W r(pose, params) = 0 (Gauss-Newton
  // Hessian): d pose / d params = -(J_p^T W J_p)^-1 J_p^T W J_k.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> d_residuals_d_params(
      2 * n, static_cast<int>(camera.params.size()));
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, Eigen::Dynamic> d_pixel_d_params;
    if (!camera.Project(pose->T_cam_board * corners[i].point_in_board, &pixel, nullptr,
                        &d_pixel_d_params)) {
      return false;
    }
    d_residuals_d_params.middleRows<2>(2 * i) = d_pixel_d_params;
  }
  pose->d_pose_d_intrinsics =
      -ldlt.solve(jacobian.transpose() * weights.asDiagonal() * d_residuals_d_params);
  return pose->cov.allFinite() && pose->d_pose_d_intrinsics.allFinite();
}

// Symmetrised `cov` with negative eigenvalues (round-off) clipped to 0.
Eigen::MatrixXd ClipToPsd(const Eigen::MatrixXd& cov) {
  const Eigen::MatrixXd symmetric = 0.5 * (cov + cov.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric);
  RIGCAL_CHECK(eigen.info() == Eigen::Success) << "intrinsics covariance: eigen solver failed";
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() *
         eigen.eigenvectors().transpose();
}

void CheckIntrinsicsJacobian(const BoardPose& pose, const Eigen::MatrixXd& intrinsics_cov) {
  RIGCAL_CHECK(pose.HasPose()) << "frame " << pose.frame_id << " board " << pose.board_id
                               << " has no pose";
  RIGCAL_CHECK(intrinsics_cov.rows() == intrinsics_cov.cols() &&
               intrinsics_cov.rows() == pose.d_pose_d_intrinsics.cols())
      << "intrinsics covariance is " << intrinsics_cov.rows() << "x" << intrinsics_cov.cols()
      << " but the pose of frame " << pose.frame_id << " has "
      << pose.d_pose_d_intrinsics.cols() << " intrinsics sensitivities";
  RIGCAL_CHECK(intrinsics_cov.allFinite()) << "intrinsics covariance not finite";
}

}  // namespace

void BoardPoseOptions::Check() const {
  auto fail = [](const char* name, double value, const char* constraint) {
    std::ostringstream s;
    s << value << " must be " << constraint;
    throw InputError("", Field(name), s.str());
  };
  if (min_corners < 4) fail("min_corners", min_corners, ">= 4");
  if (!(fixed_sigma_px > 0.0) || !std::isfinite(fixed_sigma_px)) {
    fail("fixed_sigma_px", fixed_sigma_px, "finite and > 0");
  }
  if (!(min_residual_sigma_px >= 0.0) || !std::isfinite(min_residual_sigma_px)) {
    fail("min_residual_sigma_px", min_residual_sigma_px, "finite and >= 0");
  }
  if (!(max_condition_number > 1.0)) fail("max_condition_number", max_condition_number, "> 1");
  if (!(max_rms_px > 0.0)) fail("max_rms_px", max_rms_px, "> 0");
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
}

BoardPose EstimateBoardPose(const Camera& camera, const BoardObservation& observation,
                            const BoardPoseOptions& options, const Rigid3* initial) {
  try {
    options.Check();
    camera.Check();
  } catch (const InputError& e) {
    RIGCAL_CHECK(false) << e.what();
  }
  BoardPose pose;
  pose.board_id = observation.board_id;
  pose.num_corners = observation.NumCorners();
  if (pose.num_corners < options.min_corners) {
    pose.quality = BoardPoseQuality::kTooFewCorners;
    pose.message = std::to_string(pose.num_corners) + " corners, fewer than min_corners " +
                   std::to_string(options.min_corners);
    return pose;
  }
  Rigid3 T_cam_board;
  if (initial != nullptr) {
    T_cam_board = *initial;
  } else if (!internal::PlanarPnp(camera, observation.corners, &T_cam_board)) {
    pose.quality = BoardPoseQuality::kFailed;
    pose.message = "planar PnP failed (corners collinear or not undistortable)";
    return pose;
  }
  std::vector<double> sigmas;
  if (options.noise_model == PixelNoiseModel::kDetectorSigma) {
    for (const CornerObservation& corner : observation.corners) sigmas.push_back(corner.sigma_px);
  }
  if (!internal::RefinePose(camera, observation.corners, sigmas, options.max_iterations,
                            &T_cam_board)) {
    pose.quality = BoardPoseQuality::kFailed;
    pose.message = "refinement failed (a corner behind the camera or the solver diverged)";
    return pose;
  }
  pose.T_cam_board = T_cam_board;
  if (!ComputeCovariance(camera, observation, options, &pose)) {
    pose.cov.setZero();
    pose.d_pose_d_intrinsics.resize(6, 0);
    pose.quality = BoardPoseQuality::kFailed;
    pose.message = "singular information matrix";
    return pose;
  }
  std::ostringstream message;
  if (pose.condition_number > options.max_condition_number) {
    pose.quality = BoardPoseQuality::kIllConditioned;
    message << "condition number " << pose.condition_number << " > max_condition_number "
            << options.max_condition_number;
  } else if (pose.rms_px > options.max_rms_px) {
    pose.quality = BoardPoseQuality::kHighResidual;
    message << "reprojection RMS " << pose.rms_px << " px > max_rms_px " << options.max_rms_px;
  } else {
    pose.quality = BoardPoseQuality::kOk;
  }
  pose.message = message.str();
  return pose;
}

CameraBoardPoses EstimateBoardPoses(const Camera& camera, const CameraObservations& observations,
                                    const BoardPoseOptions& options) {
  CameraBoardPoses result;
  result.camera_name = observations.camera_name;
  std::vector<std::pair<const FrameObservations*, const BoardObservation*>> views;
  for (const FrameObservations& frame : observations.frames) {
    for (const BoardObservation& board : frame.result.boards) views.emplace_back(&frame, &board);
  }
  result.poses.resize(views.size());
  ParallelFor(static_cast<int>(views.size()), options.num_threads, [&](int i) {
    result.poses[i] = EstimateBoardPose(camera, *views[i].second, options);
    result.poses[i].frame_id = views[i].first->frame_id;
  });
  // Per board: flag the poses whose normal sign disagrees with the majority.
  std::map<int, int> sign_sum;
  for (const BoardPose& pose : result.poses) {
    if (pose.HasPose()) sign_sum[pose.board_id] += internal::BoardNormalSign(pose.T_cam_board);
  }
  for (BoardPose& pose : result.poses) {
    if (!pose.HasPose() || sign_sum[pose.board_id] == 0) continue;  // no majority
    const int majority = sign_sum[pose.board_id] > 0 ? 1 : -1;
    if (internal::BoardNormalSign(pose.T_cam_board) != majority) {
      pose.quality = BoardPoseQuality::kFlipped;
      pose.message = "board seen from the side opposite to this camera's other views of it "
                     "(mirrored corner order?)";
    }
  }
  return result;
}

double BoardPoseNees(const BoardPose& estimate, const Rigid3& T_cam_board_true) {
  const Vector6d e = LogSE3(estimate.T_cam_board * T_cam_board_true.Inverse());
  return e.dot(estimate.cov.ldlt().solve(e));
}

double BoardPoseNees(const BoardPose& estimate, const Rigid3& T_cam_board_true,
                     const Eigen::MatrixXd& intrinsics_cov) {
  const Vector6d e = LogSE3(estimate.T_cam_board * T_cam_board_true.Inverse());
  return e.dot(CovarianceWithIntrinsics(estimate, intrinsics_cov).ldlt().solve(e));
}

Matrix6d CovarianceWithIntrinsics(const BoardPose& pose, const Eigen::MatrixXd& intrinsics_cov) {
  if (intrinsics_cov.size() == 0) return pose.cov;
  CheckIntrinsicsJacobian(pose, intrinsics_cov);
  const auto& j = pose.d_pose_d_intrinsics;
  const Matrix6d cov = pose.cov + j * ClipToPsd(intrinsics_cov) * j.transpose();
  return 0.5 * (cov + cov.transpose());
}

Eigen::MatrixXd JointCovarianceWithIntrinsics(const std::vector<const BoardPose*>& poses,
                                              const Eigen::MatrixXd& intrinsics_cov,
                                              PoseDirection direction) {
  const int p = static_cast<int>(poses.size());
  const bool with_intrinsics = intrinsics_cov.size() > 0;
  const Eigen::MatrixXd sigma_k = with_intrinsics ? ClipToPsd(intrinsics_cov) : Eigen::MatrixXd();
  const int n = static_cast<int>(sigma_k.rows());
  // Stacked J_K (6P x N) and the block-diagonal part, in the requested direction.
  Eigen::MatrixXd j_k(6 * p, n);
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(6 * p, 6 * p);
  for (int i = 0; i < p; ++i) {
    const BoardPose& pose = *poses[i];
    RIGCAL_CHECK(pose.HasPose()) << "frame " << pose.frame_id << " has no pose";
    if (with_intrinsics) CheckIntrinsicsJacobian(pose, intrinsics_cov);
    if (direction == PoseDirection::kCamFromBoard) {
      joint.block<6, 6>(6 * i, 6 * i) = pose.cov;
      if (with_intrinsics) j_k.middleRows<6>(6 * i) = pose.d_pose_d_intrinsics;
    } else {
      joint.block<6, 6>(6 * i, 6 * i) = pose.BoardFromCam().cov;
      if (with_intrinsics) j_k.middleRows<6>(6 * i) = pose.BoardFromCamIntrinsicsJacobian();
    }
  }
  if (with_intrinsics) joint += j_k * sigma_k * j_k.transpose();
  return 0.5 * (joint + joint.transpose());
}

}  // namespace rigcal
