// rigcal's one reprojection functor for Ceres: a known 3D point, carried into
// the camera through a chain of 1 to 3 rigid transforms, projected with the
// camera model and compared with its detected pixel. Header-only and templated
// on the camera model (camera_models.h), so projection and distortion have one
// implementation; every pixel-level problem in rigcal (board poses and
// intrinsics in pose/, the rig in rig/, visual odometry in odometry/) builds
// its residuals from it or, when its point is a parameter, from the two
// helpers below.
//
// Residual (2-vector, dimensionless: pixels divided by sigma_px):
//   r = ( Model::Project(intrinsics, T_1 * ... * T_n * point) - pixel ) / sigma_px
// Parameter blocks, in this order:
//   intrinsics[Model::kNumParams]  the model's parameters in its storage order
//                                  (e.g. [fx, fy, cx, cy, k1, k2, p1, p2]); hold it
//                                  constant when the intrinsics are known.
//   n transform blocks [7]         T_1, ..., T_n, each [qx, qy, qz, qw, tx, ty, tz]
//                                  (Eigen quaternion order, then metres): the block of
//                                  geometry/se3_manifold.h; with Se3LeftManifold Ceres'
//                                  tangent is the left perturbation [omega; v] of
//                                  README, "Conventions".
// When the point falls behind the camera the model's Project fails, the functor
// returns false and Ceres rejects the step.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>
#include <ceres/problem.h>

#include <cmath>
#include <vector>

#include "rigcal/camera/camera.h"

namespace rigcal {

// Keeps an intrinsics block inside the model's bounds (CameraModelBounds in
// camera.h: omni xi >= 0, ds alpha in [0, 1], ...), so a step cannot leave
// the region where the model is defined. No bound for the pinhole models.
inline void SetCameraModelBounds(ceres::Problem* problem, CameraModelId model_id,
                                 double* intrinsics) {
  std::vector<double> lower, upper;
  CameraModelBounds(model_id, &lower, &upper);
  for (size_t i = 0; i < lower.size(); ++i) {
    if (std::isfinite(lower[i])) problem->SetParameterLowerBound(intrinsics, static_cast<int>(i), lower[i]);
    if (std::isfinite(upper[i])) problem->SetParameterUpperBound(intrinsics, static_cast<int>(i), upper[i]);
  }
}

// T * p for T stored as [qx, qy, qz, qw, tx, ty, tz].
template <typename T>
Eigen::Matrix<T, 3, 1> TransformPoint(const T* transform, const Eigen::Matrix<T, 3, 1>& p) {
  const Eigen::Quaternion<T> q(transform[3], transform[0], transform[1], transform[2]);
  return q * p + Eigen::Matrix<T, 3, 1>(transform[4], transform[5], transform[6]);
}

// residuals = (CameraModel::Project(intrinsics, point_in_cam) - pixel) * inv_sigma; false when
// the point does not project.
template <typename CameraModel, typename T>
bool ReprojectionResidual(const T* intrinsics, const Eigen::Matrix<T, 3, 1>& point_in_cam,
                          const Eigen::Vector2d& pixel, double inv_sigma, T* residuals) {
  T projected[2];
  if (!CameraModel::Project(intrinsics, point_in_cam.data(), projected)) return false;
  residuals[0] = (projected[0] - T(pixel.x())) * T(inv_sigma);
  residuals[1] = (projected[1] - T(pixel.y())) * T(inv_sigma);
  return true;
}

template <typename CameraModel, int kNumTransforms>
class ReprojectionError {
  static_assert(kNumTransforms >= 1 && kNumTransforms <= 3, "1 to 3 transforms");

 public:
  static constexpr int kNumIntrinsics = CameraModel::kNumParams;

  // `pixel`: the detected corner (pixels, OpenCV convention); `point`: the corner in the frame
  // of the last transform (a board, metres); `sigma_px` > 0 scales the residual.
  ReprojectionError(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point,
                    double sigma_px = 1.0)
      : pixel_(pixel), point_(point), inv_sigma_(1.0 / sigma_px) {}

  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, T* residuals) const {
    return Residual(intrinsics, TransformPoint(t1, Point<T>()), residuals);
  }
  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, const T* t2, T* residuals) const {
    return Residual(intrinsics, TransformPoint(t1, TransformPoint(t2, Point<T>())), residuals);
  }
  template <typename T>
  bool operator()(const T* intrinsics, const T* t1, const T* t2, const T* t3,
                  T* residuals) const {
    return Residual(intrinsics,
                    TransformPoint(t1, TransformPoint(t2, TransformPoint(t3, Point<T>()))),
                    residuals);
  }

  // The autodiff cost function (residual 2, blocks kNumIntrinsics and kNumTransforms x 7).
  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point,
                                     double sigma_px = 1.0) {
    auto* functor = new ReprojectionError(pixel, point, sigma_px);
    if constexpr (kNumTransforms == 1) {
      return new ceres::AutoDiffCostFunction<ReprojectionError, 2, kNumIntrinsics, 7>(functor);
    } else if constexpr (kNumTransforms == 2) {
      return new ceres::AutoDiffCostFunction<ReprojectionError, 2, kNumIntrinsics, 7, 7>(
          functor);
    } else {
      return new ceres::AutoDiffCostFunction<ReprojectionError, 2, kNumIntrinsics, 7, 7, 7>(
          functor);
    }
  }

 private:
  template <typename T>
  Eigen::Matrix<T, 3, 1> Point() const {
    return point_.cast<T>();
  }
  template <typename T>
  bool Residual(const T* intrinsics, const Eigen::Matrix<T, 3, 1>& point_in_cam,
                T* residuals) const {
    return ReprojectionResidual<CameraModel>(intrinsics, point_in_cam, pixel_, inv_sigma_,
                                             residuals);
  }

  Eigen::Vector2d pixel_;
  Eigen::Vector3d point_;
  double inv_sigma_;
};

}  // namespace rigcal
