#include "rigcal/simulation/fast_ml.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "rigcal/estimation/solvers/solve_ax_b.h"
#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"
#include "rigcal/estimation/solvers/solve_ax_yb_shah.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Tangent blocks over the unknowns: DU = 6 (X) or 12 (X, Y), fixed at compile time so that
// Eigen uses its small fixed-size kernels.
template <int DU>
using MatrixU = Eigen::Matrix<double, DU, DU>;
template <int DU>
using Matrix6U = Eigen::Matrix<double, 6, DU>;
template <int DU>
using VectorU = Eigen::Matrix<double, DU, 1>;

struct State {
  Rigid3 x, y;
  std::vector<Rigid3> p;
};

// Per-measurement Schur blocks of the Gauss-Newton system J^T J d = -J^T r.
template <int DU>
struct Block {
  Matrix6d hpp;
  Matrix6U<DU> hpu;
  Vector6d gp;
};

template <int DU>
struct Linearization {
  double cost = 0.0;
  MatrixU<DU> huu;
  VectorU<DU> gu;
  std::vector<Block<DU>, Eigen::aligned_allocator<Block<DU>>> blocks;
};

struct Whitening {
  std::vector<Matrix6d, Eigen::aligned_allocator<Matrix6d>> la, lb;  // sqrt informations
};

using Matrix6dVector = std::vector<Matrix6d, Eigen::aligned_allocator<Matrix6d>>;

// Inverse of a symmetric positive definite 6x6 matrix by Cholesky, written out so that the
// compiler unrolls it (Eigen's LDLT takes its general blocked path for matrix right-hand
// sides). Returns false if `a` is not positive definite.
bool InverseSpd6(const Matrix6d& a, Matrix6d* inv) {
  double l[6][6] = {};
  for (int j = 0; j < 6; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l[j][k] * l[j][k];
    if (!(d > 0.0)) return false;
    l[j][j] = std::sqrt(d);
    for (int i = j + 1; i < 6; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l[i][k] * l[j][k];
      l[i][j] = v / l[j][j];
    }
  }
  double m[6][6] = {};  // L^-1, lower triangular
  for (int j = 0; j < 6; ++j) {
    m[j][j] = 1.0 / l[j][j];
    for (int i = j + 1; i < 6; ++i) {
      double v = 0.0;
      for (int k = j; k < i; ++k) v -= l[i][k] * m[k][j];
      m[i][j] = v / l[i][i];
    }
  }
  for (int i = 0; i < 6; ++i) {  // (L^-1)^T L^-1
    for (int j = i; j < 6; ++j) {
      double v = 0.0;
      for (int k = j; k < 6; ++k) v += m[k][i] * m[k][j];
      (*inv)(i, j) = v;
      (*inv)(j, i) = v;
    }
  }
  return true;
}

Matrix6d SqrtInformationOrThrow(const Matrix6d& cov, int k, const char* cam) {
  const Eigen::LLT<Matrix6d> llt(0.5 * (cov + cov.transpose()));
  RIGCAL_CHECK(cov.allFinite() && llt.info() == Eigen::Success)
      << "measurement " << k << ": covariance of camera " << cam
      << " is not symmetric positive definite";
  Matrix6d l_inv = Matrix6d::Identity();
  llt.matrixL().solveInPlace(l_inv);
  return l_inv;
}

void MakeWhitening(const FastMlProblem& problem, Whitening* w) {
  RIGCAL_CHECK_EQ(problem.a.size(), problem.b.size());
  const size_t n = problem.a.size();
  w->la.resize(n);
  w->lb.resize(n);
  for (size_t k = 0; k < n; ++k) {
    // Measurements usually share one covariance: reuse its factor.
    if (k > 0 && problem.a[k].cov == problem.a[k - 1].cov) {
      w->la[k] = w->la[k - 1];
    } else {
      w->la[k] = SqrtInformationOrThrow(problem.a[k].cov, static_cast<int>(k), "a");
    }
    if (k > 0 && problem.b[k].cov == problem.b[k - 1].cov) {
      w->lb[k] = w->lb[k - 1];
    } else {
      w->lb[k] = SqrtInformationOrThrow(problem.b[k].cov, static_cast<int>(k), "b");
    }
  }
}

// Predicted measurement of camera b, and the Jacobians of its left perturbation eps
// (F <- ExpSE3(eps) F) with respect to the left perturbations of P_k and of the unknowns.
// DU = 12 is Model B; DU = 6 Model A or C.
template <int DU>
Rigid3 PredictB(MlModel model, const State& s, const Rigid3& p, const Rigid3& x_inv,
                const Rigid3& y_inv, const Matrix6d& ad_y_inv, const Matrix6d& ad_x_inv,
                Matrix6d* jp, Matrix6U<DU>* ju) {
  if constexpr (DU == 12) {  // F = Y^-1 P X
    const Rigid3 y_inv_p = y_inv * p;
    if (jp != nullptr) {
      *jp = ad_y_inv;
      ju->template leftCols<6>() = Adjoint(y_inv_p);
      ju->template rightCols<6>() = -ad_y_inv;
    }
    return y_inv_p * s.x;
  } else if (model == MlModel::kA) {  // F = P X
    if (jp != nullptr) {
      jp->setIdentity();
      *ju = Adjoint(p);
    }
    return p * s.x;
  } else {  // Model C: F = X^-1 P X
    if (jp != nullptr) {
      *jp = ad_x_inv;
      *ju = ad_x_inv * (Adjoint(p) - Matrix6d::Identity());
    }
    return x_inv * p * s.x;
  }
}

// Inverse right Jacobian J_r^-1(e) = J_l^-1(-e):  Log(Exp(e) Exp(d)) = e + J_r^-1(e) d + O(d^2).
Matrix6d RightJacobianInverseSE3(const Vector6d& e) { return LeftJacobianInverseSE3(-e); }

// Residuals, cost and (if `jacobians`) the Schur blocks at `s`. With `noise_free` the
// measurements are taken to equal the prediction (residuals zero): the Fisher information at
// the truth.
template <int DU>
void Linearize(const FastMlProblem& problem, const Whitening& w, const State& s, bool jacobians,
               bool noise_free, Linearization<DU>* out) {
  Linearization<DU>& lin = *out;
  lin.cost = 0.0;
  lin.huu.setZero();
  lin.gu.setZero();
  lin.blocks.resize(jacobians ? problem.a.size() : 0);
  const Rigid3 x_inv = s.x.Inverse(), y_inv = s.y.Inverse();
  const Matrix6d ad_x_inv = Adjoint(x_inv), ad_y_inv = Adjoint(y_inv);
  Matrix6d jp;
  Matrix6U<DU> ju;
  for (size_t k = 0; k < problem.a.size(); ++k) {
    const Rigid3& p = s.p[k];
    const Rigid3 f = PredictB<DU>(problem.model, s, p, x_inv, y_inv, ad_y_inv, ad_x_inv,
                                  jacobians ? &jp : nullptr, &ju);
    Vector6d ea = Vector6d::Zero(), eb = Vector6d::Zero();
    if (!noise_free) {
      ea = LogSE3(problem.a[k].pose * p.Inverse());
      eb = LogSE3(problem.b[k].pose * f.Inverse());
    }
    const Vector6d ra = w.la[k] * ea, rb = w.lb[k] * eb;
    lin.cost += ra.squaredNorm() + rb.squaredNorm();
    if (!jacobians) continue;
    const Matrix6d ja =
        noise_free ? Matrix6d(-w.la[k]) : Matrix6d(-w.la[k] * RightJacobianInverseSE3(ea));
    const Matrix6d mb =
        noise_free ? Matrix6d(-w.lb[k]) : Matrix6d(-w.lb[k] * RightJacobianInverseSE3(eb));
    // lazyProduct: coefficient-wise kernels for these small fixed sizes (not Eigen's GEMM).
    const Matrix6d jbp = mb.lazyProduct(jp);
    const Matrix6U<DU> jbu = mb.lazyProduct(ju);
    Block<DU>& b = lin.blocks[k];
    b.hpp.noalias() = ja.transpose().lazyProduct(ja) + jbp.transpose().lazyProduct(jbp);
    b.hpu.noalias() = jbp.transpose().lazyProduct(jbu);
    b.gp.noalias() = ja.transpose() * ra + jbp.transpose() * rb;
    lin.huu.noalias() += jbu.transpose().lazyProduct(jbu);
    lin.gu.noalias() += jbu.transpose() * rb;
  }
}

// Marginal (Schur) information of the unknowns, undamped.
template <int DU>
Eigen::MatrixXd SchurInformation(const Linearization<DU>& lin) {
  MatrixU<DU> s = lin.huu;
  Matrix6d inv;
  for (const Block<DU>& b : lin.blocks) {
    if (!InverseSpd6(b.hpp, &inv)) {
      return Eigen::MatrixXd::Constant(DU, DU, std::numeric_limits<double>::quiet_NaN());
    }
    s.noalias() -= b.hpu.transpose().lazyProduct(inv.lazyProduct(b.hpu));
  }
  return 0.5 * (s + s.transpose());
}

template <int DU>
struct Step {
  VectorU<DU> du;
  std::vector<Vector6d, Eigen::aligned_allocator<Vector6d>> dp;
  double predicted_decrease = 0.0;
  bool finite = false;
};

// Damped step: (H + lambda diag(H)) d = -g, nuisance eliminated. `solvers` is scratch space.
template <int DU>
void SolveStep(const Linearization<DU>& lin, double lambda, Matrix6dVector* inverses,
               Step<DU>* out) {
  Step<DU>& step = *out;
  step.finite = false;
  MatrixU<DU> s = lin.huu;
  s.diagonal() *= 1.0 + lambda;
  VectorU<DU> rhs = lin.gu;
  inverses->resize(lin.blocks.size());
  for (size_t k = 0; k < lin.blocks.size(); ++k) {
    const Block<DU>& b = lin.blocks[k];
    Matrix6d hpp = b.hpp;
    hpp.diagonal() *= 1.0 + lambda;
    if (!InverseSpd6(hpp, &(*inverses)[k])) return;
    const Matrix6U<DU> hinv_hpu = (*inverses)[k].lazyProduct(b.hpu);
    s.noalias() -= b.hpu.transpose().lazyProduct(hinv_hpu);
    rhs.noalias() -= hinv_hpu.transpose() * b.gp;
  }
  step.du = -Eigen::LDLT<MatrixU<DU>>(0.5 * (s + s.transpose())).solve(rhs);
  step.dp.resize(lin.blocks.size());
  // Predicted decrease of |r|^2 under the undamped quadratic model: -(2 g'd + d'Hd).
  double gd = lin.gu.dot(step.du);
  double dhd = step.du.dot(lin.huu * step.du);
  for (size_t k = 0; k < lin.blocks.size(); ++k) {
    const Block<DU>& b = lin.blocks[k];
    step.dp[k] = -(*inverses)[k] * (b.gp + b.hpu * step.du);
    gd += b.gp.dot(step.dp[k]);
    dhd += step.dp[k].dot(b.hpp * step.dp[k]) + 2.0 * step.dp[k].dot(b.hpu * step.du);
  }
  step.predicted_decrease = -(2.0 * gd + dhd);
  step.finite = step.du.allFinite() && std::isfinite(step.predicted_decrease);
}

template <int DU>
void Apply(const State& s, const Step<DU>& step, State* out) {
  out->x = ExpSE3(step.du.template head<6>()) * s.x;
  if constexpr (DU == 12) {
    out->y = ExpSE3(step.du.template tail<6>()) * s.y;
  } else {
    out->y = s.y;
  }
  out->p.resize(s.p.size());
  for (size_t k = 0; k < s.p.size(); ++k) out->p[k] = ExpSE3(step.dp[k]) * s.p[k];
}

// Buffers reused from solve to solve on one thread: a Monte Carlo solves thousands of
// problems of one size, and on some systems (VMs) the page faults of freshly allocated memory
// cost more than the arithmetic.
template <int DU>
struct Workspace {
  Whitening w;
  State state, candidate;
  Linearization<DU> lin, cand;
  Matrix6dVector inverses;
  Step<DU> step;
};

template <int DU>
Workspace<DU>& ThreadWorkspace() {
  thread_local Workspace<DU> workspace;
  return workspace;
}

// Inverse of a symmetric information matrix; +inf entries when it is not positive definite.
Eigen::MatrixXd InvertInformation(const Eigen::MatrixXd& info) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(info);
  const Eigen::VectorXd ev = eig.eigenvalues();
  if (!ev.allFinite() || ev(0) <= 1e-14 * std::max(ev(ev.size() - 1), 1e-300)) {
    return Eigen::MatrixXd::Constant(info.rows(), info.cols(), kInf);
  }
  return eig.eigenvectors() * ev.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

// S F S / n with S the RMS rotation and translation sigmas (ObservabilityDiagnosis).
Eigen::VectorXd NormalisedEigenvalues(const FastMlProblem& problem, const Eigen::MatrixXd& f) {
  double var_rot = 0.0, var_trans = 0.0;
  for (size_t k = 0; k < problem.a.size(); ++k) {
    var_rot += (problem.a[k].cov.topLeftCorner<3, 3>().trace() +
                problem.b[k].cov.topLeftCorner<3, 3>().trace()) /
               6.0;
    var_trans += (problem.a[k].cov.bottomRightCorner<3, 3>().trace() +
                  problem.b[k].cov.bottomRightCorner<3, 3>().trace()) /
                 6.0;
  }
  const double n = std::max<size_t>(problem.a.size(), 1);
  Eigen::VectorXd s(f.rows());
  for (int i = 0; i < f.rows(); ++i) s(i) = std::sqrt(((i % 6) < 3 ? var_rot : var_trans) / n);
  const Eigen::MatrixXd fn = s.asDiagonal() * f * s.asDiagonal() / n;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (fn + fn.transpose()),
                                                        Eigen::EigenvaluesOnly)
      .eigenvalues();
}

bool IsFinite(const Rigid3& t) {
  return t.rotation.coeffs().allFinite() && t.translation.allFinite();
}

}  // namespace

const char* MlModelName(MlModel model) {
  switch (model) {
    case MlModel::kA:
      return "A";
    case MlModel::kB:
      return "B";
    case MlModel::kC:
      return "C";
  }
  return "?";
}

void FastMlOptions::Check() const {
  RIGCAL_CHECK(max_iterations >= 1) << "max_iterations = " << max_iterations << " must be >= 1";
  RIGCAL_CHECK(function_tolerance > 0.0)
      << "function_tolerance = " << function_tolerance << " must be > 0";
  RIGCAL_CHECK(unobservable_eigenvalue >= 0.0 && weak_eigenvalue >= unobservable_eigenvalue)
      << "unobservable_eigenvalue = " << unobservable_eigenvalue
      << ", weak_eigenvalue = " << weak_eigenvalue << ": need 0 <= unobservable <= weak";
}

void MakeFastMlProblem(MlModel model, const std::vector<PosePair>& pairs, FastMlProblem* out) {
  RIGCAL_CHECK(model != MlModel::kC) << "Model C takes motions";
  out->model = model;
  out->a.clear();
  out->b.clear();
  for (const PosePair& pair : pairs) {
    out->a.push_back(pair.a);
    out->b.push_back(pair.b);
  }
}

void MakeFastMlProblem(const std::vector<MotionPair>& motions, FastMlProblem* out) {
  out->model = MlModel::kC;
  out->a.clear();
  out->b.clear();
  for (const MotionPair& m : motions) {
    out->a.push_back(m.a);
    out->b.push_back(m.b);
  }
}

FastMlProblem MakeFastMlProblem(MlModel model, const std::vector<PosePair>& pairs) {
  FastMlProblem p;
  MakeFastMlProblem(model, pairs, &p);
  return p;
}

FastMlProblem MakeFastMlProblem(const std::vector<MotionPair>& motions) {
  FastMlProblem p;
  MakeFastMlProblem(motions, &p);
  return p;
}

Matrix6d LeftJacobianInverseSE3(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>(), v = xi.tail<3>();
  const double phi = w.norm(), phi2 = phi * phi;
  // Barfoot's Q(v, w) (State Estimation for Robotics, Eq. 7.86), Taylor series near 0.
  double c1, c2, c3;
  if (phi < 1e-2) {
    c1 = 1.0 / 6.0 - phi2 / 120.0 + phi2 * phi2 / 5040.0;
    c2 = 1.0 / 24.0 - phi2 / 720.0 + phi2 * phi2 / 40320.0;
    c3 = 1.0 / 120.0 - phi2 / 2520.0;
  } else {
    const double s = std::sin(phi), c = std::cos(phi);
    c1 = (phi - s) / (phi2 * phi);
    c2 = (phi2 + 2.0 * c - 2.0) / (2.0 * phi2 * phi2);
    c3 = (2.0 * phi - 3.0 * s + phi * c) / (2.0 * phi2 * phi2 * phi);
  }
  const Eigen::Matrix3d W = Hat(w), V = Hat(v);
  const Eigen::Matrix3d WV = W * V, VW = V * W, WVW = WV * W, WW = W * W;
  const Eigen::Matrix3d q = 0.5 * V + c1 * (WV + VW + WVW) + c2 * (WW * V + VW * W - 3.0 * WVW) +
                            c3 * (WVW * W + W * WVW);
  const Eigen::Matrix3d j_inv = LeftJacobianInverseSO3(w);
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = j_inv;
  out.bottomRightCorner<3, 3>() = j_inv;
  out.bottomLeftCorner<3, 3>() = -j_inv * q * j_inv;
  return out;
}

namespace {

template <int DU>
FastMlResult SolveFastMlImpl(const FastMlProblem& problem, const Rigid3& x0, const Rigid3& y0,
                             const FastMlOptions& options) {
  Workspace<DU>& ws = ThreadWorkspace<DU>();
  MakeWhitening(problem, &ws.w);
  State& state = ws.state;
  state.x = x0;
  state.y = y0;
  state.p.resize(problem.a.size());
  for (size_t k = 0; k < problem.a.size(); ++k) state.p[k] = problem.a[k].pose;
  FastMlResult result;
  Linearize(problem, ws.w, state, true, false, &ws.lin);
  result.initial_cost = ws.lin.cost;
  double lambda = 1e-10;
  int evaluations = 1;
  while (evaluations <= options.max_iterations) {
    SolveStep(ws.lin, lambda, &ws.inverses, &ws.step);
    if (!ws.step.finite) {
      lambda *= 10.0;
      if (lambda > 1e12) break;
      continue;
    }
    if (ws.step.predicted_decrease <= options.function_tolerance * std::max(ws.lin.cost, 1e-300)) {
      result.converged = true;
      break;
    }
    Apply(state, ws.step, &ws.candidate);
    Linearize(problem, ws.w, ws.candidate, true, false, &ws.cand);
    ++evaluations;
    if (std::isfinite(ws.cand.cost) && ws.cand.cost < ws.lin.cost) {
      std::swap(state, ws.candidate);
      std::swap(ws.lin, ws.cand);
      lambda = std::max(lambda * 0.1, 1e-12);
    } else {
      lambda *= 10.0;
      if (lambda > 1e12) {  // no decrease in any direction: a (numerical) minimum
        result.converged = true;
        break;
      }
    }
  }
  result.iterations = evaluations;
  result.final_cost = ws.lin.cost;
  result.T_a_b = state.x;
  result.T_w_v = state.y;
  if (!IsFinite(state.x) || !IsFinite(state.y)) result.converged = false;
  const Eigen::MatrixXd f = SchurInformation(ws.lin);
  result.cov = InvertInformation(f);
  result.normalised_eigenvalues = NormalisedEigenvalues(problem, f);
  const double min_ev =
      result.normalised_eigenvalues.allFinite() ? result.normalised_eigenvalues(0) : -kInf;
  result.unobservable = !(min_ev >= options.unobservable_eigenvalue);
  result.weak = !(min_ev >= options.weak_eigenvalue);
  return result;
}

template <int DU>
Eigen::MatrixXd CramerRaoBoundImpl(const FastMlProblem& problem, const Rigid3& T_a_b,
                                   const Rigid3& T_w_v) {
  Workspace<DU>& ws = ThreadWorkspace<DU>();
  MakeWhitening(problem, &ws.w);
  State& truth = ws.state;
  truth.x = T_a_b;
  truth.y = T_w_v;
  truth.p.resize(problem.a.size());
  for (size_t k = 0; k < problem.a.size(); ++k) truth.p[k] = problem.a[k].pose;
  Linearize(problem, ws.w, truth, true, /*noise_free=*/true, &ws.lin);
  return InvertInformation(SchurInformation(ws.lin));
}

}  // namespace

FastMlResult SolveFastMl(const FastMlProblem& problem, const Rigid3& x0, const Rigid3& y0,
                         const FastMlOptions& options) {
  options.Check();
  return problem.model == MlModel::kB ? SolveFastMlImpl<12>(problem, x0, y0, options)
                                      : SolveFastMlImpl<6>(problem, x0, y0, options);
}

bool FastMlClosedForm(const FastMlProblem& problem, Rigid3* x0, Rigid3* y0) {
  std::vector<Rigid3> a, b, x, y;
  for (const auto& m : problem.a) a.push_back(m.pose);
  for (const auto& m : problem.b) b.push_back(m.pose);
  *y0 = Rigid3();
  switch (problem.model) {
    case MlModel::kA:
      if (a.empty() || SolveAxB(a, b, &x) == 0) return false;
      break;
    case MlModel::kB:
      if (a.size() < 2 || SolveAxYbShah(a, b, &x, &y) == 0) return false;
      *y0 = y[0];
      break;
    case MlModel::kC:
      if (a.size() < 2 || SolveAxXbParkMartin(a, b, &x) == 0) return false;
      break;
  }
  *x0 = x[0];
  return IsFinite(*x0) && IsFinite(*y0);
}

Matrix6d FastCramerRaoBound(const FastMlProblem& problem, const Rigid3& T_a_b, const Rigid3& T_w_v,
                            Eigen::MatrixXd* crb_full) {
  const Eigen::MatrixXd crb = problem.model == MlModel::kB
                                  ? CramerRaoBoundImpl<12>(problem, T_a_b, T_w_v)
                                  : CramerRaoBoundImpl<6>(problem, T_a_b, T_w_v);
  if (crb_full != nullptr) *crb_full = crb;
  return crb.topLeftCorner<6, 6>();
}

}  // namespace rigcal
