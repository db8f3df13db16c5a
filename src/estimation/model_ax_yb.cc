#include "rigcal/estimation/model_ax_yb.h"

#include "rigcal/estimation/cost_functions/ax_yb_residual.h"
#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"
#include "rigcal/estimation/solvers/solve_ax_yb_shah.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"
#include "run_estimator.h"

namespace rigcal {
namespace {

internal::NuisanceModel MakeModel(const std::vector<Rigid3>& w_a, const std::vector<Rigid3>& v_b,
                                  const std::vector<PosePair>& pairs) {
  internal::NuisanceModel model;
  model.num_unknowns = 2;
  std::vector<PoseWithCovariance> a, b;
  for (const PosePair& p : pairs) {
    a.push_back(p.a);
    b.push_back(p.b);
  }
  internal::FillCovariances(a, b, MotionJointCovariance(), &model);
  model.make_cost = [w_a, v_b](int k, const Matrix6d& la, const Matrix6d& lb) {
    return AxYbResidual::Create(w_a[k], v_b[k], la, lb);
  };
  return model;
}

// Sum over pairs of the squared whitened closure error of camera b's pose:
// |L_b Log(P_v_b (Y^-1 P_w_a X)^-1)|^2 (camera a's poses taken as measured).
double ClosureCost(const std::vector<Rigid3>& w_a, const std::vector<Rigid3>& v_b,
                   const std::vector<PosePair>& pairs, const Rigid3& x, const Rigid3& y) {
  double cost = 0.0;
  for (size_t i = 0; i < w_a.size(); ++i) {
    const Vector6d e = LogSE3(v_b[i] * (y.Inverse() * w_a[i] * x).Inverse());
    cost += e.dot(pairs[i].b.cov.ldlt().solve(e));
  }
  return cost;
}

// Second closed form, for data on which Shah's null space is not unique (rotations about a
// single axis): motions relative to the first pose satisfy M_a X = X M_b with
// M_a = P_w_a,0^-1 P_w_a,i, M_b = P_v_b,0^-1 P_v_b,i, so Park-Martin gives X; then
// Y = mean of P_w_a,i X P_v_b,i^-1.
bool SolveViaMotions(const std::vector<Rigid3>& w_a, const std::vector<Rigid3>& v_b, Rigid3* x,
                     Rigid3* y) {
  std::vector<Rigid3> m_a, m_b, x_sol;
  for (size_t i = 1; i < w_a.size(); ++i) {
    m_a.push_back(w_a[0].Inverse() * w_a[i]);
    m_b.push_back(v_b[0].Inverse() * v_b[i]);
  }
  if (SolveAxXbParkMartin(m_a, m_b, &x_sol) == 0) return false;
  std::vector<Rigid3> y_i;
  for (size_t i = 0; i < w_a.size(); ++i) y_i.push_back(w_a[i] * x_sol[0] * v_b[i].Inverse());
  try {
    *y = MeanSE3(y_i);
  } catch (const CheckError&) {
    return false;
  }
  *x = x_sol[0];
  return true;
}

}  // namespace

EstimationResult EstimateModelB(const std::vector<PosePair>& pairs,
                                const EstimatorOptions& options) {
  std::vector<Rigid3> w_a, v_b;
  for (const PosePair& p : pairs) {
    w_a.push_back(p.a.pose);
    v_b.push_back(p.b.pose);
  }
  internal::EstimatorSetup setup;
  setup.kind = internal::ModelKind::kB;
  setup.model = MakeModel(w_a, v_b, pairs);
  setup.camera_a = w_a;
  setup.min_measurements = 2;
  setup.measurement_name = "pose pairs";
  // Shah's closed form, or the motion-based one where that closes the poses better.
  std::vector<Rigid3> x, y;
  bool ok = pairs.size() >= 2 && SolveAxYbShah(w_a, v_b, &x, &y) > 0;
  Rigid3 x2, y2;
  if (pairs.size() >= 2 && SolveViaMotions(w_a, v_b, &x2, &y2) &&
      (!ok || ClosureCost(w_a, v_b, pairs, x2, y2) < ClosureCost(w_a, v_b, pairs, x[0], y[0]))) {
    x = {x2};
    y = {y2};
    ok = true;
  }
  internal::NuisanceState state;
  if (ok) state.unknowns = {x[0], y[0]};
  state.nuisance = w_a;
  return internal::RunEstimator(setup, state, ok, options);
}

Matrix6d CramerRaoBoundModelB(const Rigid3& T_a_b, const Rigid3& T_w_v,
                              const std::vector<PosePair>& pairs, Matrix6d* crb_w_v) {
  std::vector<Rigid3> w_a, v_b;
  for (const PosePair& p : pairs) {
    w_a.push_back(p.a.pose);
    v_b.push_back(T_w_v.Inverse() * p.a.pose * T_a_b);
  }
  internal::NuisanceState truth;
  truth.unknowns = {T_a_b, T_w_v};
  truth.nuisance = w_a;
  const Eigen::MatrixXd crb = internal::CramerRaoBound(MakeModel(w_a, v_b, pairs), truth);
  if (crb_w_v != nullptr) *crb_w_v = crb.bottomRightCorner<6, 6>();
  return crb.topLeftCorner<6, 6>();
}

}  // namespace rigcal
