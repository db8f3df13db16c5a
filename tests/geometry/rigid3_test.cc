#include "rigcal/geometry/rigid3.h"

#include <cmath>

#include <gtest/gtest.h>

#include "rigcal/geometry/rotation.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

TEST(Rigid3, ComposeAndInverseFollowFrameNaming) {
  Random rng(10);
  const Rigid3 T_a_b = testing::RandomRigid3(rng), T_b_c = testing::RandomRigid3(rng);
  const Eigen::Vector3d p_c(0.3, -0.2, 1.5);
  // p_a = T_a_b * (T_b_c * p_c) = (T_a_b * T_b_c) * p_c.
  EXPECT_LT(((T_a_b * T_b_c) * p_c - T_a_b * (T_b_c * p_c)).norm(), 1e-14);
  EXPECT_LT((T_a_b.Inverse() * (T_a_b * p_c) - p_c).norm(), 1e-14);
  EXPECT_LT(((T_a_b * T_b_c).ToMatrix() - T_a_b.ToMatrix() * T_b_c.ToMatrix()).norm(), 1e-14);
  EXPECT_LT((T_a_b.Inverse().ToMatrix() - T_a_b.ToMatrix().inverse()).norm(), 1e-13);
  EXPECT_LT((Rigid3::FromMatrix(T_a_b.ToMatrix()).ToMatrix() - T_a_b.ToMatrix()).norm(), 1e-14);
}

TEST(Rigid3, ExpLogRoundTripNearZeroAndPi) {
  Random rng(11);
  for (double angle : {0.0, 1e-10, 1e-6, 1e-4, 0.7, 2.0, M_PI - 1e-4, M_PI - 1e-6}) {
    for (int k = 0; k < 20; ++k) {
      Vector6d xi;
      xi.head<3>() = angle * testing::RandomRotationVector(rng, 1.0).normalized();
      xi.tail<3>() << rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(-2, 2);
      const Vector6d back = LogSE3(ExpSE3(xi));
      const double tol = 1e-12 + 1e-15 / (M_PI - angle);
      EXPECT_LT((back - xi).norm(), tol) << angle;
    }
  }
}

TEST(Rigid3, ExpMatchesMatrixExponentialClosedForm) {
  // Pure translation: exp([0; v]) translates by v. Pure rotation about z by
  // pi/2 with v along z (a screw): translation stays v (J_l leaves the axis).
  Vector6d xi = Vector6d::Zero();
  xi.tail<3>() << 1.0, 2.0, 3.0;
  EXPECT_LT((ExpSE3(xi).translation - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  xi << 0, 0, M_PI / 2, 0, 0, 0.5;
  EXPECT_LT((ExpSE3(xi).translation - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-15);
  // Rotation about z by pi/2 with v along x: the point moves along an arc,
  // translation = J_l v = (sin(t)/t, (1 - cos t)/t, 0) for t = pi/2.
  xi << 0, 0, M_PI / 2, 1, 0, 0;
  const double t = M_PI / 2;
  EXPECT_LT((ExpSE3(xi).translation - Eigen::Vector3d(std::sin(t) / t, (1 - std::cos(t)) / t, 0))
                .norm(),
            1e-15);
}

TEST(Rigid3, AdjointMovesPerturbationsAcrossTransform) {
  // T * Exp(xi) = Exp(Ad(T) xi) * T, checked with a finite xi to second order.
  Random rng(12);
  for (int k = 0; k < 20; ++k) {
    const Rigid3 T = testing::RandomRigid3(rng, M_PI, 3.0);
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi(i) = rng.Uniform(-1.0, 1.0);
    // The identity is exact for any xi, not only to first order.
    const Rigid3 lhs = T * ExpSE3(xi);
    const Rigid3 rhs = ExpSE3(Adjoint(T) * xi) * T;
    EXPECT_LT((lhs.ToMatrix() - rhs.ToMatrix()).norm(), 1e-13);
  }
}

TEST(Rigid3, RotationAngleOfTransforms) {
  const Rigid3 T(Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(),
                 Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(RotationAngle(T), 2.0, 1e-15);
  EXPECT_NEAR(RotationDistance(T, T * ExpSE3((Vector6d() << 0, 0, 0.25, 0, 0, 0).finished())),
              0.25, 1e-15);
  EXPECT_NEAR(TranslationDistance(T, Rigid3::Identity()), std::sqrt(14.0), 1e-15);
}

TEST(Rigid3, MeanSE3OfSymmetricPerturbations) {
  Random rng(13);
  const Rigid3 centre = testing::RandomRigid3(rng);
  std::vector<Rigid3> samples;
  for (int i = 0; i < 3; ++i) {
    for (double s : {-1.0, 1.0}) {
      // Rotation perturbed symmetrically on the right, translation symmetrically.
      const Eigen::Matrix3d R = centre.RotationMatrix() * ExpSO3(s * 0.2 * Eigen::Vector3d::Unit(i));
      samples.emplace_back(R, centre.translation + s * 0.1 * Eigen::Vector3d::Unit(i));
    }
  }
  const Rigid3 mean = MeanSE3(samples);
  EXPECT_LT(RotationDistance(mean, centre), 1e-14);
  EXPECT_LT(TranslationDistance(mean, centre), 1e-15);
}

}  // namespace
}  // namespace rigcal
