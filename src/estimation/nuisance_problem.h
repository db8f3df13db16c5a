// Private machinery shared by the Model A, B and C estimators: the maximum-likelihood problem
// in the nuisance formulation (one true pose/motion of camera a per measurement), its
// solution with Ceres, covariance, Fisher information and residual statistics.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/geometry/se3_manifold.h"

namespace rigcal::internal {

// Builds measurement k's cost function with the given sqrt informations (identity: raw
// errors). Its parameter blocks are the unknowns (X[, Y]), 7 doubles each, then the scalar
// unknowns (NuisanceModel::num_scalars, 1 double each, Euclidean), then nuisance k (7 doubles);
// its 12 residuals are camera a's then camera b's tangent errors.
using CostFactory = std::function<ceres::CostFunction*(int k, const Matrix6d& sqrt_info_a,
                                                       const Matrix6d& sqrt_info_b)>;

struct NuisanceModel {
  int num_unknowns = 1;         // 1 (X) or 2 (X, Y)
  int num_scalars = 0;          // scalar unknowns after X[, Y] (Model C with scale: ln s)
  std::vector<Matrix6d> cov_a;  // per measurement (the marginal blocks when `joint` is set)
  std::vector<Matrix6d> cov_b;
  MotionJointCovariance joint;  // optional dense joint covariances (Model C)
  CostFactory make_cost;
  int size() const { return static_cast<int>(cov_a.size()); }
  bool correlated() const { return !joint.empty(); }
  // Tangent dimension of all unknowns: [X; Y; scalars].
  int tangent_size() const { return 6 * num_unknowns + num_scalars; }
};

struct NuisanceState {
  std::vector<Rigid3> unknowns;  // X[, Y]
  std::vector<double> scalars;   // NuisanceModel::num_scalars values
  std::vector<Rigid3> nuisance;  // one per measurement (all of them, used or not)
};

// L^-1 for cov = L L^T, or false if cov is not symmetric positive definite and finite.
bool SqrtInformation(const Matrix6d& cov, Matrix6d* sqrt_info);

// Checks every covariance (and the joint ones); returns an empty string or what is wrong.
std::string ValidateCovariances(const NuisanceModel& model);

// One Ceres problem over the `active` measurements, starting from `state`.
class NuisanceProblem {
 public:
  NuisanceProblem(const NuisanceModel& model, const std::vector<int>& active,
                  const NuisanceState& state, const EstimatorOptions& options, bool robust);
  // Levenberg-Marquardt; updates the internal parameters.
  ceres::Solver::Summary Solve();
  // Writes the current unknowns and the active nuisance into *state.
  void CopyTo(NuisanceState* state) const;
  // Tangent-space covariances of the unknowns (ceres::Covariance, marginal over nuisance).
  bool Covariance(std::vector<Matrix6d>* covs, std::string* message);
  // Joint tangent-space covariance of all unknowns [X; Y; scalars] (tangent_size() square).
  bool JointCovariance(Eigen::MatrixXd* cov, std::string* message);

 private:
  const NuisanceModel& model_;
  std::vector<int> active_;
  EstimatorOptions options_;
  // Every parameter block in one buffer, [unknowns | scalars | nuisance]: ceres::Covariance
  // orders its columns by block address, so separate allocations made the covariance's
  // last digits depend on the heap's layout. The pointers index into it.
  std::vector<double> arena_;
  std::vector<double*> unknowns_;  // 7 doubles each
  std::vector<double*> scalars_;   // 1 double each
  std::vector<double*> nuisance_;  // 7 doubles each, indexed like active_
  Se3LeftManifold manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
};

// Marginal Fisher information (tangent_size() square: 6U + scalars) of the unknowns over the active
// measurements at `state`: J^T J of the whitened residuals in the tangent space, with the
// nuisance eliminated by the Schur complement.
Eigen::MatrixXd MarginalFisherInformation(const NuisanceModel& model,
                                          const std::vector<int>& active,
                                          const NuisanceState& state);

// Re-optimises nuisance k alone with the unknowns (and scalars) fixed (for rejected or
// closed-form-only measurements).
void RefineNuisance(const NuisanceModel& model, int k, const std::vector<Rigid3>& unknowns,
                    Rigid3* nuisance, const std::vector<double>& scalars = {});

// chi2 of measurement k at `state`: e_a' S_a^-1 e_a + e_b' S_b^-1 e_b with its marginal
// covariances (correlations with other measurements ignored).
double MeasurementChi2(const NuisanceModel& model, int k, const NuisanceState& state);

// Total chi2 of the active measurements (joint whitening when correlated).
double TotalChi2(const NuisanceModel& model, const std::vector<int>& active,
                 const NuisanceState& state);

// Upper-tail probability of chi2 with `dof` degrees of freedom.
double Chi2UpperTail(double x, int dof);

}  // namespace rigcal::internal
