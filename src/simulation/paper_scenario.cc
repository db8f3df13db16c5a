#include "rigcal/simulation/paper_scenario.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"

namespace rigcal {

const char* RotationAxesName(RotationAxes axes) {
  return axes == RotationAxes::kPerpendicular ? "perpendicular" : "random";
}

void PaperScenario::Check() const {
  RIGCAL_CHECK(theta >= 0.0 && theta <= M_PI) << "theta = " << theta << " must be in [0, pi]";
  RIGCAL_CHECK(count >= 3) << "count = " << count << " must be >= 3";
  RIGCAL_CHECK(t_norm >= 0.0 && std::isfinite(t_norm)) << "t_norm = " << t_norm << " must be >= 0";
  RIGCAL_CHECK(xi_norm > 0.0 && std::isfinite(xi_norm))
      << "xi_norm = " << xi_norm << " must be > 0";
  RIGCAL_CHECK(eta_norm >= 0.0 && std::isfinite(eta_norm))
      << "eta_norm = " << eta_norm << " must be >= 0";
  RIGCAL_CHECK(sigma_rot > 0.0 && std::isfinite(sigma_rot))
      << "sigma_rot = " << sigma_rot << " must be > 0";
  RIGCAL_CHECK(sigma_trans > 0.0 && std::isfinite(sigma_trans))
      << "sigma_trans = " << sigma_trans << " must be > 0";
}

Eigen::Vector3d RandomUnitVector(Random& rng) {
  Eigen::Vector3d v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.normalized();
}

Matrix6d PaperCovariance(const PaperScenario& scenario) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(scenario.sigma_rot * scenario.sigma_rot),
      Eigen::Vector3d::Constant(scenario.sigma_trans * scenario.sigma_trans);
  return d.asDiagonal();
}

Rigid3 PerturbLeft(const Rigid3& T, const Matrix6d& cov, Random& rng) {
  Vector6d z;
  for (int i = 0; i < 6; ++i) z(i) = rng.Normal();
  const Matrix6d l = cov.llt().matrixL();
  return ExpSE3(l * z) * T;
}

PaperTruth MakePaperTruth(const PaperScenario& scenario, Random& rng) {
  PaperTruth truth;
  MakePaperTruth(scenario, rng, &truth);
  return truth;
}

void MakePaperTruth(const PaperScenario& scenario, Random& rng, PaperTruth* out) {
  PaperTruth& truth = *out;
  truth.T_a_b = Rigid3(ExpSO3(rng.Uniform(0.0, M_PI) * RandomUnitVector(rng)),
                       scenario.xi_norm * RandomUnitVector(rng));
  truth.T_w_v = Rigid3(ExpSO3(rng.Uniform(0.0, M_PI) * RandomUnitVector(rng)),
                       scenario.eta_norm * RandomUnitVector(rng));
  const Eigen::Vector3d xi_dir = truth.T_a_b.translation.normalized();
  truth.camera_a.clear();
  for (int i = 0; i < scenario.count; ++i) {
    Eigen::Vector3d axis = RandomUnitVector(rng);
    if (scenario.axes == RotationAxes::kPerpendicular) {
      axis = (axis - axis.dot(xi_dir) * xi_dir).normalized();
    }
    truth.camera_a.push_back(
        Rigid3(ExpSO3(scenario.theta * axis), scenario.t_norm * RandomUnitVector(rng)));
  }
}

namespace {

PoseWithCovariance Measure(const Rigid3& T, const Matrix6d& cov, Random* noise) {
  return {noise != nullptr ? PerturbLeft(T, cov, *noise) : T, cov};
}

}  // namespace

void MakeModelAPairs(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                     std::vector<PosePair>* out) {
  const Matrix6d cov = PaperCovariance(scenario);
  out->clear();
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& w_a = truth.camera_a[i];
    // Two statements: camera a's noise is drawn before camera b's.
    PoseWithCovariance a = Measure(w_a, cov, noise);
    PoseWithCovariance b = Measure(w_a * truth.T_a_b, cov, noise);
    out->push_back({a, b, static_cast<int>(i)});
  }
}

void MakeModelBPairs(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                     std::vector<PosePair>* out) {
  const Matrix6d cov = PaperCovariance(scenario);
  const Rigid3 v_w = truth.T_w_v.Inverse();
  out->clear();
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& w_a = truth.camera_a[i];
    PoseWithCovariance a = Measure(w_a, cov, noise);
    PoseWithCovariance b = Measure(v_w * w_a * truth.T_a_b, cov, noise);
    out->push_back({a, b, static_cast<int>(i)});
  }
}

void MakeModelCMotions(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                       std::vector<MotionPair>* out) {
  const Matrix6d cov = PaperCovariance(scenario);
  const Rigid3 b_a = truth.T_a_b.Inverse();
  out->clear();
  for (size_t i = 0; i < truth.camera_a.size(); ++i) {
    const Rigid3& m_a = truth.camera_a[i];
    PoseWithCovariance a = Measure(m_a, cov, noise);
    PoseWithCovariance b = Measure(b_a * m_a * truth.T_a_b, cov, noise);
    out->push_back({a, b, 0, static_cast<int>(i) + 1});
  }
}

std::vector<PosePair> MakeModelAPairs(const PaperTruth& truth, const PaperScenario& scenario,
                                      Random* noise) {
  std::vector<PosePair> out;
  MakeModelAPairs(truth, scenario, noise, &out);
  return out;
}

std::vector<PosePair> MakeModelBPairs(const PaperTruth& truth, const PaperScenario& scenario,
                                      Random* noise) {
  std::vector<PosePair> out;
  MakeModelBPairs(truth, scenario, noise, &out);
  return out;
}

std::vector<MotionPair> MakeModelCMotions(const PaperTruth& truth, const PaperScenario& scenario,
                                          Random* noise) {
  std::vector<MotionPair> out;
  MakeModelCMotions(truth, scenario, noise, &out);
  return out;
}

}  // namespace rigcal
