#include "rigcal/geometry/covariance_propagation.h"

#include <gtest/gtest.h>

#include "rigcal/geometry/rotation.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

// Numerical Jacobian of f at 0 where f maps a 6-vector perturbation to the
// left-perturbation tangent of the output: Log(f(d) * f(0)^-1).
template <typename F>
Matrix6d NumericJacobian(const F& f) {
  const Rigid3 base = f(Vector6d::Zero());
  Matrix6d J;
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    const Vector6d d = h * Vector6d::Unit(i);
    J.col(i) = (LogSE3(f(d) * base.Inverse()) - LogSE3(f(-d) * base.Inverse())) / (2 * h);
  }
  return J;
}

Matrix6d RandomCovariance(Random& rng) {
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = rng.Normal(0.1);
  return a * a.transpose() + 1e-4 * Matrix6d::Identity();
}

TEST(CovariancePropagation, CompositionJacobiansMatchFiniteDifferences) {
  Random rng(20);
  for (int k = 0; k < 10; ++k) {
    const Rigid3 T_a_b = testing::RandomRigid3(rng, 3.0, 2.0);
    const Rigid3 T_b_c = testing::RandomRigid3(rng, 3.0, 2.0);
    const Matrix6d J_left =
        NumericJacobian([&](const Vector6d& d) { return ExpSE3(d) * T_a_b * T_b_c; });
    const Matrix6d J_right =
        NumericJacobian([&](const Vector6d& d) { return T_a_b * ExpSE3(d) * T_b_c; });
    EXPECT_LT((J_left - ComposeJacobianLeft(T_a_b)).norm(), 1e-7);
    EXPECT_LT((J_right - ComposeJacobianRight(T_a_b)).norm(), 1e-7);
  }
}

TEST(CovariancePropagation, InverseJacobianMatchesFiniteDifferences) {
  Random rng(21);
  for (double angle : {0.0, 1e-5, 1.0, 3.0, M_PI - 1e-3}) {
    const Rigid3 T(ExpSO3(angle * Eigen::Vector3d(0.6, 0.0, 0.8)), Eigen::Vector3d(1, -2, 0.5));
    const Matrix6d J =
        NumericJacobian([&](const Vector6d& d) { return (ExpSE3(d) * T).Inverse(); });
    EXPECT_LT((J - InverseJacobian(T)).norm(), 1e-7) << angle;
  }
}

TEST(CovariancePropagation, CovarianceMatchesMonteCarlo) {
  // Sample d_ab, d_bc with a known cross-covariance, compose, and compare
  // the sample covariance of Log(T_ac T^_ac^-1) with ComposeCovariance.
  Random rng(22);
  const Rigid3 T_a_b = testing::RandomRigid3(rng, 2.0, 1.0);
  const Rigid3 T_b_c = testing::RandomRigid3(rng, 2.0, 1.0);
  Eigen::Matrix<double, 12, 12> joint;
  {
    Eigen::Matrix<double, 12, 12> a;
    for (int i = 0; i < 144; ++i) a(i) = rng.Normal(1e-3);
    joint = a * a.transpose();
  }
  const Eigen::Matrix<double, 12, 12> L = joint.llt().matrixL();
  const Rigid3 T_a_c = T_a_b * T_b_c;
  const int n = 20000;
  Matrix6d sample = Matrix6d::Zero();
  for (int s = 0; s < n; ++s) {
    Eigen::Matrix<double, 12, 1> z;
    for (int i = 0; i < 12; ++i) z(i) = rng.Normal();
    const Eigen::Matrix<double, 12, 1> d = L * z;
    const Vector6d e =
        LogSE3(ExpSE3(d.head<6>()) * T_a_b * ExpSE3(d.tail<6>()) * T_b_c * T_a_c.Inverse());
    sample += e * e.transpose() / n;
  }
  const Matrix6d predicted = ComposeCovariance(T_a_b, joint.topLeftCorner<6, 6>(),
                                               joint.bottomRightCorner<6, 6>(),
                                               joint.topRightCorner<6, 6>());
  // Sampling error of a covariance with n = 20000 is ~1% of its scale.
  EXPECT_LT((sample - predicted).norm(), 0.03 * predicted.norm());
}

TEST(CovariancePropagation, InverseCovarianceOfPureRotationUncertainty) {
  // T = (I, t) with rotation noise only: the inverse's translation -t picks up
  // noise -t^ ... checked against the closed form J cov J^T with J = -Ad(T^-1).
  Random rng(23);
  const Rigid3 T = testing::RandomRigid3(rng);
  const Matrix6d cov = RandomCovariance(rng);
  const Matrix6d inv_cov = InverseCovariance(T, cov);
  const Matrix6d ad = Adjoint(T.Inverse());
  EXPECT_LT((inv_cov - ad * cov * ad.transpose()).norm(), 1e-15);
  // Inverting twice gives back the original covariance.
  EXPECT_LT((InverseCovariance(T.Inverse(), inv_cov) - cov).norm(), 1e-13);
}

TEST(CovariancePropagation, SigmaTranslationNormClosedForm) {
  // t along x, |t| = 2; rotation variance about z moves t along y (no change
  // of |t| to first order); translation variance 4e-6 along x gives sigma 2e-3.
  const Rigid3 T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0));
  Matrix6d cov = Matrix6d::Zero();
  cov(2, 2) = 1e-2;
  cov(3, 3) = 4e-6;
  EXPECT_NEAR(SigmaTranslationNorm(T, cov), 2e-3, 1e-15);
  EXPECT_EQ(SigmaTranslationNorm(Rigid3::Identity(), cov), 0.0);
}

}  // namespace
}  // namespace rigcal
