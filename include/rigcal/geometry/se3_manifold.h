// Ceres manifold for a Rigid3 stored as 7 doubles
//   [qx, qy, qz, qw, tx, ty, tz]   (Eigen quaternion order, then translation)
// with the LEFT perturbation of rigid3.h:  Plus(T, delta) = ExpSE3(delta) * T,
// delta = [omega; v]. Because of that choice, a covariance that Ceres computes
// in the tangent space (ceres::Covariance::GetCovarianceBlockInTangentSpace)
// is directly the 6x6 covariance of README, "Conventions".
#pragma once

#include <array>

#include <ceres/manifold.h>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

class Se3LeftManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;  // 7x6 row-major
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;  // 6x7 row-major
};

// Packing to and from the 7-double parameter block above.
std::array<double, 7> PackRigid3(const Rigid3& T);
Rigid3 UnpackRigid3(const double* params);

}  // namespace rigcal
