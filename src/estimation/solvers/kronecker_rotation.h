// Private helper of the closed-form solvers: the rotation part of a null vector.
#pragma once

#include <Eigen/Core>

namespace rigcal::internal {

// Given 9-vector v = s * vec(R) (column-major, unknown scale s of either sign), returns the
// rotation nearest to v reshaped and scaled so that its determinant is positive.
Eigen::Matrix3d RotationFromNullVector(const Eigen::Matrix<double, 9, 1>& v);

// Kronecker factors for column-major vec: vec(A N) = KronLeft(A) vec(N),
// vec(N B) = KronRight(B) vec(N).
Eigen::Matrix<double, 9, 9> KronLeft(const Eigen::Matrix3d& a);   // I3 (x) A
Eigen::Matrix<double, 9, 9> KronRight(const Eigen::Matrix3d& b);  // B^T (x) I3

}  // namespace rigcal::internal
