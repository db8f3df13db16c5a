#include "rigcal/geometry/se3_manifold.h"

#include <ceres/ceres.h>
#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "testing/test_util.h"

namespace rigcal {
namespace {

TEST(Se3LeftManifold, PlusIsLeftExponential) {
  Random rng(30);
  const Rigid3 T = testing::RandomRigid3(rng);
  Vector6d delta;
  delta << 0.1, -0.2, 0.3, 0.5, 0.6, -0.7;
  const auto x = PackRigid3(T);
  double y[7];
  Se3LeftManifold m;
  ASSERT_TRUE(m.Plus(x.data(), delta.data(), y));
  EXPECT_LT((UnpackRigid3(y).ToMatrix() - (ExpSE3(delta) * T).ToMatrix()).norm(), 1e-14);
  Vector6d back;
  ASSERT_TRUE(m.Minus(y, x.data(), back.data()));
  EXPECT_LT((back - delta).norm(), 1e-13);
}

TEST(Se3LeftManifold, PassesCeresManifoldInvariants) {
  // Ceres' own checks: Plus/Minus consistency and both Jacobians against
  // numerical differentiation, at random points and near rotation angle pi.
  Random rng(31);
  Se3LeftManifold m;
  for (int k = 0; k < 10; ++k) {
    const double angle = (k < 8) ? 3.0 : M_PI - 1e-3;
    const auto x = PackRigid3(testing::RandomRigid3(rng, angle, 2.0));
    Vector6d delta;
    for (int i = 0; i < 6; ++i) delta(i) = rng.Uniform(-0.3, 0.3);
    double y_data[7];
    ASSERT_TRUE(m.Plus(x.data(), delta.data(), y_data));
    const Eigen::Map<const Eigen::VectorXd> x_vec(x.data(), 7);
    const Eigen::Map<const Eigen::VectorXd> y_vec(y_data, 7);
    using namespace ceres;  // the macro names Ceres helpers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, x_vec, Eigen::VectorXd(delta), y_vec, 1e-9);
  }
}

// A tiny problem: estimate T from noisy observations of points p_i -> T p_i.
// The tangent-space covariance Ceres returns must equal the analytic
// (J^T J)^-1 sigma^2 for the left perturbation.
struct PointResidual {
  PointResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& q) : p_(p), q_(q) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    const Eigen::Quaternion<T> rot(x[3], x[0], x[1], x[2]);
    const Eigen::Matrix<T, 3, 1> t(x[4], x[5], x[6]);
    const Eigen::Matrix<T, 3, 1> pred = rot * p_.cast<T>() + t;
    for (int i = 0; i < 3; ++i) r[i] = pred(i) - T(q_(i));
    return true;
  }
  Eigen::Vector3d p_, q_;
};

TEST(Se3LeftManifold, CeresCovarianceIsLeftPerturbationCovariance) {
  Random rng(32);
  const Rigid3 truth = testing::RandomRigid3(rng);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  auto x = PackRigid3(truth * ExpSE3((Vector6d() << 0.05, 0, 0, 0, 0.1, 0).finished()));
  ceres::Problem problem;
  for (const auto& p : points) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PointResidual, 3, 7>(new PointResidual(p, truth * p)),
        nullptr, x.data());
  }
  problem.SetManifold(x.data(), new Se3LeftManifold);
  ceres::Solver::Options options;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_LT((UnpackRigid3(x.data()).ToMatrix() - truth.ToMatrix()).norm(), 1e-9);

  ceres::Covariance::Options cov_options;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  ASSERT_TRUE(covariance.Compute(blocks, &problem));
  Matrix6d cov;
  covariance.GetCovarianceBlockInTangentSpace(x.data(), x.data(), cov.data());
  // Analytic: residual r_i = Exp(d) T p_i - q_i, dr/dd = [-(T p_i)^  I].
  Matrix6d info = Matrix6d::Zero();
  for (const auto& p : points) {
    Eigen::Matrix<double, 3, 6> J;
    const Eigen::Vector3d tp = truth * p;
    J << 0, tp.z(), -tp.y(), 1, 0, 0, -tp.z(), 0, tp.x(), 0, 1, 0, tp.y(), -tp.x(), 0, 0, 0, 1;
    info += J.transpose() * J;
  }
  EXPECT_LT((cov - info.inverse()).norm(), 1e-9 * info.inverse().norm());
}

}  // namespace
}  // namespace rigcal
