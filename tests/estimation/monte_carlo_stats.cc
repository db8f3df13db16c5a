#include "monte_carlo_stats.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "rigcal/geometry/covariance_propagation.h"

namespace rigcal::testing {

void MonteCarloStats::Add(const Rigid3& estimate, const Matrix6d& cov, const Rigid3& truth,
                          const Matrix6d& crb) {
  ++trials;
  const double dxi = estimate.translation.norm() - truth.translation.norm();
  sum_sq_xi_error += dxi * dxi;
  const double s = SigmaTranslationNorm(truth, crb);
  sum_crb_xi += s * s;
  const Vector6d e = LogSE3(estimate * truth.Inverse());
  sum_sq_error6 += e.squaredNorm();
  sum_crb_trace += crb.trace();
  sum_nees += e.dot(cov.ldlt().solve(e));
  sum_nees_crb += e.dot(crb.ldlt().solve(e));
}

double MonteCarloStats::RmseXi() const { return std::sqrt(sum_sq_xi_error / trials); }
double MonteCarloStats::SqrtCrbXi() const { return std::sqrt(sum_crb_xi / trials); }
double MonteCarloStats::Ratio6() const { return std::sqrt(sum_sq_error6 / sum_crb_trace); }

}  // namespace rigcal::testing
