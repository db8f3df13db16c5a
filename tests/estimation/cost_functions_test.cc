// Every cost functor against the double-precision geometry (residual values) and against
// numeric differentiation (ceres::GradientChecker, through Se3LeftManifold).
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <memory>

#include "rigcal/estimation/cost_functions/ax_b_residual.h"
#include "rigcal/estimation/cost_functions/ax_xb_residual.h"
#include "rigcal/estimation/cost_functions/ax_yb_residual.h"
#include "rigcal/estimation/cost_functions/correlated_cost_function.h"
#include "rigcal/estimation/cost_functions/se3_jet.h"
#include "rigcal/geometry/se3_manifold.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

Matrix6d RandomSqrtInfo(Random& rng) {
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = rng.Normal(0.3);
  const Matrix6d cov = a * a.transpose() + 0.1 * Matrix6d::Identity();
  Matrix6d l_inv = Matrix6d::Identity();
  cov.llt().matrixL().solveInPlace(l_inv);
  return l_inv;
}

// A measurement near `predicted` (so the residual is moderate but not zero).
Rigid3 Near(const Rigid3& predicted, Random& rng) {
  Vector6d d;
  for (int i = 0; i < 6; ++i) d(i) = rng.Normal(0.2);
  return ExpSE3(d) * predicted;
}

void ExpectGradientsMatch(const ceres::CostFunction& cost,
                          const std::vector<std::array<double, 7>>& blocks) {
  Se3LeftManifold manifold;
  const std::vector<const ceres::Manifold*> manifolds(blocks.size(), &manifold);
  ceres::NumericDiffOptions nd;
  ceres::GradientChecker checker(&cost, &manifolds, nd);
  std::vector<const double*> params;
  for (const auto& b : blocks) params.push_back(b.data());
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(params.data(), 1e-6, &results)) << results.error_log;
}

TEST(Se3Jet, LogMatchesLogSE3) {
  Random rng(700);
  for (double angle : {1e-9, 1e-4, 0.05, 0.5, 2.0, 3.0}) {
    Vector6d xi;
    xi.head<3>() = angle * testing::RandomRotationVector(rng, 1.0).normalized();
    for (int i = 3; i < 6; ++i) xi(i) = rng.Normal();
    const Rigid3 T = ExpSE3(xi);
    const auto block = PackRigid3(T);
    double out[6];
    jet::Log(jet::FromBlock(block.data()), out);
    EXPECT_LT((Eigen::Map<Vector6d>(out) - LogSE3(T)).norm(), 1e-12) << angle;
  }
}

TEST(AxBResidual, ValueAndGradients) {
  Random rng(701);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3 x = testing::RandomRigid3(rng, 3.0, 1.0),
                 p = testing::RandomRigid3(rng, 3.0, 10.0);
    const Rigid3 ma = Near(p, rng), mb = Near(p * x, rng);
    const Matrix6d la = RandomSqrtInfo(rng), lb = RandomSqrtInfo(rng);
    std::unique_ptr<ceres::CostFunction> cost(AxBResidual::Create(ma, mb, la, lb));
    const std::vector<std::array<double, 7>> blocks = {PackRigid3(x), PackRigid3(p)};
    const double* params[2] = {blocks[0].data(), blocks[1].data()};
    Eigen::Matrix<double, 12, 1> r;
    ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
    EXPECT_LT((r.head<6>() - la * LogSE3(ma * p.Inverse())).norm(), 1e-10);
    EXPECT_LT((r.tail<6>() - lb * LogSE3(mb * (p * x).Inverse())).norm(), 1e-10);
    ExpectGradientsMatch(*cost, blocks);
  }
}

TEST(AxYbResidual, ValueAndGradients) {
  Random rng(702);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3 x = testing::RandomRigid3(rng, 3.0, 1.0), y = testing::RandomRigid3(rng, 3.0, 1.0);
    const Rigid3 p = testing::RandomRigid3(rng, 3.0, 10.0);
    const Rigid3 predicted_b = y.Inverse() * p * x;
    const Rigid3 ma = Near(p, rng), mb = Near(predicted_b, rng);
    const Matrix6d la = RandomSqrtInfo(rng), lb = RandomSqrtInfo(rng);
    std::unique_ptr<ceres::CostFunction> cost(AxYbResidual::Create(ma, mb, la, lb));
    const std::vector<std::array<double, 7>> blocks = {PackRigid3(x), PackRigid3(y), PackRigid3(p)};
    const double* params[3] = {blocks[0].data(), blocks[1].data(), blocks[2].data()};
    Eigen::Matrix<double, 12, 1> r;
    ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
    EXPECT_LT((r.head<6>() - la * LogSE3(ma * p.Inverse())).norm(), 1e-10);
    EXPECT_LT((r.tail<6>() - lb * LogSE3(mb * predicted_b.Inverse())).norm(), 1e-10);
    ExpectGradientsMatch(*cost, blocks);
  }
}

TEST(AxXbResidual, ValueAndGradients) {
  Random rng(703);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3 x = testing::RandomRigid3(rng, 3.0, 1.0),
                 m = testing::RandomRigid3(rng, 3.0, 10.0);
    const Rigid3 predicted_b = x.Inverse() * m * x;
    const Rigid3 ma = Near(m, rng), mb = Near(predicted_b, rng);
    const Matrix6d la = RandomSqrtInfo(rng), lb = RandomSqrtInfo(rng);
    std::unique_ptr<ceres::CostFunction> cost(AxXbResidual::Create(ma, mb, la, lb));
    const std::vector<std::array<double, 7>> blocks = {PackRigid3(x), PackRigid3(m)};
    const double* params[2] = {blocks[0].data(), blocks[1].data()};
    Eigen::Matrix<double, 12, 1> r;
    ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
    EXPECT_LT((r.head<6>() - la * LogSE3(ma * m.Inverse())).norm(), 1e-10);
    EXPECT_LT((r.tail<6>() - lb * LogSE3(mb * predicted_b.Inverse())).norm(), 1e-10);
    ExpectGradientsMatch(*cost, blocks);
  }
}

TEST(CorrelatedCostFunction, WhitensJointlyAndDifferentiates) {
  Random rng(704);
  const int k_count = 3;
  const Rigid3 x = testing::RandomRigid3(rng, 3.0, 1.0);
  std::vector<std::array<double, 7>> blocks = {PackRigid3(x)};
  std::vector<std::unique_ptr<ceres::CostFunction>> inner;
  std::vector<std::vector<int>> indices;
  Eigen::VectorXd raw(12 * k_count);
  for (int k = 0; k < k_count; ++k) {
    const Rigid3 m = testing::RandomRigid3(rng, 3.0, 10.0);
    const Rigid3 ma = Near(m, rng), mb = Near(x.Inverse() * m * x, rng);
    inner.emplace_back(AxXbResidual::Create(ma, mb, Matrix6d::Identity(), Matrix6d::Identity()));
    indices.push_back({0, k + 1});
    blocks.push_back(PackRigid3(m));
    raw.segment<6>(12 * k) = LogSE3(ma * m.Inverse());
    raw.segment<6>(12 * k + 6) = LogSE3(mb * (x.Inverse() * m * x).Inverse());
  }
  Eigen::MatrixXd a(12 * k_count, 12 * k_count);
  for (int i = 0; i < a.size(); ++i) a(i) = rng.Normal(0.3);
  const Eigen::MatrixXd sigma =
      a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(12 * k_count, 12 * k_count);
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(12 * k_count, 12 * k_count);
  sigma.llt().matrixL().solveInPlace(w);
  const CorrelatedCostFunction cost(std::move(inner), indices, std::vector<int>(k_count + 1, 7), w);
  std::vector<const double*> params;
  for (const auto& b : blocks) params.push_back(b.data());
  Eigen::VectorXd r(12 * k_count);
  ASSERT_TRUE(cost.Evaluate(params.data(), r.data(), nullptr));
  EXPECT_LT((r - w * raw).norm(), 1e-9);
  EXPECT_NEAR(r.squaredNorm(), raw.dot(sigma.ldlt().solve(raw)), 1e-8 * r.squaredNorm());
  ExpectGradientsMatch(cost, blocks);
}

}  // namespace
}  // namespace rigcal
