#include "rigcal/estimation/model_ax_xb_scaled.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "rigcal/estimation/cost_functions/ax_xb_scaled_residual.h"
#include "rigcal/estimation/solvers/solve_ax_xb_scaled.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/util/error.h"
#include "run_estimator.h"

namespace rigcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Camera b's translations count as noise when z's chi2(3K) upper tail is above this.
constexpr double kTranslationSignificance = 1e-3;
constexpr const char* kScaleName = "the scale of camera b's odometry";

// S^-1(M) = (R, t / s): a metric motion in VO units.
Rigid3 Unscale(const Rigid3& m, double scale) {
  return Rigid3(m.rotation, Eigen::Vector3d(m.translation / scale));
}

internal::NuisanceModel MakeModel(const std::vector<Rigid3>& m_a, const std::vector<Rigid3>& m_b,
                                  const std::vector<MotionPair>& motions,
                                  const MotionJointCovariance& joint) {
  internal::NuisanceModel model;
  model.num_unknowns = 1;
  model.num_scalars = 1;  // u = ln s
  std::vector<PoseWithCovariance> a, b;
  for (const MotionPair& m : motions) {
    a.push_back(m.a);
    b.push_back(m.b);
  }
  internal::FillCovariances(a, b, joint, &model);
  model.make_cost = [m_a, m_b](int k, const Matrix6d& la, const Matrix6d& lb) {
    return AxXbScaledResidual::Create(m_a[k], m_b[k], la, lb);
  };
  return model;
}

// Whether camera b's measured translations stand out of their noise:
// z = sum_k t_k^T C_k^-1 t_k against chi2(3K), C_k = TranslationCovariance.
struct TranslationTest {
  double z = 0.0;
  int dof = 0;
  double p = 1.0;              // upper-tail probability of z under "no translation"
  double largest_sigma = 0.0;  // largest sqrt(t_k^T C_k^-1 t_k)
  bool significant() const { return p <= kTranslationSignificance; }
};

TranslationTest TestTranslations(const std::vector<Rigid3>& m_b, const std::vector<Matrix6d>& cov_b,
                                 const std::vector<int>& active) {
  TranslationTest test;
  for (int k : active) {
    const Eigen::Matrix3d c = TranslationCovariance(m_b[k], cov_b[k]);
    const double w = m_b[k].translation.dot(c.ldlt().solve(m_b[k].translation));
    test.z += w;
    test.largest_sigma = std::max(test.largest_sigma, std::sqrt(std::max(w, 0.0)));
  }
  test.dof = 3 * static_cast<int>(active.size());
  if (test.dof > 0) test.p = internal::Chi2UpperTail(test.z, test.dof);
  return test;
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b, c);
  return buf;
}

// Camera b's covariances in metres (D Sigma_b D, D = diag(I3, s I3)): what the normalisation
// of the Fisher information compares with.
internal::NuisanceModel MetricModel(const internal::NuisanceModel& model, double s) {
  internal::NuisanceModel metric;
  metric.num_unknowns = model.num_unknowns;
  metric.num_scalars = model.num_scalars;
  Matrix6d d = Matrix6d::Identity();
  d.bottomRightCorner<3, 3>() *= s;
  metric.cov_a = model.cov_a;
  for (const Matrix6d& c : model.cov_b) metric.cov_b.push_back(d * c * d);
  return metric;
}

// The scale as Diagnose's scalar unknown: its length l_a and the sentences of the report.
internal::ScalarUnknown ScaleUnknown(const std::vector<Rigid3>& m_a, const std::vector<Rigid3>& m_b,
                                     const std::vector<int>& active, double s,
                                     const TranslationTest& test) {
  double sum_sq = 0.0, sum_sq_a = 0.0, sum_sq_b = 0.0;
  for (int k : active) {
    const double la = m_a[k].translation.norm(), lb = s * m_b[k].translation.norm();
    sum_sq += std::max(la, lb) * std::max(la, lb);
    sum_sq_a += la * la;
    sum_sq_b += lb * lb;
  }
  const double n = std::max<double>(active.size(), 1.0);
  internal::ScalarUnknown scale;
  scale.name = kScaleName;
  scale.length = std::max(std::sqrt(sum_sq / n), 1e-300);
  scale.reason =
      test.significant()
          ? Format(
                ": its motions translate little compared with camera a's (RMS %.3g m "
                "scaled vs %.3g m)",
                std::sqrt(sum_sq_b / n), std::sqrt(sum_sq_a / n))
          : Format(": its motions contain no translation above their noise (largest %.1f sigma)",
                   test.largest_sigma);
  scale.reason +=
      "; move the rig so that camera b translates, not only rotates about its own "
      "centre";
  scale.advice =
      "Move the rig so that camera b translates between frames, not only rotates about its own "
      "centre: the scale of its odometry comes from its translations alone.";
  return scale;
}

// The observability diagnosis of model_ax_xb_scaled.h at the final state.
ObservabilityDiagnosis DiagnoseScaled(
    const internal::NuisanceModel& model, const std::vector<Rigid3>& m_a,
    const std::vector<Rigid3>& m_b, const EstimatorOptions& options, const Eigen::MatrixXd& fisher,
    const internal::NuisanceState& state, const std::vector<int>& active) {
  const double s = std::exp(state.scalars[0]);
  const TranslationTest test = TestTranslations(m_b, model.cov_b, active);
  const internal::ScalarUnknown scale = ScaleUnknown(m_a, m_b, active, s, test);
  std::vector<Rigid3> used_a;
  for (int k : active) used_a.push_back(m_a[k]);
  ObservabilityDiagnosis diagnosis = internal::Diagnose(
      internal::ModelKind::kC, fisher, MetricModel(model, s), active,
      internal::DataRotations(internal::ModelKind::kC, used_a), options, {scale});
  if (test.significant()) return diagnosis;
  const std::string flagged = std::string("unobservable: ") + kScaleName;
  for (const std::string& line : diagnosis.directions) {
    if (line.rfind(flagged, 0) == 0) return diagnosis;
  }
  // Not flagged by the eigenvalues, but the translations are noise: the scale is not known.
  ++diagnosis.num_unobservable;
  diagnosis.directions.push_back(
      flagged + scale.reason +
      Format(" (chi2 of camera b's translations %.1f for %.0f degrees of freedom)", test.z,
             test.dof));
  if (diagnosis.advice.find(scale.advice) == std::string::npos) {
    diagnosis.advice += (diagnosis.advice.empty() ? "" : " ") + scale.advice;
  }
  return diagnosis;
}

// For a closed-form scale <= 0: empty if camera b's translations are noise (the scale is free),
// else the kFailed message (they contradict camera a's motions).
std::string ContradictionMessage(const std::vector<Rigid3>& m_b,
                                 const internal::NuisanceModel& model, double closed_form_scale) {
  std::vector<int> all(m_b.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  const TranslationTest test = TestTranslations(m_b, model.cov_b, all);
  if (!test.significant()) return "";
  return Format(
      "Model C with scale: the closed-form scale is %.3g <= 0 although camera b's translations "
      "are significant (chi2 %.1f for %.0f degrees of freedom): its odometry contradicts camera "
      "a's motions (inverted motions or wrong pairing?)",
      closed_form_scale, test.z, test.dof);
}

// [omega; v; ln s] -> [omega; v; s] for a 7x7 covariance.
Matrix7d ToScaleCovariance(const Eigen::MatrixXd& cov_log, double scale) {
  Eigen::Matrix<double, 7, 1> j = Eigen::Matrix<double, 7, 1>::Ones();
  j(6) = scale;
  return j.asDiagonal() * Matrix7d(cov_log) * j.asDiagonal();
}

}  // namespace

ScaledEstimationResult EstimateModelCWithScale(const std::vector<MotionPair>& motions,
                                               const EstimatorOptions& options,
                                               const MotionJointCovariance& joint) {
  options.Check();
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
  setup.diagnose = [&](const Eigen::MatrixXd& fisher, const internal::NuisanceState& state,
                       const std::vector<int>& active) {
    return DiagnoseScaled(setup.model, m_a, m_b, options, fisher, state, active);
  };

  ScaledEstimationResult out;
  std::vector<Rigid3> x;
  std::vector<double> s;
  const bool solved = !motions.empty() && SolveAxXbScaled(m_a, m_b, &x, &s) > 0;
  internal::NuisanceState state;
  state.nuisance = m_a;
  if (solved) {
    out.scale_closed_form = s[0];
    state.unknowns = {x[0]};
    state.scalars = {s[0] > 0.0 ? std::log(s[0]) : 0.0};
  }
  // A closed-form scale <= 0: camera b's translations are noise (the scale is free: start
  // from s = 1 and let the diagnosis say so) or contradict camera a's motions (fail). Invalid
  // covariances and too few motions are left to RunEstimator.
  if (solved && !(s[0] > 0.0) && motions.size() >= 2 &&
      internal::ValidateCovariances(setup.model).empty()) {
    const std::string failure = ContradictionMessage(m_b, setup.model, s[0]);
    if (!failure.empty()) {
      out.result.status = EstimationStatus::kFailed;
      out.result.T_a_b_closed_form = x[0];
      out.result.message = failure;
      return out;
    }
  }
  internal::RunDetails details;
  out.result = internal::RunEstimator(setup, state, solved, options, &details);
  std::string& message = out.result.message;
  if (message.rfind("Model C:", 0) == 0) message.replace(0, 8, "Model C with scale:");
  if (out.result.status == EstimationStatus::kFailed || details.state.scalars.empty()) return out;
  out.scale = std::exp(details.state.scalars[0]);
  if (out.result.status == EstimationStatus::kOk && details.cov.allFinite()) {
    out.cov_with_scale = ToScaleCovariance(details.cov, out.scale);
    out.sigma_scale = std::sqrt(out.cov_with_scale(6, 6));
    message += Format("; s = %.6g +- %.3g m per VO unit", out.scale, out.sigma_scale);
  }
  return out;
}

Matrix7d CramerRaoBoundModelCWithScale(const Rigid3& T_a_b, double scale,
                                       const std::vector<MotionPair>& motions,
                                       const MotionJointCovariance& joint) {
  RIGCAL_CHECK(scale > 0.0 && std::isfinite(scale)) << "scale " << scale << " must be > 0";
  std::vector<Rigid3> m_a, m_b;
  for (const MotionPair& m : motions) {
    m_a.push_back(m.a.pose);
    m_b.push_back(Unscale(T_a_b.Inverse() * m.a.pose * T_a_b, scale));
  }
  internal::NuisanceState truth;
  truth.unknowns = {T_a_b};
  truth.scalars = {std::log(scale)};
  truth.nuisance = m_a;
  const Eigen::MatrixXd crb = internal::CramerRaoBound(MakeModel(m_a, m_b, motions, joint), truth);
  if (!crb.allFinite()) return Matrix7d::Constant(kInf);
  return ToScaleCovariance(crb, scale);
}

}  // namespace rigcal
