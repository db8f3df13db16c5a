// Model C, AX=XB, with an unknown scale: camera b sees no board and its relative motions come
// from MONOCULAR visual odometry (VO), whose translations are known only up to one scale per
// sequence; camera a's board odometry gives metric motions.
//
//   A = M_a'a : camera a's motion, metric (T_a'_a, as in model_ax_xb.h),
//   X = T_a_b : the extrinsics, metric,
//   B = M_b'b : camera b's motion, rotation exact, translation in VO units,
//   s         : metres per VO unit (> 0), one per sequence (one call);
//   A X = X S(B),  S(R, t) = (R, s t),  i.e.
//     R_A R_X = R_X R_B,   R_A t_X + t_A = R_X (s t_B) + t_X.
// S is a group automorphism of SE(3) (S(M N) = S(M) S(N)), so motions formed from VO poses
// (MotionsFromPoses on poses in VO units) stay consistent with it.
//
// Noise model (the VO reports its covariance in its own units, so that is where the noise is):
//   M~_a = ExpSE3(n_a) M_a,                 n_a ~ N(0, Sigma_a)   [rad; m],
//   M~_b = ExpSE3(n_b) S^-1(X^-1 M_a X),    n_b ~ N(0, Sigma_b)   [rad; VO units],
// i.e. the noise is on the UNSCALED measurement, and MotionPair::b.cov (or
// MotionJointCovariance::b, e.g. from the VO's bundle adjustment) is Sigma_b in VO units, used
// as given (it does not depend on s: no log-det term, the likelihood is a weighted least
// squares). Equivalently, the scaled measurement S(M~_b) = ExpSE3(D n_b) X^-1 M_a X with
// D = diag(I3, s I3): in metres its covariance is D Sigma_b D (translation block times s^2,
// rotation-translation block times s).
//
// MotionPair::a is the metric camera, MotionPair::b the scaled (VO) one. A caller whose
// monocular camera is the pair's "a" swaps the two (and inverts the result: T_b_a =
// T_a_b^-1, its covariance by InverseCovariance).
//
// Estimation: closed form (SolveAxXbScaled: Park-Martin rotation, least squares in [t_X; s]),
// then maximum likelihood over X, u = ln s and camera a's true motions as nuisance parameters
// (AxXbScaledResidual; full 6x6 covariances, or the joint covariances when motions share
// poses), with the robust loss and outlier test of EstimatorOptions, exactly as EstimateModelC.
//
// Observability: the 7x7 Fisher information over [omega; v; ln s], marginalised over the
// nuisance motions, is normalised as in ObservabilityDiagnosis, with camera b's covariances
// converted to metres (D Sigma_b D) and the scale entry treated as a translation of length
// l_a: S_scale = sigma_trans / l_a, l_a the RMS over motions of max(|t_A|, s |t_B|) (m); i.e.
// a normalised unit of ln s is the relative change of s that moves a metric translation of
// length l_a by one translation sigma. An eigenvalue along the scale is then about
// (|s t_B| / l_a)^2: ~1 when camera b translates as much as camera a, noise-level (1.7e-5 on
// the tests' data, 30 motions) when camera b only rotates about its own centre. The scale is also
// declared unobservable, whatever the eigenvalues, when camera b's measured translations are not
// significantly above their noise: the upper-tail probability of z = sum_k t_B,k^T C_k^-1 t_B,k
// under chi2(3K) is above 1e-3 (C_k the translation covariance of motion k, TranslationCovariance;
// correlations between motions ignored in this test). xi needs rotations about two non-parallel
// axes, as for Model C. The last eigenvector entry is the scale's (eigenvectors are 7-vectors).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"

namespace rigcal {

using Matrix7d = Eigen::Matrix<double, 7, 7>;

struct ScaledEstimationResult {
  // T_a_b, its 6x6 covariance (marginal over the scale and the nuisance motions), statistics
  // (dof = 6 K - 7) and the observability diagnosis (7 eigenvalues, the last tangent entry the
  // scale's). result.status governs the scale too.
  EstimationResult result;
  // s, metres per VO unit (camera b's metric translation = s * its VO translation), and its
  // standard deviation (+inf unless result.status == kOk). NaN if the estimation failed.
  double scale = std::numeric_limits<double>::quiet_NaN();
  double sigma_scale = std::numeric_limits<double>::infinity();
  // The closed-form s the refinement started from (may be <= 0 for degenerate data).
  double scale_closed_form = std::numeric_limits<double>::quiet_NaN();
  // Joint covariance over [omega; v; s] (rad, m, m per VO unit) of T_a_b's left perturbation
  // and s; its top-left 6x6 block equals result.cov. All NaN unless result.status == kOk.
  Matrix7d cov_with_scale = Matrix7d::Constant(std::numeric_limits<double>::quiet_NaN());

  bool IsUsable() const { return result.IsUsable(); }
};

// Estimates T_a_b and s from motions[k] = {M_a'a (metric), M_b'b (VO units)} with their
// covariances (b's in VO units). `joint`, if not empty, gives the joint covariance of each
// camera's motions (MotionJointCovariance; b's in VO units); then, as in EstimateModelC, the
// robust loss is not applied and the outlier test uses the marginal covariances.
// Status:
//   kFailed        a covariance that is not positive definite, a joint covariance of the
//                  wrong size, or a closed-form scale <= 0 although camera b's translations
//                  are significant (its odometry contradicts camera a's motions: wrong
//                  direction or pairing); message says which;
//   kUnobservable  fewer than 2 motions; motions without rotation (all of xi); rotation
//                  about one axis only (translation along it); camera b without translation
//                  ("unobservable: the scale of camera b's odometry: its motions contain no
//                  translation ..."); the estimate is reported, the covariances are NaN;
//   kOk            estimate, covariances and diagnosis usable.
// Throws CheckError if options.Check() fails.
ScaledEstimationResult EstimateModelCWithScale(
    const std::vector<MotionPair>& motions, const EstimatorOptions& options = EstimatorOptions(),
    const MotionJointCovariance& joint = MotionJointCovariance());

// Cramer-Rao bound (7x7 over [omega; v; s]) of T_a_b and the scale, marginalised over the
// nuisance motions. motions[k].a.pose is taken as the TRUE M_a'a; motions[k].b.pose is ignored
// (the truth is S^-1(T_a_b^-1 M_a'a T_a_b)); the covariances (or `joint`) are used, b's in VO
// units. +inf entries if the information is singular. Throws CheckError for scale <= 0 or a
// covariance that is not positive definite.
Matrix7d CramerRaoBoundModelCWithScale(
    const Rigid3& T_a_b, double scale, const std::vector<MotionPair>& motions,
    const MotionJointCovariance& joint = MotionJointCovariance());

}  // namespace rigcal
