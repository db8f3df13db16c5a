// Model B (AX=YB) measurement residual with the true pose of camera a as a nuisance parameter.
//
//   A = P_w_a (camera a's pose in its board frame w), X = T_a_b,
//   Y = T_w_v (board v of camera b in board frame w), B = P_v_b;  A X = Y B.
//
// Parameters (7 doubles each, [qx qy qz qw tx ty tz], Se3LeftManifold):
//   T_a_b : X,  T_w_v : Y,  T_w_a : the true pose of camera a at this frame.
// Measurements: P~_w_a = ExpSE3(n_a) T_w_a,  P~_v_b = ExpSE3(n_b) T_w_v^-1 T_w_a T_a_b.
// Residual (12):
//   r = [ L_a Log(P~_w_a * T_w_a^-1) ;
//         L_b Log(P~_v_b * (T_w_v^-1 * T_w_a * T_a_b)^-1) ],
// L = sqrt information (L^T L = cov^-1).
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "rigcal/estimation/cost_functions/se3_jet.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

class AxYbResidual {
 public:
  AxYbResidual(const Rigid3& measured_w_a, const Rigid3& measured_v_b, const Matrix6d& sqrt_info_a,
               const Matrix6d& sqrt_info_b)
      : measured_w_a_(measured_w_a),
        measured_v_b_(measured_v_b),
        sqrt_info_a_(sqrt_info_a),
        sqrt_info_b_(sqrt_info_b) {}

  template <typename T>
  bool operator()(const T* T_a_b, const T* T_w_v, const T* T_w_a, T* residual) const {
    const jet::Se3<T> x = jet::FromBlock(T_a_b);
    const jet::Se3<T> y = jet::FromBlock(T_w_v);
    const jet::Se3<T> p = jet::FromBlock(T_w_a);
    jet::WhitenedLogError(measured_w_a_.rotation, measured_w_a_.translation, p, sqrt_info_a_,
                          residual);
    const jet::Se3<T> predicted_v_b = jet::Compose(jet::Inverse(y), jet::Compose(p, x));
    jet::WhitenedLogError(measured_v_b_.rotation, measured_v_b_.translation, predicted_v_b,
                          sqrt_info_b_, residual + 6);
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3& measured_w_a, const Rigid3& measured_v_b,
                                     const Matrix6d& sqrt_info_a, const Matrix6d& sqrt_info_b) {
    return new ceres::AutoDiffCostFunction<AxYbResidual, 12, 7, 7, 7>(
        new AxYbResidual(measured_w_a, measured_v_b, sqrt_info_a, sqrt_info_b));
  }

 private:
  Rigid3 measured_w_a_, measured_v_b_;
  Matrix6d sqrt_info_a_, sqrt_info_b_;
};

}  // namespace rigcal
