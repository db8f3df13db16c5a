// Ceres cost functor for the reprojection of a board corner into camera k of a rig, through a
// chain of 1 to 3 rigid transforms, header-only and templated on the camera model
// (camera_models.h), so distortion has one implementation in rigcal.
//
// Residual (2-vector, dimensionless: pixels divided by sigma_px):
//   r = ( Model::Project(intrinsics, T_1 * ... * T_n * point_in_board) - pixel ) / sigma_px
// with the chain that the rig bundle adjustment (rig_bundle_adjustment.h) uses:
//   n = 1:  T_cam0_ref                                     camera 0, reference board
//   n = 2:  T_camk_cam0 * T_cam0_ref                       camera k, reference board
//           T_cam0_ref * T_ref_board                       camera 0, another board
//   n = 3:  T_camk_cam0 * T_cam0_ref * T_ref_board         camera k, another board
// (n = 1 is BoardReprojectionError, pose/reprojection_error.h.)
//
// Parameter blocks, in this order:
//   intrinsics[Model::kNumParams]  the model's parameters in its storage order
//                                  (e.g. [fx, fy, cx, cy, k1, k2, p1, p2]); constant when
//                                  the intrinsics are fixed.
//   n transform blocks [7]         T_1, ..., T_n, each [qx, qy, qz, qw, tx, ty, tz] (Eigen
//                                  quaternion order, then metres): the block of
//                                  geometry/se3_manifold.h; with Se3LeftManifold Ceres'
//                                  tangent is the left perturbation [omega; v] of
//                                  README, "Conventions".
// When the point falls behind the camera (z <= 0) the functor returns false and Ceres rejects
// the step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>

namespace rigcal {

template <typename CameraModel, int kNumTransforms>
class RigReprojectionError {
  static_assert(kNumTransforms >= 1 && kNumTransforms <= 3, "1 to 3 transforms");

 public:
  static constexpr int kNumIntrinsics = CameraModel::kNumParams;

  // `pixel`: the detected corner (pixels, OpenCV convention); `point_in_board`: the corner in
  // the board frame (metres); `sigma_px` > 0 scales the residual.
  RigReprojectionError(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point_in_board,
                       double sigma_px = 1.0)
      : pixel_(pixel), point_in_board_(point_in_board), inv_sigma_(1.0 / sigma_px) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, T* residuals) const {
    return Residual(intrinsics, Apply(t1, Point<T>()), residuals);
  }
  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, const T* t2, T* residuals) const {
    return Residual(intrinsics, Apply(t1, Apply(t2, Point<T>())), residuals);
  }
  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, const T* t2, const T* t3,
                  T* residuals) const {
    return Residual(intrinsics, Apply(t1, Apply(t2, Apply(t3, Point<T>()))),
                    residuals);
  }

  // The autodiff cost function (residual 2, blocks kNumIntrinsics and kNumTransforms x 7).
  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     const Eigen::Vector3d& point_in_board,
                                     double sigma_px = 1.0) {
    auto* functor = new RigReprojectionError(pixel, point_in_board, sigma_px);
    if constexpr (kNumTransforms == 1) {
      return new ceres::AutoDiffCostFunction<RigReprojectionError, 2, kNumIntrinsics, 7>(functor);
    } else if constexpr (kNumTransforms == 2) {
      return new ceres::AutoDiffCostFunction<RigReprojectionError, 2, kNumIntrinsics, 7, 7>(
          functor);
    } else {
      return new ceres::AutoDiffCostFunction<RigReprojectionError, 2, kNumIntrinsics, 7, 7, 7>(
          functor);
    }
  }

 private:
  template <typename T>
  Eigen::Matrix<T, 3, 1> Point() const {
    return point_in_board_.cast<T>();
  }

  // T * p for T stored as [qx, qy, qz, qw, tx, ty, tz].
  template <typename T>
  static Eigen::Matrix<T, 3, 1> Apply(const T* transform, const Eigen::Matrix<T, 3, 1>& p) {
    const Eigen::Quaternion<T> q(transform[3], transform[0], transform[1], transform[2]);
    return q * p + Eigen::Matrix<T, 3, 1>(transform[4], transform[5], transform[6]);
  }

  template <typename T>
  bool Residual(const T* intrinsics, const Eigen::Matrix<T, 3, 1>& point_in_cam,
                T* residuals) const {
    T projected[2];
    if (!CameraModel::Project(intrinsics, point_in_cam.data(), projected)) return false;
    residuals[0] = (projected[0] - T(pixel_.x())) * T(inv_sigma_);
    residuals[1] = (projected[1] - T(pixel_.y())) * T(inv_sigma_);
    return true;
  }

  Eigen::Vector2d pixel_;
  Eigen::Vector3d point_in_board_;
  double inv_sigma_;
};

}  // namespace rigcal
