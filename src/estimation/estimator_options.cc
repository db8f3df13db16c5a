#include "rigcal/estimation/estimator_options.h"

#include "rigcal/util/error.h"

namespace rigcal {

void EstimatorOptions::Check() const {
  RIGCAL_CHECK_GT(max_iterations, 0) << "EstimatorOptions::max_iterations must be positive";
  RIGCAL_CHECK_GE(function_tolerance, 0.0) << "EstimatorOptions::function_tolerance must be >= 0";
  RIGCAL_CHECK_GE(gradient_tolerance, 0.0) << "EstimatorOptions::gradient_tolerance must be >= 0";
  RIGCAL_CHECK_GE(parameter_tolerance, 0.0) << "EstimatorOptions::parameter_tolerance must be >= 0";
  RIGCAL_CHECK_GT(num_threads, 0) << "EstimatorOptions::num_threads must be positive";
  RIGCAL_CHECK_GT(robust_loss_scale, 0.0) << "EstimatorOptions::robust_loss_scale must be > 0";
  RIGCAL_CHECK(outlier_probability > 0.0 && outlier_probability < 1.0)
      << "EstimatorOptions::outlier_probability = " << outlier_probability << " must be in (0, 1)";
  RIGCAL_CHECK(max_outlier_fraction >= 0.0 && max_outlier_fraction < 1.0)
      << "EstimatorOptions::max_outlier_fraction = " << max_outlier_fraction
      << " must be in [0, 1)";
  RIGCAL_CHECK_GT(unobservable_eigenvalue, 0.0)
      << "EstimatorOptions::unobservable_eigenvalue must be > 0";
  RIGCAL_CHECK_GT(weak_eigenvalue, unobservable_eigenvalue)
      << "EstimatorOptions::weak_eigenvalue must exceed unobservable_eigenvalue";
}

}  // namespace rigcal
