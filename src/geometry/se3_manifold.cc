#include "rigcal/geometry/se3_manifold.h"

#include <Eigen/Core>

#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {

using RowMajor76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMajor67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

// Unit quaternion basis element i (i = 0..3 in Eigen's x, y, z, w order).
Eigen::Quaterniond Basis(int i) {
  Eigen::Quaterniond e(0.0, 0.0, 0.0, 0.0);
  e.coeffs()(i) = 1.0;
  return e;
}

}  // namespace

std::array<double, 7> PackRigid3(const Rigid3& T) {
  const Eigen::Quaterniond q = T.rotation.normalized();
  return {q.x(), q.y(), q.z(), q.w(), T.translation.x(), T.translation.y(), T.translation.z()};
}

Rigid3 UnpackRigid3(const double* p) {
  return Rigid3(Eigen::Quaterniond(p[3], p[0], p[1], p[2]), Eigen::Vector3d(p[4], p[5], p[6]));
}

bool Se3LeftManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Rigid3 result = ExpSE3(Eigen::Map<const Vector6d>(delta)) * UnpackRigid3(x);
  const auto packed = PackRigid3(result);
  std::copy(packed.begin(), packed.end(), x_plus_delta);
  return true;
}

bool Se3LeftManifold::PlusJacobian(const double* x, double* jacobian) const {
  // d/d delta at 0 of [q(omega) (x) q ; exp(omega) t + v]:
  // quaternion columns 1/2 (e_i (x) q), translation -t^ for omega and I for v.
  const Rigid3 T = UnpackRigid3(x);
  Eigen::Map<RowMajor76> J(jacobian);
  J.setZero();
  for (int i = 0; i < 3; ++i) J.block<4, 1>(0, i) = 0.5 * (Basis(i) * T.rotation).coeffs();
  J.block<3, 3>(4, 0) = -Hat(T.translation);
  J.block<3, 3>(4, 3) = Eigen::Matrix3d::Identity();
  return true;
}

bool Se3LeftManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vector6d> out(y_minus_x);
  out = LogSE3(UnpackRigid3(y) * UnpackRigid3(x).Inverse());
  return true;
}

bool Se3LeftManifold::MinusJacobian(const double* x, double* jacobian) const {
  // d/dy at y = x of Log(y x^-1): omega = 2 vec(q_y (x) q_x*), v = dt + t_x^ omega.
  const Rigid3 T = UnpackRigid3(x);
  const Eigen::Quaterniond q_inv = T.rotation.conjugate();
  Eigen::Map<RowMajor67> J(jacobian);
  J.setZero();
  for (int j = 0; j < 4; ++j) J.block<3, 1>(0, j) = 2.0 * (Basis(j) * q_inv).vec();
  J.block<3, 4>(3, 0) = Hat(T.translation) * J.block<3, 4>(0, 0);
  J.block<3, 3>(3, 4) = Eigen::Matrix3d::Identity();
  return true;
}

}  // namespace rigcal
