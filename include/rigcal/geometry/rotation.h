// SO(3): exponential and logarithm maps, rotation magnitude, Jacobians and
// the chordal L2 mean. Rotation vectors `omega` are axis * angle in radians.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigcal {

// Skew-symmetric matrix: Hat(a) * b = a x b.
Eigen::Matrix3d Hat(const Eigen::Vector3d& a);

// Rodrigues' formula, exact to machine precision for every |omega| (a Taylor
// series is used below 1e-4 rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& omega);

// Inverse of ExpSO3 with |result| in [0, pi]. Accurate near 0 and near pi
// (where the axis is recovered from the symmetric part of R). The input must
// be a rotation matrix (orthonormal to ~1e-9, det +1).
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& rotation);

// The paper's rotation magnitude theta in [0, pi]: the angle of `rotation`,
// computed with atan2 so it is accurate at both ends of the range.
double RotationAngle(const Eigen::Matrix3d& rotation);

// Left Jacobian of SO(3), J_l(omega), with exp(omega + d) ~ exp(J_l d) exp(omega),
// and its inverse. Used by ExpSE3/LogSE3 for the translation part.
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& omega);
Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& omega);

// Chordal L2 mean: the rotation R minimising sum_i w_i ||R - R_i||_F^2,
// i.e. the projection of sum_i w_i R_i onto SO(3) by SVD. Weights default to 1.
// Throws CheckError for an empty input or when the weighted sum is rank < 2
// (no unique mean, e.g. two rotations 180 degrees apart).
Eigen::Matrix3d ChordalMeanRotation(const std::vector<Eigen::Matrix3d>& rotations,
                                    const std::vector<double>& weights = {});

// A direction for messages: `v` normalised, its sign chosen so that the
// largest component is positive, two decimals: "[0.00 0.00 1.00]".
std::string FormatAxis(const Eigen::Vector3d& v);

// Projects a 3x3 matrix onto the nearest rotation (Frobenius norm), by SVD.
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m);

}  // namespace rigcal
