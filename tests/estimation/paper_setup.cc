#include "paper_setup.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"

namespace rigcal::testing {

Eigen::Vector3d RandomUnitVector(Random& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.normalized();
}

Matrix6d PaperCovariance(const PaperSetup& setup) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(setup.sigma_rot * setup.sigma_rot),
      Eigen::Vector3d::Constant(setup.sigma_trans * setup.sigma_trans);
  return d.asDiagonal();
}

Rigid3 PerturbLeft(const Rigid3& T, const Matrix6d& cov, Random& rng) {
  Vector6d z;
  for (int i = 0; i < 6; ++i) z(i) = rng.Normal();
  const Matrix6d l = cov.llt().matrixL();
  return ExpSE3(l * z) * T;
}

PaperTruth MakePaperTruth(const PaperSetup& setup, Random& rng) {
  PaperTruth truth;
  truth.T_a_b = Rigid3(ExpSO3(rng.Uniform(0.0, M_PI) * RandomUnitVector(rng)),
                       setup.xi_norm * RandomUnitVector(rng));
  truth.T_w_v = Rigid3(ExpSO3(rng.Uniform(0.0, M_PI) * RandomUnitVector(rng)),
                       setup.eta_norm * RandomUnitVector(rng));
  const Eigen::Vector3d xi_dir = truth.T_a_b.translation.normalized();
  for (int i = 0; i < setup.count; ++i) {
    Eigen::Vector3d axis = RandomUnitVector(rng);
    if (setup.perpendicular_axes) axis = (axis - axis.dot(xi_dir) * xi_dir).normalized();
    truth.camera_a.push_back(
        Rigid3(ExpSO3(setup.theta * axis), setup.t_norm * RandomUnitVector(rng)));
  }
  return truth;
}

namespace {

PoseWithCovariance Measure(const Rigid3& T, const Matrix6d& cov, Random* noise) {
  return {noise != nullptr ? PerturbLeft(T, cov, *noise) : T, cov};
}

}  // namespace

std::vector<PosePair> MakeModelAPairs(const PaperTruth& truth, const PaperSetup& setup,
                                      Random* noise) {
  const Matrix6d cov = PaperCovariance(setup);
  std::vector<PosePair> pairs;
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& w_a = truth.camera_a[i];
    pairs.push_back(
        {Measure(w_a, cov, noise), Measure(w_a * truth.T_a_b, cov, noise), static_cast<int>(i)});
  }
  return pairs;
}

std::vector<PosePair> MakeModelBPairs(const PaperTruth& truth, const PaperSetup& setup,
                                      Random* noise) {
  const Matrix6d cov = PaperCovariance(setup);
  std::vector<PosePair> pairs;
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& w_a = truth.camera_a[i];
    pairs.push_back({Measure(w_a, cov, noise),
                     Measure(truth.T_w_v.Inverse() * w_a * truth.T_a_b, cov, noise),
                     static_cast<int>(i)});
  }
  return pairs;
}

std::vector<MotionPair> MakeModelCMotions(const PaperTruth& truth, const PaperSetup& setup,
                                          Random* noise) {
  const Matrix6d cov = PaperCovariance(setup);
  std::vector<MotionPair> motions;
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& m_a = truth.camera_a[i];
    motions.push_back({Measure(m_a, cov, noise),
                       Measure(truth.T_a_b.Inverse() * m_a * truth.T_a_b, cov, noise), 0,
                       static_cast<int>(i) + 1});
  }
  return motions;
}

void MonteCarloStats::Add(const Rigid3& estimate, const Matrix6d& cov, const Rigid3& truth,
                          const Matrix6d& crb) {
  ++trials;
  const double dxi = estimate.translation.norm() - truth.translation.norm();
  sum_sq_xi_error += dxi * dxi;
  const double s = SigmaTranslationNorm(truth, crb);
  sum_crb_xi += s * s;
  const Vector6d e = LogSE3(estimate * truth.Inverse());
  sum_sq_error6 += e.squaredNorm();
  sum_crb_trace += crb.trace();
  sum_nees += e.dot(cov.ldlt().solve(e));
  sum_nees_crb += e.dot(crb.ldlt().solve(e));
}

double MonteCarloStats::RmseXi() const { return std::sqrt(sum_sq_xi_error / trials); }
double MonteCarloStats::SqrtCrbXi() const { return std::sqrt(sum_crb_xi / trials); }
double MonteCarloStats::Ratio6() const { return std::sqrt(sum_sq_error6 / sum_crb_trace); }

}  // namespace rigcal::testing
