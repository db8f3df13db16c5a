// The rig's reprojection residual (rig_reprojection_error.h: the same residual, the same
// parameter blocks, the same chain of 1 to 3 rigid transforms) as a Ceres cost function with
// the transforms' derivatives written out and only the projection differentiated
// automatically (over the intrinsics and the point in the camera: a Jet of kNumParams + 3
// instead of kNumParams + 7 n). Where the autodiff functor spends most of its time rotating
// Jets of 15 to 29 dimensions through three quaternions, this rotates doubles.
//
// For T stored as [qx, qy, qz, qw, tx, ty, tz] (u = (qx, qy, qz), w = qw) the point
// T v = v + 2 w (u x v) + 2 u x (u x v) + t, Eigen's unit-quaternion rotation; its derivatives
// with respect to the stored (ambient) coordinates are
//   d/du = -2 w [v]x + 2 (u.v) I + 2 u v^T - 4 v u^T,   d/dw = 2 (u x v),   d/dt = I,
// and Ceres applies the manifold's Jacobian (Se3LeftManifold) on top, as for autodiff.
#pragma once

#include <Eigen/Core>
#include <ceres/jet.h>
#include <ceres/sized_cost_function.h>

namespace rigcal {

namespace internal {

// The parameter-block sizes of a residual with kNumTransforms transforms.
template <int kNumIntrinsics, int kNumTransforms>
struct RigCostBase;
template <int P>
struct RigCostBase<P, 1> {
  using Type = ceres::SizedCostFunction<2, P, 7>;
};
template <int P>
struct RigCostBase<P, 2> {
  using Type = ceres::SizedCostFunction<2, P, 7, 7>;
};
template <int P>
struct RigCostBase<P, 3> {
  using Type = ceres::SizedCostFunction<2, P, 7, 7, 7>;
};

}  // namespace internal

template <typename CameraModel, int kNumTransforms>
class RigReprojectionCost
    : public internal::RigCostBase<CameraModel::kNumParams, kNumTransforms>::Type {
  static_assert(kNumTransforms >= 1 && kNumTransforms <= 3, "1 to 3 transforms");

 public:
  static constexpr int kNumIntrinsics = CameraModel::kNumParams;

  RigReprojectionCost(const Eigen::Vector2d& pixel, const Eigen::Vector3d& point_in_board,
                      double sigma_px = 1.0)
      : pixel_(pixel), point_in_board_(point_in_board), inv_sigma_(1.0 / sigma_px) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    // v[i]: the point that transform i (parameters[i + 1]) maps; the last transform is applied
    // first, as in T_1 * ... * T_n * p.
    Eigen::Vector3d v[kNumTransforms];
    Eigen::Vector3d p = point_in_board_;
    for (int i = kNumTransforms - 1; i >= 0; --i) {
      v[i] = p;
      p = Apply(parameters[i + 1], p);
    }
    using Jet = ceres::Jet<double, kNumIntrinsics + 3>;
    Jet intrinsics[kNumIntrinsics], point[3], projected[2];
    for (int k = 0; k < kNumIntrinsics; ++k) intrinsics[k] = Jet(parameters[0][k], k);
    for (int k = 0; k < 3; ++k) point[k] = Jet(p[k], kNumIntrinsics + k);
    if (!CameraModel::Project(intrinsics, point, projected)) return false;
    residuals[0] = (projected[0].a - pixel_.x()) * inv_sigma_;
    residuals[1] = (projected[1].a - pixel_.y()) * inv_sigma_;
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      for (int r = 0; r < 2; ++r) {
        for (int k = 0; k < kNumIntrinsics; ++k) {
          jacobians[0][r * kNumIntrinsics + k] = projected[r].v[k] * inv_sigma_;
        }
      }
    }
    Eigen::Matrix<double, 2, 3> dr_dp;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) dr_dp(r, k) = projected[r].v[kNumIntrinsics + k] * inv_sigma_;
    }
    // dr/d(block i) = dr/dp * R_1 ... R_(i-1) * d(T_i v_i)/d(block i).
    Eigen::Matrix<double, 2, 3> outer = dr_dp;
    for (int i = 0; i < kNumTransforms; ++i) {
      const double* t = parameters[i + 1];
      if (jacobians[i + 1] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[i + 1]);
        J.leftCols<4>() = outer * QuaternionJacobian(t, v[i]);
        J.rightCols<3>() = outer;
      }
      if (i + 1 < kNumTransforms) outer = outer * RotationMatrix(t);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& pixel,
                                     const Eigen::Vector3d& point_in_board,
                                     double sigma_px = 1.0) {
    return new RigReprojectionCost(pixel, point_in_board, sigma_px);
  }

 private:
  // T v (Eigen's quaternion rotation, not renormalised, as the autodiff functor).
  static Eigen::Vector3d Apply(const double* t, const Eigen::Vector3d& v) {
    const Eigen::Vector3d u(t[0], t[1], t[2]);
    const Eigen::Vector3d uv = 2.0 * u.cross(v);
    return v + t[3] * uv + u.cross(uv) + Eigen::Vector3d(t[4], t[5], t[6]);
  }
  // d(R(q) v)/d[qx, qy, qz, qw], 3 x 4.
  static Eigen::Matrix<double, 3, 4> QuaternionJacobian(const double* t, const Eigen::Vector3d& v) {
    const Eigen::Vector3d u(t[0], t[1], t[2]);
    const double w = t[3];
    Eigen::Matrix3d vx;
    vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    Eigen::Matrix<double, 3, 4> J;
    J.leftCols<3>() = -2.0 * w * vx + 2.0 * u.dot(v) * Eigen::Matrix3d::Identity() +
                      2.0 * u * v.transpose() - 4.0 * v * u.transpose();
    J.col(3) = 2.0 * u.cross(v);
    return J;
  }
  // The linear map v -> R(q) v of Apply (columns: the images of the unit vectors).
  static Eigen::Matrix3d RotationMatrix(const double* t) {
    const double no_translation[7] = {t[0], t[1], t[2], t[3], 0, 0, 0};
    Eigen::Matrix3d R;
    for (int c = 0; c < 3; ++c) R.col(c) = Apply(no_translation, Eigen::Vector3d::Unit(c));
    return R;
  }

  Eigen::Vector2d pixel_;
  Eigen::Vector3d point_in_board_;
  double inv_sigma_;
};

}  // namespace rigcal
