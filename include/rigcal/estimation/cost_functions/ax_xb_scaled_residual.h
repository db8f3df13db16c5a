// Model C (AX=XB) residual when camera b's motions come from monocular visual odometry (VO),
// their translations known only up to one scale s (metres per VO unit). Camera a's true
// motion is a nuisance parameter, as in AxXbResidual.
//
//   A = M_a'a (metric), X = T_a_b (metric), B = M_b'b (translation in VO units);
//   A X = X S(B),  S(R, t) = (R, s t)  (model_ax_xb_scaled.h).
//
// Parameters:
//   T_a_b     : X, 7 doubles [qx qy qz qw tx ty tz] (Se3LeftManifold),
//   log_scale : u = ln s, 1 double (Euclidean; s = exp(u) > 0 always),
//   M_a'a     : the true motion of camera a, 7 doubles (Se3LeftManifold).
// Measurements: M~_a = ExpSE3(n_a) M_a,   M~_b = ExpSE3(n_b) S^-1(X^-1 M_a X),
// with n_b in VO units ([rad; VO units]), S^-1(R, t) = (R, t / s).
// Residual (12):
//   r = [ L_a Log(M~_a * M_a^-1) ;
//         L_b Log(M~_b * S^-1(X^-1 * M_a * X)^-1) ],
// L = sqrt information (L^T L = cov^-1), L_b of camera b's covariance in VO units. With L = I
// the raw tangent errors are returned (joint whitening, CorrelatedCostFunction).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "rigcal/estimation/cost_functions/se3_jet.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

class AxXbScaledResidual {
 public:
  AxXbScaledResidual(const Rigid3& measured_a, const Rigid3& measured_b_vo,
                     const Matrix6d& sqrt_info_a, const Matrix6d& sqrt_info_b)
      : measured_a_(measured_a),
        measured_b_(measured_b_vo),
        sqrt_info_a_(sqrt_info_a),
        sqrt_info_b_(sqrt_info_b) {}

  template <typename T>
  bool operator()(const T* T_a_b, const T* log_scale, const T* M_a, T* residual) const {
    using std::exp;
    const jet::Se3<T> x = jet::FromBlock(T_a_b);
    const jet::Se3<T> m = jet::FromBlock(M_a);
    jet::WhitenedLogError(measured_a_.rotation, measured_a_.translation, m, sqrt_info_a_, residual);
    jet::Se3<T> predicted_b = jet::Compose(jet::Inverse(x), jet::Compose(m, x));
    predicted_b.t *= exp(-log_scale[0]);  // metres -> VO units
    jet::WhitenedLogError(measured_b_.rotation, measured_b_.translation, predicted_b, sqrt_info_b_,
                          residual + 6);
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3& measured_a, const Rigid3& measured_b_vo,
                                     const Matrix6d& sqrt_info_a, const Matrix6d& sqrt_info_b) {
    return new ceres::AutoDiffCostFunction<AxXbScaledResidual, 12, 7, 1, 7>(
        new AxXbScaledResidual(measured_a, measured_b_vo, sqrt_info_a, sqrt_info_b));
  }

 private:
  Rigid3 measured_a_, measured_b_;
  Matrix6d sqrt_info_a_, sqrt_info_b_;
};

}  // namespace rigcal
