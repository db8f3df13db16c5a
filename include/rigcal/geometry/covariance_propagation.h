// First-order transport of 6x6 pose covariances (left perturbations, tangent
// order [omega; v], see rigid3.h) through composition and inversion.
//
// With T_a_b = Exp(d_ab) * T^_a_b and T_b_c = Exp(d_bc) * T^_b_c:
//   T_a_c = T_a_b * T_b_c  =>  d_ac = d_ab + Ad(T^_a_b) d_bc        (exact to 1st order)
//   T_b_a = T_a_b^-1       =>  d_ba = -Ad(T^_a_b^-1) d_ab
#pragma once

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// Jacobians of the composition T_a_c = T_a_b * T_b_c with respect to the left
// perturbations of its two factors.
Matrix6d ComposeJacobianLeft(const Rigid3& T_a_b);                   // = I
Matrix6d ComposeJacobianRight(const Rigid3& T_a_b);                  // = Ad(T_a_b)
// Jacobian of the inverse T_b_a = T_a_b^-1 with respect to the perturbation of T_a_b.
Matrix6d InverseJacobian(const Rigid3& T_a_b);                       // = -Ad(T_a_b^-1)

// Covariance of T_a_b * T_b_c. `cross_ab_bc` = E[d_ab d_bc^T] (zero when the
// two are independent).
Matrix6d ComposeCovariance(const Rigid3& T_a_b, const Matrix6d& cov_ab, const Matrix6d& cov_bc,
                           const Matrix6d& cross_ab_bc = Matrix6d::Zero());

// Covariance of T_a_b^-1.
Matrix6d InverseCovariance(const Rigid3& T_a_b, const Matrix6d& cov_ab);

// Standard deviation of |t| (the paper's ||xi|| for a lever arm) under the
// left-perturbation covariance `cov` of T. To first order the translation of
// Exp(delta) * T moves by dt = -t^ omega + v, so
//   var|t| = u^T [ -t^  I ] cov [ -t^  I ]^T u,  u = t / |t|.
// Returns 0 for t = 0.
double SigmaTranslationNorm(const Rigid3& T, const Matrix6d& cov);

// Covariance (3x3) of the translation vector of T under `cov`: J cov J^T with J = [-t^  I].
Eigen::Matrix3d TranslationCovariance(const Rigid3& T, const Matrix6d& cov);

}  // namespace rigcal
