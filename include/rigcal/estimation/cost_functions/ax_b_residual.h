// Model A (AX=B) measurement residual with the true pose of camera a as a nuisance parameter.
//
//   A = P_w_a (camera a's pose in the board frame w), X = T_a_b, B = P_w_b;  A X = B.
//
// Parameters (7 doubles each, [qx qy qz qw tx ty tz], Se3LeftManifold):
//   T_a_b : the extrinsics X,  T_w_a : the true pose of camera a at this frame.
// Measurements: P~_w_a = ExpSE3(n_a) T_w_a,  P~_w_b = ExpSE3(n_b) T_w_a T_a_b.
// Residual (12):
//   r = [ L_a Log(P~_w_a * T_w_a^-1) ;
//         L_b Log(P~_w_b * (T_w_a * T_a_b)^-1) ],
// L = sqrt information (L^T L = cov^-1), so |r|^2 = n_a' S_a^-1 n_a + n_b' S_b^-1 n_b.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "rigcal/estimation/cost_functions/se3_jet.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

class AxBResidual {
 public:
  AxBResidual(const Rigid3& measured_w_a, const Rigid3& measured_w_b, const Matrix6d& sqrt_info_a,
              const Matrix6d& sqrt_info_b)
      : measured_w_a_(measured_w_a),
        measured_w_b_(measured_w_b),
        sqrt_info_a_(sqrt_info_a),
        sqrt_info_b_(sqrt_info_b) {}

  template <typename T>
  bool operator()(const T* T_a_b, const T* T_w_a, T* residual) const {
    const jet::Se3<T> x = jet::FromBlock(T_a_b);
    const jet::Se3<T> p = jet::FromBlock(T_w_a);
    jet::WhitenedLogError(measured_w_a_.rotation, measured_w_a_.translation, p, sqrt_info_a_,
                          residual);
    jet::WhitenedLogError(measured_w_b_.rotation, measured_w_b_.translation, jet::Compose(p, x),
                          sqrt_info_b_, residual + 6);
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3& measured_w_a, const Rigid3& measured_w_b,
                                     const Matrix6d& sqrt_info_a, const Matrix6d& sqrt_info_b) {
    return new ceres::AutoDiffCostFunction<AxBResidual, 12, 7, 7>(
        new AxBResidual(measured_w_a, measured_w_b, sqrt_info_a, sqrt_info_b));
  }

 private:
  Rigid3 measured_w_a_, measured_w_b_;
  Matrix6d sqrt_info_a_, sqrt_info_b_;
};

}  // namespace rigcal
