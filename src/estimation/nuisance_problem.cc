#include "nuisance_problem.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "rigcal/estimation/cost_functions/correlated_cost_function.h"
#include "rigcal/util/error.h"

namespace rigcal::internal {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Matrix76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;

// Joint covariance of the stacked raw errors [e_a0; e_b0; e_a1; e_b1; ...] of the active
// measurements (camera a and b independent), and its whitening W = L^-1.
Eigen::MatrixXd JointWhitening(const NuisanceModel& model, const std::vector<int>& active) {
  const int n = static_cast<int>(active.size());
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(12 * n, 12 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int ki = active[i], kj = active[j];
      if (model.joint.a.size() > 0) {
        sigma.block<6, 6>(12 * i, 12 * j) = model.joint.a.block<6, 6>(6 * ki, 6 * kj);
      } else if (i == j) {
        sigma.block<6, 6>(12 * i, 12 * j) = model.cov_a[ki];
      }
      if (model.joint.b.size() > 0) {
        sigma.block<6, 6>(12 * i + 6, 12 * j + 6) = model.joint.b.block<6, 6>(6 * ki, 6 * kj);
      } else if (i == j) {
        sigma.block<6, 6>(12 * i + 6, 12 * j + 6) = model.cov_b[ki];
      }
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  RIGCAL_CHECK(llt.info() == Eigen::Success) << "joint covariance is not positive definite";
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(12 * n, 12 * n);
  llt.matrixL().solveInPlace(w);
  return w;
}

// Evaluates `cost` at the given blocks; fills the 12 residuals and, if `tangent_jac` is not
// null, the tangent-space Jacobians (12 x 6 per 7-double SE(3) block, 12 x 1 per scalar).
void EvaluateTangent(const ceres::CostFunction& cost, const std::vector<const double*>& params,
                     Eigen::Matrix<double, 12, 1>* residual,
                     std::vector<Eigen::MatrixXd>* tangent_jac) {
  const size_t nb = params.size();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  RIGCAL_CHECK_EQ(sizes.size(), nb);
  std::vector<RowMajorMatrix> amb(nb);
  std::vector<double*> ptrs(nb);
  for (size_t j = 0; j < nb; ++j) {
    amb[j].resize(12, sizes[j]);
    ptrs[j] = amb[j].data();
  }
  RIGCAL_CHECK(cost.Evaluate(params.data(), residual->data(),
                             tangent_jac != nullptr ? ptrs.data() : nullptr))
      << "cost function evaluation failed";
  if (tangent_jac == nullptr) return;
  tangent_jac->resize(nb);
  Se3LeftManifold manifold;
  for (size_t j = 0; j < nb; ++j) {
    if (sizes[j] != 7) {
      (*tangent_jac)[j] = amb[j];  // Euclidean scalar block
      continue;
    }
    Matrix76 plus;
    manifold.PlusJacobian(params[j], plus.data());
    (*tangent_jac)[j] = amb[j] * plus;
  }
}

// Parameter pointers of one measurement's cost: unknowns, scalars, nuisance.
std::vector<const double*> CostParams(const std::vector<std::array<double, 7>>& unknowns,
                                      const std::vector<double>& scalars,
                                      const std::array<double, 7>& nuisance) {
  std::vector<const double*> params;
  for (const auto& u : unknowns) params.push_back(u.data());
  for (const double& x : scalars) params.push_back(&x);
  params.push_back(nuisance.data());
  return params;
}

std::vector<std::array<double, 7>> Pack(const std::vector<Rigid3>& transforms) {
  std::vector<std::array<double, 7>> out;
  for (const Rigid3& t : transforms) out.push_back(PackRigid3(t));
  return out;
}

std::unique_ptr<ceres::CostFunction> WhitenedCost(const NuisanceModel& model, int k) {
  Matrix6d la, lb;
  RIGCAL_CHECK(SqrtInformation(model.cov_a[k], &la) && SqrtInformation(model.cov_b[k], &lb));
  return std::unique_ptr<ceres::CostFunction>(model.make_cost(k, la, lb));
}

void ConfigureSolver(const EstimatorOptions& options, ceres::Solver::Options* so) {
  so->minimizer_type = ceres::TRUST_REGION;
  so->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so->max_num_iterations = options.max_iterations;
  so->function_tolerance = options.function_tolerance;
  so->gradient_tolerance = options.gradient_tolerance;
  so->parameter_tolerance = options.parameter_tolerance;
  so->num_threads = options.num_threads;
  so->logging_type = ceres::SILENT;
  so->minimizer_progress_to_stdout = false;
}

// Regularised lower incomplete gamma P(a, x) (Numerical Recipes' series / continued fraction).
double RegularizedGammaQ(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1.0) {
    double sum = 1.0 / a, del = sum, ap = a;
    for (int n = 0; n < 500; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-15) break;
    }
    return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

}  // namespace

bool SqrtInformation(const Matrix6d& cov, Matrix6d* sqrt_info) {
  if (!cov.allFinite() || (cov - cov.transpose()).norm() > 1e-9 * cov.norm()) return false;
  const Eigen::LLT<Matrix6d> llt(0.5 * (cov + cov.transpose()));
  if (llt.info() != Eigen::Success) return false;
  Matrix6d l_inv = Matrix6d::Identity();
  llt.matrixL().solveInPlace(l_inv);
  if (!l_inv.allFinite()) return false;
  *sqrt_info = l_inv;
  return true;
}

std::string ValidateCovariances(const NuisanceModel& model) {
  Matrix6d unused;
  for (int k = 0; k < model.size(); ++k) {
    if (!SqrtInformation(model.cov_a[k], &unused)) {
      return "measurement " + std::to_string(k) +
             ": covariance of camera a is not symmetric positive definite";
    }
    if (!SqrtInformation(model.cov_b[k], &unused)) {
      return "measurement " + std::to_string(k) +
             ": covariance of camera b is not symmetric positive definite";
    }
  }
  const auto check_joint = [&](const Eigen::MatrixXd& j, const char* cam) -> std::string {
    if (j.size() == 0) return "";
    if (j.rows() != 6 * model.size() || j.cols() != 6 * model.size()) {
      return std::string("joint covariance of camera ") + cam + " is " + std::to_string(j.rows()) +
             "x" + std::to_string(j.cols()) + ", expected " + std::to_string(6 * model.size()) +
             " square";
    }
    if (!j.allFinite() || Eigen::LLT<Eigen::MatrixXd>(j).info() != Eigen::Success) {
      return std::string("joint covariance of camera ") + cam +
             " is not symmetric positive definite";
    }
    return "";
  };
  std::string err = check_joint(model.joint.a, "a");
  return err.empty() ? check_joint(model.joint.b, "b") : err;
}

NuisanceProblem::NuisanceProblem(const NuisanceModel& model, const std::vector<int>& active,
                                 const NuisanceState& state, const EstimatorOptions& options,
                                 bool robust)
    : model_(model), active_(active), options_(options) {
  RIGCAL_CHECK_EQ(static_cast<int>(state.scalars.size()), model.num_scalars);
  arena_.resize(7 * state.unknowns.size() + state.scalars.size() + 7 * active_.size());
  double* next = arena_.data();
  for (const std::array<double, 7>& u : Pack(state.unknowns)) {
    std::copy(u.begin(), u.end(), next);
    unknowns_.push_back(next);
    next += 7;
  }
  for (double x : state.scalars) {
    *next = x;
    scalars_.push_back(next++);
  }
  for (int k : active_) {
    const std::array<double, 7> q = PackRigid3(state.nuisance[k]);
    std::copy(q.begin(), q.end(), next);
    nuisance_.push_back(next);
    next += 7;
  }
  if (robust && !model.correlated()) {
    if (options.robust_loss == RobustLoss::kHuber) {
      loss_ = std::make_unique<ceres::HuberLoss>(options.robust_loss_scale);
    } else if (options.robust_loss == RobustLoss::kCauchy) {
      loss_ = std::make_unique<ceres::CauchyLoss>(options.robust_loss_scale);
    }
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (double* u : unknowns_) problem_->AddParameterBlock(u, 7, &manifold_);
  for (double* x : scalars_) problem_->AddParameterBlock(x, 1);
  for (double* q : nuisance_) problem_->AddParameterBlock(q, 7, &manifold_);
  const int nu = model.num_unknowns + model.num_scalars;  // group blocks before the nuisance
  if (!model.correlated()) {
    for (size_t i = 0; i < active_.size(); ++i) {
      std::vector<double*> blocks;
      for (double* u : unknowns_) blocks.push_back(u);
      for (double* x : scalars_) blocks.push_back(x);
      blocks.push_back(nuisance_[i]);
      problem_->AddResidualBlock(WhitenedCost(model, active_[i]).release(), loss_.get(), blocks);
    }
    return;
  }
  std::vector<std::unique_ptr<ceres::CostFunction>> inner;
  std::vector<std::vector<int>> indices;
  std::vector<double*> blocks;
  for (double* u : unknowns_) blocks.push_back(u);
  for (double* x : scalars_) blocks.push_back(x);
  for (size_t i = 0; i < active_.size(); ++i) {
    inner.emplace_back(model.make_cost(active_[i], Matrix6d::Identity(), Matrix6d::Identity()));
    std::vector<int> idx;
    for (int u = 0; u < nu; ++u) idx.push_back(u);
    idx.push_back(nu + static_cast<int>(i));
    indices.push_back(idx);
    blocks.push_back(nuisance_[i]);
  }
  std::vector<int> sizes(blocks.size(), 7);
  for (int j = 0; j < model.num_scalars; ++j) sizes[model.num_unknowns + j] = 1;
  problem_->AddResidualBlock(new CorrelatedCostFunction(std::move(inner), std::move(indices), sizes,
                                                        JointWhitening(model, active_)),
                             nullptr, blocks);
}

ceres::Solver::Summary NuisanceProblem::Solve() {
  ceres::Solver::Options so;
  ConfigureSolver(options_, &so);
  if (model_.correlated()) {
    so.linear_solver_type = ceres::DENSE_QR;
  } else {
    so.linear_solver_type = ceres::DENSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    // Nuisances eliminated first; each unknown in a group of its own, so that their order
    // is the code's, not their addresses' (which change with the heap's layout).
    for (double* q : nuisance_) ordering->AddElementToGroup(q, 0);
    int group = 1;
    for (double* u : unknowns_) ordering->AddElementToGroup(u, group++);
    for (double* x : scalars_) ordering->AddElementToGroup(x, group++);
    so.linear_solver_ordering = ordering;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem_.get(), &summary);
  return summary;
}

void NuisanceProblem::CopyTo(NuisanceState* state) const {
  state->unknowns.clear();
  for (const double* u : unknowns_) state->unknowns.push_back(UnpackRigid3(u));
  state->scalars.clear();
  for (const double* x : scalars_) state->scalars.push_back(*x);
  for (size_t i = 0; i < active_.size(); ++i) {
    state->nuisance[active_[i]] = UnpackRigid3(nuisance_[i]);
  }
}

namespace {

// Problems up to this many parameters take Eigen's sparse QR for their covariance.
constexpr int kEigenCovarianceMaxParameters = 4000;

ceres::Covariance::Options CovarianceOptions(const EstimatorOptions& options,
                                             int num_parameters) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  // Eigen's sparse QR up to kEigenCovarianceMaxParameters (a few hundred frames), so that
  // the bits do not move: SuiteSparseQR's last bits changed from one Calibrate call to the
  // next in one process (scale/scale_test, one thread against two, when other tests ran
  // beside it), its BLAS kernels following the heap's alignment. Above that, SuiteSparseQR:
  // Eigen's took 430 s and 1.4 GB on a 2,000-frame recording where SuiteSparseQR takes
  // seconds (README, "Limits").
  const bool small = num_parameters <= kEigenCovarianceMaxParameters;
  co.sparse_linear_algebra_library_type =
      small || !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
          ? ceres::EIGEN_SPARSE
          : ceres::SUITE_SPARSE;
  co.num_threads = options.num_threads;
  co.apply_loss_function = true;
  return co;
}

}  // namespace

bool NuisanceProblem::Covariance(std::vector<Matrix6d>* covs, std::string* message) {
  ceres::Covariance covariance(CovarianceOptions(options_, problem_->NumParameters()));
  std::vector<std::pair<const double*, const double*>> blocks;
  for (const double* u : unknowns_) blocks.emplace_back(u, u);
  if (!covariance.Compute(blocks, problem_.get())) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian)";
    return false;
  }
  covs->clear();
  for (const double* u : unknowns_) {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> c;
    if (!covariance.GetCovarianceBlockInTangentSpace(u, u, c.data())) {
      *message = "ceres::Covariance could not return a block";
      return false;
    }
    covs->push_back(0.5 * (c + c.transpose()));
  }
  return true;
}

bool NuisanceProblem::JointCovariance(Eigen::MatrixXd* cov, std::string* message) {
  // Blocks [X; Y; scalars] with their tangent offsets and sizes.
  std::vector<const double*> ptrs;
  std::vector<int> offset, size;
  int dim = 0;
  for (const double* u : unknowns_) {
    ptrs.push_back(u);
    offset.push_back(dim);
    size.push_back(6);
    dim += 6;
  }
  for (const double* x : scalars_) {
    ptrs.push_back(x);
    offset.push_back(dim);
    size.push_back(1);
    dim += 1;
  }
  std::vector<std::pair<const double*, const double*>> blocks;
  for (size_t i = 0; i < ptrs.size(); ++i) {
    for (size_t j = i; j < ptrs.size(); ++j) blocks.emplace_back(ptrs[i], ptrs[j]);
  }
  ceres::Covariance covariance(CovarianceOptions(options_, problem_->NumParameters()));
  if (!covariance.Compute(blocks, problem_.get())) {
    *message = "ceres::Covariance failed (rank-deficient Jacobian)";
    return false;
  }
  cov->resize(dim, dim);
  for (size_t i = 0; i < ptrs.size(); ++i) {
    for (size_t j = i; j < ptrs.size(); ++j) {
      RowMajorMatrix c(size[i], size[j]);
      if (!covariance.GetCovarianceBlockInTangentSpace(ptrs[i], ptrs[j], c.data())) {
        *message = "ceres::Covariance could not return a block";
        return false;
      }
      cov->block(offset[i], offset[j], size[i], size[j]) = c;
      cov->block(offset[j], offset[i], size[j], size[i]) = c.transpose();
    }
  }
  *cov = 0.5 * (*cov + cov->transpose());
  return true;
}

Eigen::MatrixXd MarginalFisherInformation(const NuisanceModel& model,
                                          const std::vector<int>& active,
                                          const NuisanceState& state) {
  const int nu = model.num_unknowns;
  const int ns = model.num_scalars;
  const int du = model.tangent_size();
  const auto unknowns = Pack(state.unknowns);
  RIGCAL_CHECK_EQ(static_cast<int>(state.scalars.size()), ns);
  const int n = static_cast<int>(active.size());
  // Per measurement: tangent Jacobians [J_u (12 x du), J_n (12 x 6)].
  std::vector<Eigen::MatrixXd> ju(n);
  std::vector<Eigen::Matrix<double, 12, 6>> jn(n);
  for (int i = 0; i < n; ++i) {
    const int k = active[i];
    const auto nuisance = PackRigid3(state.nuisance[k]);
    const std::vector<const double*> params = CostParams(unknowns, state.scalars, nuisance);
    std::unique_ptr<ceres::CostFunction> cost =
        model.correlated() ? std::unique_ptr<ceres::CostFunction>(
                                 model.make_cost(k, Matrix6d::Identity(), Matrix6d::Identity()))
                           : WhitenedCost(model, k);
    Eigen::Matrix<double, 12, 1> r;
    std::vector<Eigen::MatrixXd> jac;
    EvaluateTangent(*cost, params, &r, &jac);
    ju[i].resize(12, du);
    for (int u = 0; u < nu; ++u) ju[i].middleCols<6>(6 * u) = jac[u];
    for (int j = 0; j < ns; ++j) ju[i].col(6 * nu + j) = jac[nu + j];
    jn[i] = jac[nu + ns];
  }
  if (!model.correlated()) {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(du, du);
    for (int i = 0; i < n; ++i) {
      const Matrix6d hnn = jn[i].transpose() * jn[i];
      const Eigen::MatrixXd hnu = jn[i].transpose() * ju[i];
      h += ju[i].transpose() * ju[i] - hnu.transpose() * hnn.ldlt().solve(hnu);
    }
    return 0.5 * (h + h.transpose());
  }
  // Correlated: dense whitened Jacobian W [J_raw], then the Schur complement.
  Eigen::MatrixXd jraw = Eigen::MatrixXd::Zero(12 * n, du + 6 * n);
  for (int i = 0; i < n; ++i) {
    jraw.block(12 * i, 0, 12, du) = ju[i];
    jraw.block(12 * i, du + 6 * i, 12, 6) = jn[i];
  }
  const Eigen::MatrixXd j = JointWhitening(model, active).triangularView<Eigen::Lower>() * jraw;
  const Eigen::MatrixXd h = j.transpose() * j;
  const Eigen::MatrixXd hnu = h.bottomLeftCorner(6 * n, du);
  const Eigen::MatrixXd m = h.topLeftCorner(du, du) -
                            hnu.transpose() * h.bottomRightCorner(6 * n, 6 * n).ldlt().solve(hnu);
  return 0.5 * (m + m.transpose());
}

void RefineNuisance(const NuisanceModel& model, int k, const std::vector<Rigid3>& unknowns,
                    Rigid3* nuisance, const std::vector<double>& scalars) {
  auto u = Pack(unknowns);
  std::vector<double> sc = scalars;
  RIGCAL_CHECK_EQ(static_cast<int>(sc.size()), model.num_scalars);
  auto p = PackRigid3(*nuisance);
  Se3LeftManifold manifold;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::vector<double*> blocks;
  for (auto& x : u) {
    problem.AddParameterBlock(x.data(), 7, &manifold);
    problem.SetParameterBlockConstant(x.data());
    blocks.push_back(x.data());
  }
  for (double& x : sc) {
    problem.AddParameterBlock(&x, 1);
    problem.SetParameterBlockConstant(&x);
    blocks.push_back(&x);
  }
  problem.AddParameterBlock(p.data(), 7, &manifold);
  blocks.push_back(p.data());
  problem.AddResidualBlock(WhitenedCost(model, k).release(), nullptr, blocks);
  ceres::Solver::Options so;
  ConfigureSolver(EstimatorOptions(), &so);
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  *nuisance = UnpackRigid3(p.data());
}

double MeasurementChi2(const NuisanceModel& model, int k, const NuisanceState& state) {
  const auto unknowns = Pack(state.unknowns);
  const auto nuisance = PackRigid3(state.nuisance[k]);
  Eigen::Matrix<double, 12, 1> r;
  EvaluateTangent(*WhitenedCost(model, k), CostParams(unknowns, state.scalars, nuisance), &r,
                  nullptr);
  return r.squaredNorm();
}

double TotalChi2(const NuisanceModel& model, const std::vector<int>& active,
                 const NuisanceState& state) {
  if (!model.correlated()) {
    double sum = 0.0;
    for (int k : active) sum += MeasurementChi2(model, k, state);
    return sum;
  }
  const auto unknowns = Pack(state.unknowns);
  const int n = static_cast<int>(active.size());
  Eigen::VectorXd e(12 * n);
  for (int i = 0; i < n; ++i) {
    const auto nuisance = PackRigid3(state.nuisance[active[i]]);
    std::unique_ptr<ceres::CostFunction> cost(
        model.make_cost(active[i], Matrix6d::Identity(), Matrix6d::Identity()));
    Eigen::Matrix<double, 12, 1> r;
    EvaluateTangent(*cost, CostParams(unknowns, state.scalars, nuisance), &r, nullptr);
    e.segment<12>(12 * i) = r;
  }
  return (JointWhitening(model, active).triangularView<Eigen::Lower>() * e).squaredNorm();
}

double Chi2UpperTail(double x, int dof) {
  RIGCAL_CHECK_GT(dof, 0);
  if (!(x > 0.0)) return 1.0;
  if (!std::isfinite(x)) return 0.0;
  return RegularizedGammaQ(0.5 * dof, 0.5 * x);
}

}  // namespace rigcal::internal
