#include "rigcal/geometry/rotation.h"

#include <cmath>
#include <cstdio>

#include <Eigen/SVD>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {
constexpr double kSmallAngle = 1e-4;
}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& omega) {
  const double theta2 = omega.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d K = Hat(omega);
  double a, b;  // R = I + a K + b K^2
  if (theta < kSmallAngle) {
    a = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

double RotationAngle(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d s(rotation(2, 1) - rotation(1, 2), rotation(0, 2) - rotation(2, 0),
                          rotation(1, 0) - rotation(0, 1));
  const double sin_theta = 0.5 * s.norm();
  const double cos_theta = 0.5 * (rotation.trace() - 1.0);
  return std::atan2(sin_theta, cos_theta);
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& rotation) {
  const double theta = RotationAngle(rotation);
  const Eigen::Vector3d s(rotation(2, 1) - rotation(1, 2), rotation(0, 2) - rotation(2, 0),
                          rotation(1, 0) - rotation(0, 1));  // = 2 sin(theta) axis
  if (theta < kSmallAngle) {
    // theta / (2 sin theta) ~ 1/2 (1 + theta^2 / 6).
    return 0.5 * (1.0 + theta * theta / 6.0) * s;
  }
  if (theta < M_PI - 1e-3) return theta / (2.0 * std::sin(theta)) * s;
  // Near pi: R = I + sin K + (1 - cos) K^2 with K the unit axis' hat, so the
  // symmetric part gives axis * axis^T = (R + R^T - 2 cos I) / (2 (1 - cos)).
  const double c = std::cos(theta);
  const Eigen::Matrix3d aat =
      (0.5 * (rotation + rotation.transpose()) - c * Eigen::Matrix3d::Identity()) / (1.0 - c);
  int k;
  aat.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = aat.col(k) / std::sqrt(std::max(aat(k, k), 1e-300));
  axis.normalize();
  // Sign from the antisymmetric part (s = 2 sin(theta) axis, sin(theta) >= 0).
  if (axis.dot(s) < 0.0) axis = -axis;
  return theta * axis;
}

Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& omega) {
  const double theta2 = omega.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d K = Hat(omega);
  double a, b;  // J = I + a K + b K^2
  if (theta < kSmallAngle) {
    a = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    b = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
  } else {
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& omega) {
  const double theta2 = omega.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Eigen::Matrix3d K = Hat(omega);
  double b;  // J^-1 = I - K/2 + b K^2
  // The closed form cancels catastrophically for small angles (1e-8 error at
  // 1e-4 rad), so the series is used much further out than for the others.
  if (theta < 0.1) {
    const double theta4 = theta2 * theta2;
    b = 1.0 / 12.0 + theta2 / 720.0 + theta4 / 30240.0 + theta4 * theta2 / 1209600.0;
  } else {
    b = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / theta2;
  }
  return Eigen::Matrix3d::Identity() - 0.5 * K + b * K * K;
}

std::string FormatAxis(const Eigen::Vector3d& v) {
  Eigen::Vector3d u = v.normalized();
  int k;
  u.cwiseAbs().maxCoeff(&k);
  if (u(k) < 0.0) u = -u;
  // Components that print as 0.00 are written as 0.00, never -0.00.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(u(i)) < 0.005) u(i) = 0.0;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "[%.2f %.2f %.2f]", u.x(), u.y(), u.z());
  return buf;
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Matrix3d ChordalMeanRotation(const std::vector<Eigen::Matrix3d>& rotations,
                                    const std::vector<double>& weights) {
  RIGCAL_CHECK(!rotations.empty()) << "no rotations to average";
  RIGCAL_CHECK(weights.empty() || weights.size() == rotations.size())
      << weights.size() << " weights for " << rotations.size() << " rotations";
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < rotations.size(); ++i) {
    sum += (weights.empty() ? 1.0 : weights[i]) * rotations[i];
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum);
  const Eigen::Vector3d sv = svd.singularValues();
  RIGCAL_CHECK(sv(1) > 1e-9 * std::max(sv(0), 1e-300))
      << "rotation mean is not unique (singular values " << sv.transpose() << ")";
  return ProjectToSO3(sum);
}

}  // namespace rigcal
