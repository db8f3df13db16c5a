// Rigid transforms (SE(3)) with the frame naming of README, "Conventions":
//   T_a_b maps a point in frame b into frame a, p_a = T_a_b * p_b,
//   T_a_c = T_a_b * T_b_c,  T_b_a = T_a_b.Inverse().
//
// Tangent vectors are 6-vectors xi = [omega; v] (rotation first, radians;
// then translation, metres). Perturbations are on the LEFT:
//   T = ExpSE3(delta) * T_hat,
// and every 6x6 covariance in rigcal is the covariance of that delta.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigcal {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Rigid3 {
  // Storage: unit quaternion (Eigen order x, y, z, w in memory) and translation.
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t)
      : rotation(q.normalized()), translation(t) {}
  Rigid3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {
    rotation.normalize();
  }

  static Rigid3 Identity() { return Rigid3(); }
  // From a 4x4 homogeneous matrix; the rotation block is projected onto SO(3).
  static Rigid3 FromMatrix(const Eigen::Matrix4d& m);

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d ToMatrix() const;
  Eigen::Matrix<double, 3, 4> ToMatrix3x4() const;

  Rigid3 Inverse() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3(rotation * other.rotation, rotation * other.translation + translation);
  }
};

// SE(3) exponential of xi = [omega; v]: rotation ExpSO3(omega), translation
// LeftJacobianSO3(omega) * v.
Rigid3 ExpSE3(const Vector6d& xi);
// Inverse of ExpSE3 (|omega| in [0, pi]).
Vector6d LogSE3(const Rigid3& transform);

// 6x6 adjoint for the [omega; v] ordering:
//   Ad(T) = [ R      0 ]
//           [ t^ R   R ],
// so that T * ExpSE3(xi) = ExpSE3(Ad(T) xi) * T.
Matrix6d Adjoint(const Rigid3& transform);

// Rotation magnitude theta in [0, pi] of the transform's rotation.
double RotationAngle(const Rigid3& transform);

// Distance helpers for tests and reports.
double RotationDistance(const Rigid3& a, const Rigid3& b);     // angle of a^-1 b, rad
double TranslationDistance(const Rigid3& a, const Rigid3& b);  // |t_a - t_b|, m

// SE(3) mean: chordal L2 mean of the rotations and arithmetic mean of the
// translations. This is the minimiser of
//   sum_i w_i (||R - R_i||_F^2 + ||t - t_i||^2)
// and the closed form used to initialise Model A. Weights default to 1.
Rigid3 MeanSE3(const std::vector<Rigid3>& transforms, const std::vector<double>& weights = {});

}  // namespace rigcal
