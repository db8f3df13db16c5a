#include "rigcal/geometry/rotation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

// Closed form of a rotation about a coordinate axis.
Eigen::Matrix3d AxisRotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

TEST(Rotation, HatIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Rotation, ExpMatchesAngleAxisOverWholeRange) {
  Random rng(1);
  for (double angle : {0.0, 1e-12, 1e-8, 1e-5, 1e-4, 2e-4, 0.1, 1.0, 2.0, 3.0, M_PI - 1e-6, M_PI}) {
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
      axis.normalize();
      const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_LT((ExpSO3(angle * axis) - expected).norm(), 1e-14) << angle;
    }
  }
}

TEST(Rotation, LogInvertsExpIncludingNearZeroAndPi) {
  Random rng(2);
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.5, 1.5, 3.0, M_PI - 1e-3,
                       M_PI - 1e-5, M_PI - 1e-8, M_PI}) {
    for (int k = 0; k < 50; ++k) {
      Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
      axis.normalize();
      const Eigen::Vector3d omega = angle * axis;
      const Eigen::Vector3d back = LogSO3(ExpSO3(omega));
      if (angle > M_PI - 1e-7) {
        // At pi, omega and -omega are the same rotation; both are valid logs.
        EXPECT_LT(std::min((back - omega).norm(), (back + omega).norm()), 1e-7) << angle;
      } else {
        // Conditioning of the log near pi: error ~ eps / (pi - theta).
        const double tol = 1e-13 + 1e-15 / std::max(M_PI - angle, 1e-16);
        EXPECT_LT((back - omega).norm(), std::max(tol, 1e-12)) << angle;
      }
      EXPECT_LE(back.norm(), M_PI + 1e-12);
    }
  }
}

TEST(Rotation, RotationAngleClosedForm) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double angle : {0.0, 1e-10, 1e-7, 0.3, M_PI / 2, 2.5, M_PI - 1e-9, M_PI}) {
      EXPECT_NEAR(RotationAngle(AxisRotation(axis, angle)), angle, 2e-15 + 1e-15 * angle);
      // Negative angles have the same magnitude.
      EXPECT_NEAR(RotationAngle(AxisRotation(axis, -angle)), angle, 2e-15 + 1e-15 * angle);
    }
  }
}

TEST(Rotation, LeftJacobianMatchesFiniteDifferences) {
  // exp(omega + d) ~ exp(J_l(omega) d) exp(omega), so
  // J_l(omega) = d/dd Log(exp(omega + d) exp(omega)^T) at d = 0.
  Random rng(3);
  for (double angle : {0.0, 1e-6, 5e-5, 1e-4, 0.0999, 0.1001, 0.2, 1.0, 2.5, 3.0}) {
    Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d omega = angle * axis.normalized();
    Eigen::Matrix3d numeric;
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(i);
      numeric.col(i) = (LogSO3(ExpSO3(omega + d) * ExpSO3(omega).transpose()) -
                        LogSO3(ExpSO3(omega - d) * ExpSO3(omega).transpose())) /
                       (2 * h);
    }
    EXPECT_LT((LeftJacobianSO3(omega) - numeric).norm(), 1e-8) << angle;
    EXPECT_LT((LeftJacobianInverseSO3(omega) * LeftJacobianSO3(omega) -
               Eigen::Matrix3d::Identity())
                  .norm(),
              1e-12)
        << angle;
  }
}

TEST(Rotation, ChordalMeanOfSymmetricSpreadIsCentre) {
  // Rotations centre * exp(+-a e_i) average to the centre exactly (closed form).
  Random rng(4);
  const Eigen::Matrix3d centre = ExpSO3(Eigen::Vector3d(0.4, -1.0, 2.0));
  std::vector<Eigen::Matrix3d> rotations;
  for (int i = 0; i < 3; ++i) {
    for (double sign : {-1.0, 1.0}) {
      rotations.push_back(centre * ExpSO3(sign * 0.3 * Eigen::Vector3d::Unit(i)));
    }
  }
  EXPECT_LT((ChordalMeanRotation(rotations) - centre).norm(), 1e-14);
}

TEST(Rotation, ChordalMeanOfTwoIsMidpointAndRespectsWeights) {
  const Eigen::Matrix3d a = AxisRotation(2, 0.2), b = AxisRotation(2, 1.0);
  EXPECT_LT((ChordalMeanRotation({a, b}) - AxisRotation(2, 0.6)).norm(), 1e-14);
  // Weights 3:1 about one axis: the chordal mean maximises
  // 3 cos(x - 0.2) + cos(x - 1.0), i.e. tan(x) = (3 sin .2 + sin 1) / (3 cos .2 + cos 1).
  const double x = std::atan2(3 * std::sin(0.2) + std::sin(1.0), 3 * std::cos(0.2) + std::cos(1.0));
  EXPECT_LT((ChordalMeanRotation({a, b}, {3.0, 1.0}) - AxisRotation(2, x)).norm(), 1e-14);
}

TEST(Rotation, ChordalMeanRejectsAmbiguousInput) {
  EXPECT_THROW(ChordalMeanRotation({}), CheckError);
  // 180 degrees apart about z: the sum is diag(0, 0, 2), no unique mean.
  EXPECT_THROW(ChordalMeanRotation({Eigen::Matrix3d::Identity(), AxisRotation(2, M_PI)}),
               CheckError);
}

TEST(Rotation, FormatAxisIsSignFreeAndNeverPrintsMinusZero) {
  EXPECT_EQ(FormatAxis(Eigen::Vector3d(0.0, 0.0, -2.0)), "[0.00 0.00 1.00]");
  EXPECT_EQ(FormatAxis(Eigen::Vector3d(-0.001, 0.002, 1.0)), "[0.00 0.00 1.00]");
  EXPECT_EQ(FormatAxis(Eigen::Vector3d(0.001, -0.002, -1.0)), "[0.00 0.00 1.00]");
  EXPECT_EQ(FormatAxis(Eigen::Vector3d(-0.6, 0.0, 0.8)), "[-0.60 0.00 0.80]");
}

TEST(Rotation, ProjectToSO3RecoversRotationFromPerturbedMatrix) {
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.1, 0.2, -0.3));
  const Eigen::Matrix3d p = ProjectToSO3(1.7 * r);
  EXPECT_LT((p - r).norm(), 1e-14);
  EXPECT_NEAR(p.determinant(), 1.0, 1e-14);
}

}  // namespace
}  // namespace rigcal
