// A lean maximum-likelihood solver for Models A, B and C, for Monte Carlo runs.
//
// It minimises EXACTLY the cost of rigcal's estimators (EstimateModelA/B/C with the Gaussian
// loss, estimation/cost_functions/): the nuisance formulation with the true pose (Models A, B)
// or motion (Model C) of camera a per measurement,
//   sum_k |L_a,k Log(A~_k P_k^-1)|^2 + |L_b,k Log(B~_k F_k^-1)|^2,
//   F_k = P_k X (A),  Y^-1 P_k X (B),  X^-1 P_k X (C),   L = sqrt information,
// over X = T_a_b [, Y = T_w_v] and the P_k, with left perturbations T <- ExpSE3(d) T. What it
// leaves out is the product's overhead a Monte Carlo does not need: Ceres' problem set-up and
// automatic differentiation (it uses analytic Jacobians built from the SE(3) right Jacobian),
// the outlier test, ceres::Covariance and the observability text. It eliminates each P_k by
// its 6x6 Schur complement, so an iteration costs O(N). Its covariance of the unknowns is the
// inverse of the marginal Fisher information at the estimate (what ceres::Covariance returns
// for these problems); at the truth with noise-free residuals the same matrix is the
// Cramer-Rao bound (equal to CramerRaoBoundModelA/B/C; see tests/simulation/fast_ml_test.cc).
//
// Levenberg-Marquardt with Marquardt's diagonal scaling; started at the truth (as the paper
// does: "all solutions are initialized with ground-truth values") its first step is a
// Gauss-Newton step and it converges in 2-3 iterations.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rigcal/data/measurements.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

enum class MlModel { kA, kB, kC };

// "A", "B" or "C".
const char* MlModelName(MlModel model);

struct FastMlOptions {
  int max_iterations = 50;
  // Stops when the model's predicted cost decrease is below function_tolerance * cost.
  double function_tolerance = 1e-10;
  // The thresholds of ObservabilityDiagnosis (EstimatorOptions' defaults): a normalised Fisher
  // eigenvalue below unobservable_eigenvalue flags the estimate unobservable, below
  // weak_eigenvalue weak.
  double unobservable_eigenvalue = 1e-4;
  double weak_eigenvalue = 1e-2;

  void Check() const;
};

// The measurements of one problem, with the model's meaning of A and B (as in PosePair and
// MotionPair): a = A~_k = camera a's pose (A, B) or motion (C); b = B~_k.
struct FastMlProblem {
  MlModel model = MlModel::kA;
  std::vector<PoseWithCovariance> a;
  std::vector<PoseWithCovariance> b;
};

FastMlProblem MakeFastMlProblem(MlModel model, const std::vector<PosePair>& pairs);
FastMlProblem MakeFastMlProblem(const std::vector<MotionPair>& motions);  // Model C
// The same into *out, reusing its capacity.
void MakeFastMlProblem(MlModel model, const std::vector<PosePair>& pairs, FastMlProblem* out);
void MakeFastMlProblem(const std::vector<MotionPair>& motions, FastMlProblem* out);

struct FastMlResult {
  bool converged = false;  // false: max_iterations reached or a non-finite state
  Rigid3 T_a_b;
  Rigid3 T_w_v;  // Model B only
  int iterations = 0;
  double initial_cost = 0.0;  // sum of squared whitened residuals
  double final_cost = 0.0;
  // Inverse marginal Fisher information of [X] (6x6) or [X; Y] (12x12) at the estimate,
  // left-perturbation tangent [omega; v] per unknown; +inf entries when it is singular.
  Eigen::MatrixXd cov;
  // Eigenvalues (ascending) of the normalised Fisher information (ObservabilityDiagnosis'
  // definition) at the estimate, and what they say.
  Eigen::VectorXd normalised_eigenvalues;
  bool unobservable = false;
  bool weak = false;  // some eigenvalue below weak_eigenvalue (includes unobservable)
};

// Solves from the given start: x0 = T_a_b, y0 = T_w_v (Model B; ignored otherwise); the
// nuisance starts at the measured a. Throws CheckError for mismatched sizes or covariances that
// are not positive definite.
FastMlResult SolveFastMl(const FastMlProblem& problem, const Rigid3& x0, const Rigid3& y0,
                         const FastMlOptions& options = FastMlOptions());

// Closed-form start with rigcal's solvers (SolveAxB, SolveAxYbShah, SolveAxXbParkMartin);
// false when the solver returns no solution.
bool FastMlClosedForm(const FastMlProblem& problem, Rigid3* x0, Rigid3* y0);

// Cramer-Rao bound of T_a_b (6x6), marginal over Y and the nuisance, with problem.a taken as
// the TRUE camera-a transforms (problem.b's poses are ignored; their covariances are used).
// +inf entries when the information is singular. `crb_full` (optional) receives the bound of
// all unknowns (12x12 for Model B).
Matrix6d FastCramerRaoBound(const FastMlProblem& problem, const Rigid3& T_a_b, const Rigid3& T_w_v,
                            Eigen::MatrixXd* crb_full = nullptr);

// Inverse of the SE(3) left Jacobian for xi = [omega; v] (exact, closed form):
//   ExpSE3(xi + d) = ExpSE3(J_l(xi) d) ExpSE3(xi) to first order.
Matrix6d LeftJacobianInverseSE3(const Vector6d& xi);

}  // namespace rigcal
