#include "run_estimator.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "rigcal/estimation/solver_termination.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/util/error.h"

namespace rigcal::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMeasurementDof = 6;  // 12 residuals less 6 nuisance parameters

// Inverse of a symmetric information matrix, or false if it is not positive definite.
bool InvertInformation(const Eigen::MatrixXd& info, Eigen::MatrixXd* cov) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(info);
  const Eigen::VectorXd ev = eig.eigenvalues();
  if (!ev.allFinite() || ev(0) <= 1e-14 * std::max(ev(ev.size() - 1), 1e-300)) return false;
  *cov = eig.eigenvectors() * ev.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  return true;
}

void FlagUnobservable(EstimationResult* r) {
  r->status = EstimationStatus::kUnobservable;
  r->cov.setConstant(kNaN);
  r->cov_w_v.setConstant(kNaN);
  r->sigma_xi_norm = kInf;
}

std::string Summary(const EstimationResult& r, ModelKind kind, const char* name, int total) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), "Model %s: %zu of %d %s used", ModelName(kind), r.used.size(),
                total, name);
  std::string s = buf;
  if (!r.rejected.empty()) s += ", " + std::to_string(r.rejected.size()) + " rejected as outliers";
  if (r.status == EstimationStatus::kOk) {
    std::snprintf(buf, sizeof(buf),
                  "; |xi| = %.6f m +- %.6f m; chi2/dof = %.3f (dof %d); %s after %d iterations",
                  r.xi_norm, r.sigma_xi_norm, r.chi2_per_dof, r.dof, r.termination.c_str(),
                  r.iterations);
    s += buf;
  } else if (r.status == EstimationStatus::kUnobservable) {
    s += "; UNOBSERVABLE:";
    for (const auto& d : r.observability.directions) s += " " + d + ";";
    if (!r.observability.advice.empty()) s += " " + r.observability.advice;
  }
  return s;
}

}  // namespace

void FillCovariances(const std::vector<PoseWithCovariance>& a,
                     const std::vector<PoseWithCovariance>& b, const MotionJointCovariance& joint,
                     NuisanceModel* model) {
  const int n = static_cast<int>(a.size());
  const bool ja = joint.a.rows() == 6 * n && joint.a.cols() == 6 * n;
  const bool jb = joint.b.rows() == 6 * n && joint.b.cols() == 6 * n;
  for (int k = 0; k < n; ++k) {
    model->cov_a.push_back(ja ? Matrix6d(joint.a.block<6, 6>(6 * k, 6 * k)) : a[k].cov);
    model->cov_b.push_back(jb ? Matrix6d(joint.b.block<6, 6>(6 * k, 6 * k)) : b[k].cov);
  }
  model->joint = joint;
}

namespace {

// Maximum likelihood from `state` over `*active`, rejecting the worst measurement while its
// chi2 fails the outlier test. Leaves the last problem in *problem (for the covariance).
// Returns false (with result->message set) if a solve fails.
bool SolveWithOutlierTest(const EstimatorSetup& setup, const EstimatorOptions& options,
                          NuisanceState* state, std::vector<int>* active,
                          std::vector<int>* rejected, std::unique_ptr<NuisanceProblem>* problem,
                          EstimationResult* result) {
  const NuisanceModel& model = setup.model;
  const int max_rejections = static_cast<int>(options.max_outlier_fraction * model.size());
  while (true) {
    *problem = std::make_unique<NuisanceProblem>(model, *active, *state, options,
                                                 options.robust_loss != RobustLoss::kNone);
    const ceres::Solver::Summary summary = (*problem)->Solve();
    result->iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    result->termination = SolverTermination(summary);
    if (!summary.IsSolutionUsable()) {
      result->message =
          std::string("Model ") + ModelName(setup.kind) + ": the solver failed: " + summary.message;
      return false;
    }
    (*problem)->CopyTo(state);
    if (!options.reject_outliers || static_cast<int>(rejected->size()) >= max_rejections ||
        static_cast<int>(active->size()) <= setup.min_measurements) {
      return true;
    }
    int worst = -1;
    double worst_chi2 = -1.0;
    for (int k : *active) {
      const double c = MeasurementChi2(model, k, *state);
      if (c > worst_chi2) {
        worst_chi2 = c;
        worst = k;
      }
    }
    if (Chi2UpperTail(worst_chi2, kMeasurementDof) >= options.outlier_probability) return true;
    rejected->push_back(worst);
    active->erase(std::find(active->begin(), active->end(), worst));
  }
}

// Estimate, residual statistics and observability at the final state.
void FillEstimate(const EstimatorSetup& setup, const EstimatorOptions& options,
                  const NuisanceState& state, const std::vector<int>& active,
                  const Eigen::MatrixXd& fisher, EstimationResult* result) {
  const NuisanceModel& model = setup.model;
  result->T_a_b = state.unknowns[0];
  if (model.num_unknowns > 1) result->T_w_v = state.unknowns[1];
  result->xi_norm = result->T_a_b.translation.norm();
  result->used = active;
  result->measurement_chi2.clear();
  for (int k = 0; k < model.size(); ++k) {
    result->measurement_chi2.push_back(MeasurementChi2(model, k, state));
  }
  result->chi2 = TotalChi2(model, active, state);
  result->dof = 6 * static_cast<int>(active.size()) - model.tangent_size();
  result->chi2_per_dof = result->dof > 0 ? result->chi2 / result->dof : kNaN;
  if (setup.diagnose) {
    result->observability = setup.diagnose(fisher, state, active);
    return;
  }
  std::vector<Rigid3> used_a;
  for (int k : active) used_a.push_back(setup.camera_a[k]);
  result->observability =
      Diagnose(setup.kind, fisher, model, active, DataRotations(setup.kind, used_a), options);
}

// Covariances from ceres::Covariance (ML) or the inverse Fisher information (closed form
// only). Returns false if they do not exist (rank deficiency), with a direction added.
// With scalar unknowns the joint covariance goes into *joint.
bool FillCovariance(const NuisanceModel& model, NuisanceProblem* problem,
                    const Eigen::MatrixXd& fisher, EstimationResult* result,
                    Eigen::MatrixXd* joint) {
  const int num_unknowns = model.num_unknowns;
  std::vector<Matrix6d> covs;
  std::string message;
  Eigen::MatrixXd inverse;
  if (problem != nullptr && model.num_scalars > 0) {
    if (!problem->JointCovariance(&inverse, &message)) {
      result->observability.directions.push_back("unobservable: " + message);
      return false;
    }
    for (int u = 0; u < num_unknowns; ++u) covs.push_back(inverse.block<6, 6>(6 * u, 6 * u));
  } else if (problem != nullptr) {
    if (!problem->Covariance(&covs, &message)) {
      result->observability.directions.push_back("unobservable: " + message);
      return false;
    }
  } else if (InvertInformation(fisher, &inverse)) {
    for (int u = 0; u < num_unknowns; ++u) covs.push_back(inverse.block<6, 6>(6 * u, 6 * u));
  } else {
    return false;
  }
  if (model.num_scalars > 0) *joint = inverse;
  result->cov = covs[0];
  if (num_unknowns > 1) result->cov_w_v = covs[1];
  result->sigma_xi_norm = SigmaTranslationNorm(result->T_a_b, result->cov);
  return true;
}

// kFailed or kUnobservable for input that cannot be estimated at all; true if it can.
bool CheckInput(const EstimatorSetup& setup, bool closed_form_ok, EstimationResult* result) {
  const std::string prefix = std::string("Model ") + ModelName(setup.kind) + ": ";
  const std::string validation = ValidateCovariances(setup.model);
  if (!validation.empty()) {
    result->status = EstimationStatus::kFailed;
    result->message = prefix + validation;
    return false;
  }
  const int total = setup.model.size();
  if (total < setup.min_measurements) {
    FlagUnobservable(result);
    for (int k = 0; k < total; ++k) result->used.push_back(k);
    result->message = prefix + std::to_string(total) + " " + setup.measurement_name +
                      ", at least " + std::to_string(setup.min_measurements) + " needed";
    result->observability.directions.push_back("unobservable: too few " +
                                               std::string(setup.measurement_name));
    result->observability.advice = "record more views";
    return false;
  }
  if (!closed_form_ok) {
    result->status = EstimationStatus::kFailed;
    result->message = prefix + "the closed-form solver found no solution";
    return false;
  }
  return true;
}

}  // namespace

EstimationResult RunEstimator(const EstimatorSetup& setup, const NuisanceState& closed_form,
                              bool closed_form_ok, const EstimatorOptions& options,
                              RunDetails* details) {
  options.Check();
  const NuisanceModel& model = setup.model;
  EstimationResult result;
  result.termination = "closed form";
  if (details != nullptr) {
    details->state = closed_form;
    details->cov = Eigen::MatrixXd::Constant(model.tangent_size(), model.tangent_size(), kNaN);
  }
  if (!CheckInput(setup, closed_form_ok, &result)) return result;

  std::vector<int> active(model.size());
  std::iota(active.begin(), active.end(), 0);
  NuisanceState state = closed_form;
  result.T_a_b_closed_form = state.unknowns[0];
  // Observability is judged at the final estimate, not at the closed form: on degenerate data
  // the closed form can be far off in the observable directions too, and the Fisher
  // information there would misname the weak directions. LM copes with the singular
  // directions (its damping keeps each step finite; they do not move the cost).
  std::unique_ptr<NuisanceProblem> problem;
  std::vector<int> rejected;
  if (options.maximum_likelihood) {
    if (!SolveWithOutlierTest(setup, options, &state, &active, &rejected, &problem, &result)) {
      result.status = EstimationStatus::kFailed;
      result.used = active;
      return result;
    }
  } else {
    for (int k : active) {
      RefineNuisance(model, k, state.unknowns, &state.nuisance[k], state.scalars);
    }
  }
  for (int k : rejected) {
    RefineNuisance(model, k, state.unknowns, &state.nuisance[k], state.scalars);
  }
  result.rejected = rejected;
  const Eigen::MatrixXd fisher = MarginalFisherInformation(model, active, state);
  FillEstimate(setup, options, state, active, fisher, &result);
  result.status = EstimationStatus::kOk;
  const int dim = model.tangent_size();
  Eigen::MatrixXd joint_cov = Eigen::MatrixXd::Constant(dim, dim, kNaN);
  if (result.observability.num_unobservable > 0 ||
      (options.compute_covariance &&
       !FillCovariance(model, problem.get(), fisher, &result, &joint_cov))) {
    FlagUnobservable(&result);
    joint_cov.setConstant(kNaN);
  }
  result.message = Summary(result, setup.kind, setup.measurement_name, model.size());
  if (details != nullptr) {
    details->state = state;
    details->cov = joint_cov;
  }
  return result;
}

Eigen::MatrixXd CramerRaoBound(const NuisanceModel& model, const NuisanceState& truth) {
  RIGCAL_CHECK(ValidateCovariances(model).empty()) << ValidateCovariances(model);
  std::vector<int> all(model.size());
  std::iota(all.begin(), all.end(), 0);
  const Eigen::MatrixXd fisher = MarginalFisherInformation(model, all, truth);
  Eigen::MatrixXd cov;
  if (!InvertInformation(fisher, &cov)) {
    return Eigen::MatrixXd::Constant(fisher.rows(), fisher.cols(), kInf);
  }
  return cov;
}

}  // namespace rigcal::internal
