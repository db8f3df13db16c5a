// Model C (AX=XB) measurement residual with the true motion of camera a as a nuisance
// parameter: the formulation equivalent to the Gauss-Helmert model of the paper's ref. [9].
//
//   A = M_a'a (camera a's motion), X = T_a_b (= T_a'b'), B = M_b'b;  A X = X B.
//
// Parameters (7 doubles each, [qx qy qz qw tx ty tz], Se3LeftManifold):
//   T_a_b : X,  M_a'a : the true motion of camera a.
// Measurements: M~_a = ExpSE3(n_a) M_a,  M~_b = ExpSE3(n_b) X^-1 M_a X.
// Residual (12):
//   r = [ L_a Log(M~_a * M_a^-1) ;
//         L_b Log(M~_b * (X^-1 * M_a * X)^-1) ],
// L = sqrt information (L^T L = cov^-1). With L = I the raw tangent errors are returned
// (used when motions are correlated and whitened jointly, CorrelatedCostFunction).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "rigcal/estimation/cost_functions/se3_jet.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

class AxXbResidual {
 public:
  AxXbResidual(const Rigid3& measured_a, const Rigid3& measured_b, const Matrix6d& sqrt_info_a,
               const Matrix6d& sqrt_info_b)
      : measured_a_(measured_a),
        measured_b_(measured_b),
        sqrt_info_a_(sqrt_info_a),
        sqrt_info_b_(sqrt_info_b) {}

  template <typename T>
  bool operator()(const T* T_a_b, const T* M_a, T* residual) const {
    const jet::Se3<T> x = jet::FromBlock(T_a_b);
    const jet::Se3<T> m = jet::FromBlock(M_a);
    jet::WhitenedLogError(measured_a_.rotation, measured_a_.translation, m, sqrt_info_a_, residual);
    const jet::Se3<T> predicted_b = jet::Compose(jet::Inverse(x), jet::Compose(m, x));
    jet::WhitenedLogError(measured_b_.rotation, measured_b_.translation, predicted_b, sqrt_info_b_,
                          residual + 6);
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3& measured_a, const Rigid3& measured_b,
                                     const Matrix6d& sqrt_info_a, const Matrix6d& sqrt_info_b) {
    return new ceres::AutoDiffCostFunction<AxXbResidual, 12, 7, 7>(
        new AxXbResidual(measured_a, measured_b, sqrt_info_a, sqrt_info_b));
  }

 private:
  Rigid3 measured_a_, measured_b_;
  Matrix6d sqrt_info_a_, sqrt_info_b_;
};

}  // namespace rigcal
