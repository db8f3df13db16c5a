#include "rigcal/geometry/covariance_propagation.h"

#include "rigcal/geometry/rotation.h"

namespace rigcal {

Matrix6d ComposeJacobianLeft(const Rigid3& /*T_a_b*/) { return Matrix6d::Identity(); }

Matrix6d ComposeJacobianRight(const Rigid3& T_a_b) { return Adjoint(T_a_b); }

Matrix6d InverseJacobian(const Rigid3& T_a_b) { return -Adjoint(T_a_b.Inverse()); }

Matrix6d ComposeCovariance(const Rigid3& T_a_b, const Matrix6d& cov_ab, const Matrix6d& cov_bc,
                           const Matrix6d& cross_ab_bc) {
  const Matrix6d ad = Adjoint(T_a_b);
  const Matrix6d cross = cross_ab_bc * ad.transpose();
  return cov_ab + ad * cov_bc * ad.transpose() + cross + cross.transpose();
}

Matrix6d InverseCovariance(const Rigid3& T_a_b, const Matrix6d& cov_ab) {
  const Matrix6d j = InverseJacobian(T_a_b);
  return j * cov_ab * j.transpose();
}

Eigen::Matrix3d TranslationCovariance(const Rigid3& T, const Matrix6d& cov) {
  Eigen::Matrix<double, 3, 6> j;
  j.leftCols<3>() = -Hat(T.translation);
  j.rightCols<3>() = Eigen::Matrix3d::Identity();
  return j * cov * j.transpose();
}

double SigmaTranslationNorm(const Rigid3& T, const Matrix6d& cov) {
  const double n = T.translation.norm();
  if (n <= 0.0) return 0.0;
  const Eigen::Vector3d u = T.translation / n;
  return std::sqrt(std::max(0.0, u.dot(TranslationCovariance(T, cov) * u)));
}

}  // namespace rigcal
