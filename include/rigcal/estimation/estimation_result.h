// What every extrinsic estimator (Models A, B, C) returns: the estimate, its covariance,
// residual statistics and an observability diagnosis. The reporter reads only this struct.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

enum class EstimationStatus {
  kOk,            // estimate and covariance are usable
  kUnobservable,  // the data cannot determine some direction of the unknowns (see observability)
  kFailed,        // invalid input (e.g. a covariance that is not positive definite) or the
                  // solver failed; see message
};

// "ok", "unobservable" or "failed" (the strings of results.json, README, "Conventions").
const char* EstimationStatusName(EstimationStatus status);

// How well the data determines the unknowns, from the Fisher information at the estimate.
//
// The Fisher information F of the unknowns (6x6 over X = T_a_b's tangent; for Model B 12x12
// over [X; Y = T_w_v], X first) is marginalised over the nuisance poses/motions, then made
// dimensionless "per measurement":  F_n = S F S / K,  S = diag(s_rot I3, s_trans I3[, ...]),
// where s_rot, s_trans are the RMS rotation (rad) and translation (m) standard deviations of
// the measurements and K the number of measurements used. An eigenvalue of F_n is then the
// information one average measurement contributes along that direction, in units of its own
// noise. Measured on the paper's setup (random axes): Model A 0.5 to 0.9 at every theta;
// Model C's translation directions about (2 sin(theta/2))^2 / 3, i.e. they fall like the
// paper's degeneration factor (0.003 at theta = 0.1 rad, 0.29 at 1 rad, 1.2 at 3 rad). Pure
// translation leaves only noise-level information (~1e-8) along xi.
struct ObservabilityDiagnosis {
  // Eigenvalues of F_n, ascending (6, or 12 for Model B, 7 for Model C with scale: see
  // model_ax_xb_scaled.h), and the matching unit eigenvectors (columns), in the tangent order
  // above.
  Eigen::VectorXd eigenvalues;
  Eigen::MatrixXd eigenvectors;
  // Thresholds applied (from EstimatorOptions): eigenvalue < unobservable_threshold means
  // unobservable, < weak_threshold means weak.
  double unobservable_threshold = 0.0;
  double weak_threshold = 0.0;
  int num_unobservable = 0;  // eigenvalues below unobservable_threshold
  int num_weak = 0;          // eigenvalues in [unobservable_threshold, weak_threshold)
  // One sentence per unobservable or weak direction, e.g.
  //   "unobservable: translation along the rotation axis [0.00 0.00 1.00] of camera a"
  //   "unobservable: all of xi: the motions contain no rotation".
  std::vector<std::string> directions;
  // Rotation magnitudes theta of the data (rad): Model C the motions' rotation angles
  // (camera a); Models A and B the relative rotations between the used poses of camera a
  // (all pairs, or consecutive pairs beyond 200 poses).
  double theta_min = 0.0;
  double theta_median = 0.0;
  double theta_max = 0.0;
  // For single-axis data (all rotation vectors within ~6 degrees of one line): that axis,
  // unit, in camera a's frame (for single-axis data it is the same vector in w); zero when
  // the axes are spread.
  Eigen::Vector3d dominant_axis = Eigen::Vector3d::Zero();
  // What motion would fix the weak directions; empty when all is well.
  std::string advice;
};

// Result of EstimateModelA/B/C.
struct EstimationResult {
  EstimationStatus status = EstimationStatus::kFailed;
  // The extrinsics T_a_b (maps points in camera b's frame into camera a's).
  Rigid3 T_a_b;
  // 6x6 covariance of T_a_b over [omega; v] of the left perturbation T = ExpSE3(d) * T_hat
  // (rad, m), marginal over every other unknown. All NaN unless status == kOk.
  Matrix6d cov = Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN());
  // Model B only: the board-to-board transform T_w_v and its covariance (same convention).
  // Identity and NaN for Models A and C.
  Rigid3 T_w_v;
  Matrix6d cov_w_v = Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN());
  // |xi| = |translation of T_a_b| (m) and its standard deviation from `cov`
  // (SigmaTranslationNorm); sigma is +inf unless status == kOk.
  double xi_norm = 0.0;
  double sigma_xi_norm = std::numeric_limits<double>::infinity();
  // Whitened residual statistics of the used measurements at the estimate:
  // chi2 = sum of squared whitened residuals (robust loss not applied), dof = residuals -
  // tangent parameters (6 per nuisance pose plus 6 or 12), chi2_per_dof ~ 1 when the
  // covariances are right.
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof = 0.0;
  // Solver statistics summed over all solves (outlier rounds included); 0 and
  // "closed form" when only the closed form ran.
  int iterations = 0;
  std::string termination;
  // Indices into the input vector of the measurements used and of those rejected by the
  // outlier test; per-measurement chi2 (6 degrees of freedom) of every input measurement
  // at the final estimate (rejected ones included).
  std::vector<int> used;
  std::vector<int> rejected;
  std::vector<double> measurement_chi2;
  // The closed-form estimate the maximum-likelihood refinement started from.
  Rigid3 T_a_b_closed_form;
  ObservabilityDiagnosis observability;
  // Human-readable summary of what happened (always set).
  std::string message;

  bool IsUsable() const { return status == EstimationStatus::kOk; }
};

}  // namespace rigcal
