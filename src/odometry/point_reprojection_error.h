// Ceres cost functor for the reprojection of a map point into a frame. Its point
// is a parameter and its intrinsics are constants, so it is not rigcal's
// reprojection functor itself but is built from the same two helpers
// (camera/reprojection_error.h): one projection, one residual.
//
// Residual (2-vector, pixels):
//   r = Model::Project(intrinsics, T_cam_world * point_in_world) - pixel
// Parameter blocks, in this order:
//   cam_from_world[7]   T_cam_world as [qx, qy, qz, qw, tx, ty, tz] (Eigen
//                       quaternion order, then VO units), the block of
//                       geometry/se3_manifold.h (use Se3LeftManifold);
//   point_in_world[3]   the point, VO units.
// Returns false (Ceres rejects the step) when the point is behind the camera.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>

#include "rigcal/camera/reprojection_error.h"

namespace rigcal::vo {

template <typename CameraModel>
class PointReprojectionError {
 public:
  static constexpr int kNumIntrinsics = CameraModel::kNumParams;

  // `intrinsics`: kNumIntrinsics values in the model's storage order (copied);
  // `pixel`: the observation, pixels.
  PointReprojectionError(const double* intrinsics, const Eigen::Vector2d& pixel) : pixel_(pixel) {
    for (int i = 0; i < kNumIntrinsics; ++i) intrinsics_[i] = intrinsics[i];
  }

  template <typename T>
  bool operator()(const T* cam_from_world, const T* point_in_world, T* residuals) const {
    const Eigen::Matrix<T, 3, 1> p(point_in_world[0], point_in_world[1], point_in_world[2]);
    T params[kNumIntrinsics];
    for (int i = 0; i < kNumIntrinsics; ++i) params[i] = T(intrinsics_[i]);
    return ReprojectionResidual<CameraModel>(params, TransformPoint(cam_from_world, p), pixel_,
                                             1.0, residuals);
  }

  // The autodiff cost function (residual 2, blocks 7 and 3).
  static ceres::CostFunction* Create(const double* intrinsics, const Eigen::Vector2d& pixel) {
    return new ceres::AutoDiffCostFunction<PointReprojectionError, 2, 7, 3>(
        new PointReprojectionError(intrinsics, pixel));
  }

 private:
  std::array<double, kNumIntrinsics> intrinsics_;
  Eigen::Vector2d pixel_;
};

}  // namespace rigcal::vo
