// Options shared by the Model A, B and C estimators.
#pragma once

namespace rigcal {

// Robust loss on each measurement's whitened residual block (12 residuals: camera a's and
// camera b's tangent errors). kNone is the Gaussian maximum-likelihood estimator, the one
// that attains the Cramer-Rao bound.
enum class RobustLoss { kNone, kHuber, kCauchy };

struct EstimatorOptions {
  // Refine the closed form by maximum likelihood (the nuisance formulation equivalent to
  // the paper's Gauss-Helmert model). If false the closed form is returned and its
  // covariance is the inverse Fisher information at it (i.e. what ML would report).
  bool maximum_likelihood = true;

  // Ceres Levenberg-Marquardt limits for each solve.
  int max_iterations = 100;
  double function_tolerance = 1e-14;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  int num_threads = 1;

  // Robust loss and its scale, in whitened units (a block whose squared norm exceeds
  // scale^2 is down-weighted). Only used with maximum_likelihood.
  RobustLoss robust_loss = RobustLoss::kNone;
  double robust_loss_scale = 4.0;

  // Outlier test: after each solve the measurement with the largest chi2 (6 degrees of
  // freedom: 12 whitened residuals less its 6 nuisance parameters) is rejected if its
  // upper-tail probability is below outlier_probability, and the problem is solved again;
  // at most max_outlier_fraction of the measurements are rejected. Only with ML.
  bool reject_outliers = true;
  double outlier_probability = 1e-4;  // chi2(6) threshold 27.86
  double max_outlier_fraction = 0.3;

  // Observability thresholds on the eigenvalues of the normalised Fisher information (see
  // ObservabilityDiagnosis). Below unobservable_eigenvalue the status is kUnobservable (1e-4
  // is what a Model C translation gets from motions rotating ~1 degree about random axes);
  // below weak_eigenvalue (~10 degrees, the paper's degeneration zone) it is reported weak.
  double unobservable_eigenvalue = 1e-4;
  double weak_eigenvalue = 1e-2;

  // Compute the covariance of the estimate (ceres::Covariance). If false, cov stays NaN.
  bool compute_covariance = true;

  // Throws CheckError naming the field, its value and the broken constraint.
  void Check() const;
};

}  // namespace rigcal
