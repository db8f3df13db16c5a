// Monte Carlo accumulators for the estimation tests (data: rigcal/simulation/paper_scenario.h).
//  Errors are e = LogSE3(T_est * T_true^-1) (the left-perturbation tangent), and the paper's
//  scalar error |xi_est| - |xi_true|.
#pragma once

#include "rigcal/geometry/rigid3.h"

namespace rigcal::testing {

// Monte Carlo accumulators for one estimator.
struct MonteCarloStats {
  int trials = 0;
  double sum_sq_xi_error = 0.0;  // (|xi_est| - |xi_true|)^2
  double sum_crb_xi = 0.0;       // CRB variance of |xi| (SigmaTranslationNorm^2)
  double sum_sq_error6 = 0.0;    // |e|^2 over the 6 tangent components
  double sum_crb_trace = 0.0;
  double sum_nees = 0.0;      // e' cov^-1 e with the estimator's reported cov
  double sum_nees_crb = 0.0;  // e' CRB^-1 e

  void Add(const Rigid3& estimate, const Matrix6d& cov, const Rigid3& truth, const Matrix6d& crb);
  double RmseXi() const;
  double SqrtCrbXi() const;
  double RatioXi() const { return RmseXi() / SqrtCrbXi(); }
  double Ratio6() const;  // sqrt(mean |e|^2 / mean trace CRB)
  double Nees() const { return sum_nees / trials; }
  double NeesCrb() const { return sum_nees_crb / trials; }
};

}  // namespace rigcal::testing
