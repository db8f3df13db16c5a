#include "rigcal/estimation/model_ax_b.h"

#include "rigcal/estimation/cost_functions/ax_b_residual.h"
#include "rigcal/estimation/solvers/solve_ax_b.h"
#include "run_estimator.h"

namespace rigcal {
namespace {

internal::NuisanceModel MakeModel(const std::vector<Rigid3>& w_a, const std::vector<Rigid3>& w_b,
                                  const std::vector<PosePair>& pairs) {
  internal::NuisanceModel model;
  model.num_unknowns = 1;
  std::vector<PoseWithCovariance> a, b;
  for (const PosePair& p : pairs) {
    a.push_back(p.a);
    b.push_back(p.b);
  }
  internal::FillCovariances(a, b, MotionJointCovariance(), &model);
  model.make_cost = [w_a, w_b](int k, const Matrix6d& la, const Matrix6d& lb) {
    return AxBResidual::Create(w_a[k], w_b[k], la, lb);
  };
  return model;
}

}  // namespace

EstimationResult EstimateModelA(const std::vector<PosePair>& pairs,
                                const EstimatorOptions& options) {
  std::vector<Rigid3> w_a, w_b;
  for (const PosePair& p : pairs) {
    w_a.push_back(p.a.pose);
    w_b.push_back(p.b.pose);
  }
  internal::EstimatorSetup setup;
  setup.kind = internal::ModelKind::kA;
  setup.model = MakeModel(w_a, w_b, pairs);
  setup.camera_a = w_a;
  setup.min_measurements = 1;
  setup.measurement_name = "pose pairs";
  std::vector<Rigid3> solutions;
  const bool ok = !pairs.empty() && SolveAxB(w_a, w_b, &solutions) > 0;
  internal::NuisanceState state;
  if (ok) state.unknowns = {solutions[0]};
  state.nuisance = w_a;
  return internal::RunEstimator(setup, state, ok, options);
}

Matrix6d CramerRaoBoundModelA(const Rigid3& T_a_b, const std::vector<PosePair>& pairs) {
  std::vector<Rigid3> w_a, w_b;
  for (const PosePair& p : pairs) {
    w_a.push_back(p.a.pose);
    w_b.push_back(p.a.pose * T_a_b);
  }
  internal::NuisanceState truth;
  truth.unknowns = {T_a_b};
  truth.nuisance = w_a;
  return internal::CramerRaoBound(MakeModel(w_a, w_b, pairs), truth);
}

}  // namespace rigcal
