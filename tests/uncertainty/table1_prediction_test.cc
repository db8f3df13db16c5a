#include "rigcal/uncertainty/table1_prediction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {

// Isotropic noise: sigma_theta on each rotation axis, sigma_t on each translation axis.
PoseWithCovariance Measured(const Rigid3& pose, double sigma_theta, double sigma_t) {
  PoseWithCovariance m;
  m.pose = pose;
  m.cov.setZero();
  m.cov.diagonal() << Eigen::Vector3d::Constant(sigma_theta * sigma_theta),
      Eigen::Vector3d::Constant(sigma_t * sigma_t);
  return m;
}

TEST(TableIPrediction, NoiseLevelsFromCovariance) {
  // Translation-only noise: the variance of |t| is sigma_t^2 whatever t's direction.
  const Rigid3 T(ExpSO3(Eigen::Vector3d(0, 0, 0.5)), Eigen::Vector3d(3, 4, 0));
  const PoseWithCovariance m = Measured(T, 0.0, 0.01);
  EXPECT_NEAR(VarianceOfTranslationNorm(m), 1e-4, 1e-18);
  // Rotation noise 0.001 about z; the rotation angle's variance is 1e-6 and a
  // left perturbation of the rotation also moves t = (3,4,0) sideways only.
  const PoseWithCovariance r = Measured(T, 0.001, 0.0);
  EXPECT_NEAR(VarianceOfRotationAngle(r), 1e-6, 1e-18);
  EXPECT_NEAR(VarianceOfTranslationNorm(r), 0.0, 1e-18);
}

TEST(TableIPrediction, ModelACollinearIsEq25Maximum) {
  // t_a, t_b collinear: Eq. 21 gives S_|ta| + S_|tb| (Eq. 25); N equal pairs divide it by N.
  const Rigid3 T_a_b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  std::vector<PosePair> poses;
  for (int i = 0; i < 4; ++i) {
    PosePair p;
    p.a = Measured(Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(10, 0, 0)), 0.0, 0.01);
    p.b = Measured(Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(11, 0, 0)), 0.0, 0.01);
    poses.push_back(p);
  }
  const TableIPrediction pred = PredictModelA(poses, T_a_b);
  EXPECT_NEAR(pred.per_measurement_sigma[0], std::sqrt(2e-4), 1e-15);
  EXPECT_NEAR(pred.sigma_xi_norm, std::sqrt(2e-4 / 4), 1e-15);
  EXPECT_EQ(pred.num_used, 4);
}

TEST(TableIPrediction, ModelAPerpendicularIsEq26Minimum) {
  // alpha = beta (isosceles, |t_a| = |t_b|): Eq. 26, S = 1/2 |xi|^2 / |t_a|^2 S_|ta|.
  const double ta = 10.0, xi = 1.0;
  const double half = std::asin(xi / (2 * ta));
  const Eigen::Vector3d t_a(ta * std::cos(half), -ta * std::sin(half), 0);
  const Eigen::Vector3d t_b(ta * std::cos(half), ta * std::sin(half), 0);
  PosePair p;
  p.a = Measured(Rigid3(Eigen::Matrix3d::Identity(), t_a), 0.0, 0.01);
  p.b = Measured(Rigid3(Eigen::Matrix3d::Identity(), t_b), 0.0, 0.01);
  const TableIPrediction pred =
      PredictModelA({p}, Rigid3(Eigen::Matrix3d::Identity(), t_b - t_a));
  EXPECT_NEAR(pred.sigma_xi_norm, std::sqrt(0.5 * xi * xi / (ta * ta) * 1e-4), 1e-12);
}

TEST(TableIPrediction, ModelCAtPiAndItsDegeneration) {
  // X = (I, xi), xi = (0, 1, 0) (1 m). Camera a rotates by theta about z and
  // translates by t_a; then t_b = R^T... from R_a xi + t_a = O t_b + xi with O = I.
  const Eigen::Vector3d xi(0, 1, 0);
  const Rigid3 X(Eigen::Matrix3d::Identity(), xi);
  auto motion = [&](double theta) {
    const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0, 0, theta));
    const Eigen::Vector3d t_a(10, 0, 0);
    const Eigen::Vector3d t_b = R * xi + t_a - xi;
    MotionPair m;
    m.a = Measured(Rigid3(R, t_a), 0.001, 0.01);
    m.b = Measured(Rigid3(R, t_b), 0.001, 0.01);
    return m;
  };
  // theta = pi: cot term vanishes; S = S_|dt| / 4 with S_|dt| from Eq. 35.
  const MotionPair m = motion(M_PI);
  const Eigen::Vector3d t_a = m.a.pose.translation, t_b = m.b.pose.translation;
  const double cos_phi = t_a.dot(t_b) / (t_a.norm() * t_b.norm());
  const double ka = (t_a.norm() - t_b.norm() * cos_phi), kb = (t_b.norm() - t_a.norm() * cos_phi);
  const double var_dt = (ka * ka + kb * kb) * 1e-4 / 4.0;  // 1 / (4 sin^2(pi/2)) = 1/4
  const TableIPrediction at_pi = PredictModelC({m}, X);
  EXPECT_NEAR(at_pi.sigma_xi_norm, std::sqrt(var_dt / 4.0), 1e-12);
  EXPECT_NEAR(at_pi.theta[0], M_PI, 1e-12);
  // Decreasing towards pi, infinite at 0 (the degeneration zone).
  EXPECT_GT(PredictModelC({motion(0.5)}, X).sigma_xi_norm,
            PredictModelC({motion(1.5)}, X).sigma_xi_norm);
  const TableIPrediction at_zero = PredictModelC({motion(0.0)}, X);
  EXPECT_TRUE(std::isinf(at_zero.sigma_xi_norm));
  EXPECT_EQ(at_zero.num_degenerate, 1);
}

TEST(TableIPrediction, ModelBHasTwoDegenerationZones) {
  // X = (I, xi), Y = T_w_v = (I, eta). Board poses: T_w_a = (R, t_a),
  // T_v_b = Y^-1 T_w_a X.
  const Rigid3 X(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 1, 0));
  const Rigid3 Y(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1));
  auto pair = [&](double theta) {
    const Rigid3 T_w_a(ExpSO3(Eigen::Vector3d(0, 0, theta)), Eigen::Vector3d(6, 8, 0));
    PosePair p;
    p.a = Measured(T_w_a, 0.001, 0.01);
    p.b = Measured(Y.Inverse() * T_w_a * X, 0.001, 0.01);
    return p;
  };
  EXPECT_TRUE(std::isinf(PredictModelB({pair(0.0)}, X, Y).sigma_xi_norm));
  EXPECT_TRUE(std::isinf(PredictModelB({pair(M_PI)}, X, Y).sigma_xi_norm));
  const double mid = PredictModelB({pair(M_PI / 2)}, X, Y).sigma_xi_norm;
  EXPECT_TRUE(std::isfinite(mid));
  EXPECT_GT(PredictModelB({pair(0.1)}, X, Y).sigma_xi_norm, mid);
  EXPECT_GT(PredictModelB({pair(M_PI - 0.1)}, X, Y).sigma_xi_norm, mid);
  // At theta = pi/2 the cot(theta) term vanishes. dt = eta - R xi = (0,0,1) - (-1,0,0)
  // = (1,0,1), so psi = 45 deg: cot(psi) |xi| = 1, sin(psi) / sin(theta) = 1/sqrt(2).
  // t_a = (6,8,0), O_wv t_b = t_a - dt = (5,8,-1); S_|dt| by Eq. 21 with |dt| = sqrt(2).
  const Eigen::Vector3d t_a(6, 8, 0), t_b(5, 8, -1);
  const double cos_phi = t_a.dot(t_b) / (t_a.norm() * t_b.norm());
  const double ka = (t_a.norm() - t_b.norm() * cos_phi) / std::sqrt(2.0);
  const double kb = (t_b.norm() - t_a.norm() * cos_phi) / std::sqrt(2.0);
  const double var_dt = (ka * ka + kb * kb) * 1e-4;
  EXPECT_NEAR(mid, std::sqrt(1e-6 / 4 + 0.5 * var_dt), 1e-12);
}

}  // namespace
}  // namespace rigcal
