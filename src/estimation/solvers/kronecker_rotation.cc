#include "solvers/kronecker_rotation.h"

#include <cmath>

#include "rigcal/geometry/rotation.h"

namespace rigcal::internal {

Eigen::Matrix3d RotationFromNullVector(const Eigen::Matrix<double, 9, 1>& v) {
  const Eigen::Matrix3d m = Eigen::Map<const Eigen::Matrix3d>(v.data());  // column-major
  const double det = m.determinant();
  const double scale = (det < 0.0 ? -1.0 : 1.0) / std::cbrt(std::max(std::abs(det), 1e-300));
  return ProjectToSO3(scale * m);
}

Eigen::Matrix<double, 9, 9> KronLeft(const Eigen::Matrix3d& a) {
  Eigen::Matrix<double, 9, 9> k = Eigen::Matrix<double, 9, 9>::Zero();
  for (int c = 0; c < 3; ++c) k.block<3, 3>(3 * c, 3 * c) = a;
  return k;
}

Eigen::Matrix<double, 9, 9> KronRight(const Eigen::Matrix3d& b) {
  Eigen::Matrix<double, 9, 9> k;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) k.block<3, 3>(3 * r, 3 * c) = b(c, r) * Eigen::Matrix3d::Identity();
  }
  return k;
}

}  // namespace rigcal::internal
