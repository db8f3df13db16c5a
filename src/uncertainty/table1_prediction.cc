#include "rigcal/uncertainty/table1_prediction.h"

#include <cmath>
#include <limits>

#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Eq. 21's two-term form for a difference d = t_a - t_b' of two measured
// vectors (|t_b'| has the variance of |t_b|): variance of |d|.
double VarianceOfDifferenceNorm(const Eigen::Vector3d& t_a, const Eigen::Vector3d& t_b,
                                double var_ta, double var_tb, double d_norm) {
  const double cos_phi = std::cos(Angle(t_a, t_b));
  const double ka = (t_a.norm() - t_b.norm() * cos_phi) / d_norm;
  const double kb = (t_b.norm() - t_a.norm() * cos_phi) / d_norm;
  return ka * ka * var_ta + kb * kb * var_tb;
}

// Combines the per-measurement variances as the mean variance over the N
// measurements with a finite prediction, divided by N: the variance of the
// mean of N equally good measurements. (Summing information instead, 1/S =
// sum 1/S_i, lets the poses where a formula is near zero dominate: Eq. 21
// vanishes for t perpendicular to xi because it drops the translations'
// direction noise; it then predicts 5x below the Cramer-Rao bound.)
void Combine(TableIPrediction* p) {
  double sum = 0.0;
  for (double s : p->per_measurement_sigma) {
    if (std::isfinite(s)) {
      sum += s * s;
      ++p->num_used;
    } else {
      ++p->num_degenerate;
    }
  }
  p->sigma_xi_norm = p->num_used > 0 ? std::sqrt(sum / p->num_used / p->num_used) : kInf;
}

}  // namespace

double VarianceOfTranslationNorm(const PoseWithCovariance& m) {
  const Eigen::Vector3d t = m.pose.translation;
  const Eigen::Matrix3d cov_t = TranslationCovariance(m.pose, m.cov);
  if (t.norm() <= 0.0) return cov_t.trace() / 3.0;
  const Eigen::Vector3d u = t.normalized();
  return u.dot(cov_t * u);
}

double VarianceOfRotationAngle(const PoseWithCovariance& m) {
  const Eigen::Vector3d omega = LogSO3(m.pose.RotationMatrix());
  const Eigen::Matrix3d cov_w = m.cov.topLeftCorner<3, 3>();
  if (omega.norm() < 1e-9) return cov_w.trace() / 3.0;
  const Eigen::Vector3d axis = omega.normalized();
  return axis.dot(cov_w * axis);
}

TableIPrediction PredictModelA(const std::vector<PosePair>& poses, const Rigid3& T_a_b) {
  TableIPrediction p;
  p.equation = "Eq. 21";
  const double xi = T_a_b.translation.norm();
  for (const PosePair& m : poses) {
    if (xi <= 0.0) {
      p.per_measurement_sigma.push_back(kInf);
      continue;
    }
    const double var = VarianceOfDifferenceNorm(m.a.pose.translation, m.b.pose.translation,
                                                VarianceOfTranslationNorm(m.a),
                                                VarianceOfTranslationNorm(m.b), xi);
    p.per_measurement_sigma.push_back(std::sqrt(var));
  }
  Combine(&p);
  return p;
}

TableIPrediction PredictModelC(const std::vector<MotionPair>& motions, const Rigid3& T_a_b) {
  TableIPrediction p;
  p.equation = "Eq. 33+35";
  const double xi = T_a_b.translation.norm();
  for (const MotionPair& m : motions) {
    const double theta = RotationAngle(m.a.pose);
    p.theta.push_back(theta);
    const double s = std::sin(theta / 2.0), c = std::cos(theta / 2.0);
    if (s < 1e-12 || xi <= 0.0) {
      p.per_measurement_sigma.push_back(kInf);
      continue;
    }
    const Eigen::Vector3d t_a = m.a.pose.translation;
    const Eigen::Vector3d o_t_b = T_a_b.rotation * m.b.pose.translation;
    // Eq. 35: Eq. 21 for dt = t_a - O t_b, whose length is 2 sin(th/2) |xi|.
    const double var_dt = VarianceOfDifferenceNorm(t_a, o_t_b, VarianceOfTranslationNorm(m.a),
                                                   VarianceOfTranslationNorm(m.b), xi) /
                          (4.0 * s * s);
    const double k_theta = c / (2.0 * s) * xi;
    const double var = k_theta * k_theta * VarianceOfRotationAngle(m.a) + var_dt / (4.0 * s * s);
    p.per_measurement_sigma.push_back(std::sqrt(var));
  }
  Combine(&p);
  return p;
}

TableIPrediction PredictModelB(const std::vector<PosePair>& poses, const Rigid3& T_a_b,
                               const Rigid3& T_w_v) {
  TableIPrediction p;
  p.equation = "Eq. 43";
  const double xi = T_a_b.translation.norm();
  const Eigen::Vector3d eta = T_w_v.translation;
  for (const PosePair& m : poses) {
    const double theta = RotationAngle(m.a.pose);
    p.theta.push_back(theta);
    const Eigen::Vector3d t_a = m.a.pose.translation;
    const Eigen::Vector3d o_t_b = T_w_v.rotation * m.b.pose.translation;
    const Eigen::Vector3d dt = t_a - o_t_b;
    const double psi = Angle(eta, dt);
    const double sin_theta = std::sin(theta), sin_psi = std::sin(psi);
    if (std::abs(sin_theta) < 1e-12 || std::abs(sin_psi) < 1e-12 || xi <= 0.0 ||
        dt.norm() <= 0.0) {
      p.per_measurement_sigma.push_back(kInf);
      continue;
    }
    const double var_theta = VarianceOfRotationAngle(m.a);
    const double var_psi = var_theta / 4.0;
    const double var_dt = VarianceOfDifferenceNorm(t_a, o_t_b, VarianceOfTranslationNorm(m.a),
                                                   VarianceOfTranslationNorm(m.b), dt.norm());
    const double k_theta = std::cos(theta) / sin_theta * xi;
    const double k_psi = std::cos(psi) / sin_psi * xi;
    const double k_dt = sin_psi / sin_theta;
    const double var = k_theta * k_theta * var_theta + k_psi * k_psi * var_psi +
                       k_dt * k_dt * var_dt;
    p.per_measurement_sigma.push_back(std::sqrt(var));
  }
  Combine(&p);
  return p;
}

}  // namespace rigcal
