// Ceres cost functor for the reprojection of a board corner, header-only and
// templated on the camera model (camera_models.h), so distortion has one
// implementation in rigcal.
//
// Residual (2-vector, dimensionless: pixels divided by sigma_px):
//   r = ( Model::Project(intrinsics, T_cam_board * point_in_board) - pixel ) / sigma_px
// Parameter blocks, in this order:
//   intrinsics[Model::kNumParams]  the model's parameters in its storage order
//                                  (e.g. [fx, fy, cx, cy, k1, k2, p1, p2]);
//                                  hold it constant for pose-only refinement.
//   cam_from_board[7]              T_cam_board as [qx, qy, qz, qw, tx, ty, tz]
//                                  (Eigen quaternion order, then metres), the
//                                  block of geometry/se3_manifold.h; use
//                                  Se3LeftManifold so that Ceres' tangent is the
//                                  left perturbation [omega; v] of README, "Conventions".
// When the point falls behind the camera (z <= 0) the functor returns false and
// Ceres rejects the step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>

namespace rigcal {

template <typename CameraModel>
class BoardReprojectionError {
 public:
  static constexpr int kNumIntrinsics = CameraModel::kNumParams;

  // `pixel`: the detected corner (pixels, OpenCV convention); `point_in_board`:
  // the corner in the board frame (metres); `sigma_px` > 0 scales the residual.
  BoardReprojectionError(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point_in_board,
                         double sigma_px = 1.0)
      : pixel_(pixel), point_in_board_(point_in_board), inv_sigma_(1.0 / sigma_px) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* cam_from_board, T* residuals) const {
    const Eigen::Quaternion<T> q(cam_from_board[3], cam_from_board[0], cam_from_board[1],
                                 cam_from_board[2]);
    const Eigen::Matrix<T, 3, 1> t(cam_from_board[4], cam_from_board[5], cam_from_board[6]);
    const Eigen::Matrix<T, 3, 1> point_in_cam = q * point_in_board_.cast<T>() + t;
    T projected[2];
    if (!CameraModel::Project(intrinsics, point_in_cam.data(), projected)) return false;
    residuals[0] = (projected[0] - T(pixel_.x())) * T(inv_sigma_);
    residuals[1] = (projected[1] - T(pixel_.y())) * T(inv_sigma_);
    return true;
  }

  // The autodiff cost function (residual 2, blocks kNumIntrinsics and 7).
  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     const Eigen::Vector3d& point_in_board,
                                     double sigma_px = 1.0) {
    return new ceres::AutoDiffCostFunction<BoardReprojectionError, 2, kNumIntrinsics, 7>(
        new BoardReprojectionError(pixel, point_in_board, sigma_px));
  }

 private:
  Eigen::Vector2d pixel_;
  Eigen::Vector3d point_in_board_;
  double inv_sigma_;
};

}  // namespace rigcal
