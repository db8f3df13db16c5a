#include "rigcal/estimation/model_ax_xb.h"

#include "rigcal/estimation/cost_functions/ax_xb_residual.h"
#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"
#include "run_estimator.h"

namespace rigcal {
namespace {

internal::NuisanceModel MakeModel(const std::vector<Rigid3>& m_a, const std::vector<Rigid3>& m_b,
                                  const std::vector<MotionPair>& motions,
                                  const MotionJointCovariance& joint) {
  internal::NuisanceModel model;
  model.num_unknowns = 1;
  std::vector<PoseWithCovariance> a, b;
  for (const MotionPair& m : motions) {
    a.push_back(m.a);
    b.push_back(m.b);
  }
  internal::FillCovariances(a, b, joint, &model);
  model.make_cost = [m_a, m_b](int k, const Matrix6d& la, const Matrix6d& lb) {
    return AxXbResidual::Create(m_a[k], m_b[k], la, lb);
  };
  return model;
}

}  // namespace

EstimationResult EstimateModelC(const std::vector<MotionPair>& motions,
                                const EstimatorOptions& options,
                                const MotionJointCovariance& joint) {
  std::vector<Rigid3> m_a, m_b;
  for (const MotionPair& m : motions) {
    m_a.push_back(m.a.pose);
    m_b.push_back(m.b.pose);
  }
  internal::EstimatorSetup setup;
  setup.kind = internal::ModelKind::kC;
  setup.model = MakeModel(m_a, m_b, motions, joint);
  setup.camera_a = m_a;
  setup.min_measurements = 2;
  setup.measurement_name = "motions";
  std::vector<Rigid3> x;
  const bool ok = !motions.empty() && SolveAxXbParkMartin(m_a, m_b, &x) > 0;
  internal::NuisanceState state;
  if (ok) state.unknowns = {x[0]};
  state.nuisance = m_a;
  return internal::RunEstimator(setup, state, ok, options);
}

Matrix6d CramerRaoBoundModelC(const Rigid3& T_a_b, const std::vector<MotionPair>& motions,
                              const MotionJointCovariance& joint) {
  std::vector<Rigid3> m_a, m_b;
  for (const MotionPair& m : motions) {
    m_a.push_back(m.a.pose);
    m_b.push_back(T_a_b.Inverse() * m.a.pose * T_a_b);
  }
  internal::NuisanceState truth;
  truth.unknowns = {T_a_b};
  truth.nuisance = m_a;
  return internal::CramerRaoBound(MakeModel(m_a, m_b, motions, joint), truth);
}

}  // namespace rigcal
