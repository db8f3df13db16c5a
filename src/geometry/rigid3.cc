#include "rigcal/geometry/rigid3.h"

#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"

namespace rigcal {

Rigid3 Rigid3::FromMatrix(const Eigen::Matrix4d& m) {
  return Rigid3(ProjectToSO3(m.topLeftCorner<3, 3>()), m.topRightCorner<3, 1>());
}

Eigen::Matrix4d Rigid3::ToMatrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = RotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Matrix<double, 3, 4> Rigid3::ToMatrix3x4() const { return ToMatrix().topRows<3>(); }

Rigid3 Rigid3::Inverse() const {
  const Eigen::Quaterniond q_inv = rotation.conjugate();
  return Rigid3(q_inv, -(q_inv * translation));
}

Rigid3 ExpSE3(const Vector6d& xi) {
  const Eigen::Vector3d omega = xi.head<3>();
  return Rigid3(ExpSO3(omega), LeftJacobianSO3(omega) * xi.tail<3>());
}

Vector6d LogSE3(const Rigid3& transform) {
  const Eigen::Vector3d omega = LogSO3(transform.RotationMatrix());
  Vector6d xi;
  xi.head<3>() = omega;
  xi.tail<3>() = LeftJacobianInverseSO3(omega) * transform.translation;
  return xi;
}

Matrix6d Adjoint(const Rigid3& transform) {
  const Eigen::Matrix3d R = transform.RotationMatrix();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.bottomLeftCorner<3, 3>() = Hat(transform.translation) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

double RotationAngle(const Rigid3& transform) {
  return RotationAngle(transform.RotationMatrix());
}

double RotationDistance(const Rigid3& a, const Rigid3& b) {
  return RotationAngle((a.rotation.conjugate() * b.rotation).toRotationMatrix());
}

double TranslationDistance(const Rigid3& a, const Rigid3& b) {
  return (a.translation - b.translation).norm();
}

Rigid3 MeanSE3(const std::vector<Rigid3>& transforms, const std::vector<double>& weights) {
  RIGCAL_CHECK(!transforms.empty()) << "no transforms to average";
  RIGCAL_CHECK(weights.empty() || weights.size() == transforms.size());
  std::vector<Eigen::Matrix3d> rotations;
  rotations.reserve(transforms.size());
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero();
  double w_sum = 0.0;
  for (size_t i = 0; i < transforms.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    rotations.push_back(transforms[i].RotationMatrix());
    t_sum += w * transforms[i].translation;
    w_sum += w;
  }
  RIGCAL_CHECK_GT(w_sum, 0.0);
  return Rigid3(ChordalMeanRotation(rotations, weights), t_sum / w_sum);
}

}  // namespace rigcal
