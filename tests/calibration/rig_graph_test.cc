// The camera graph's building blocks (src/calibration/rig_graph.h): the spanning forest, its
// fundamental cycles, and first-order error propagation through compositions, checked against
// geometry/covariance_propagation.h and a Monte Carlo draw.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rig_graph.h"
#include "rigcal/geometry/covariance_propagation.h"

namespace rigcal::internal {
namespace {

TEST(RigGraph, SpanningForestTakesTheLightestEdgesAndSkipsMissingOnes) {
  // 0-1 (1), 1-2 (5), 0-2 (2), 2-3 (inf: no model), 3-4 (1).
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}};
  const std::vector<double> w = {1, 5, 2, INFINITY, 1};
  const std::vector<bool> in = SpanningForest(5, edges, w);
  EXPECT_EQ(in, (std::vector<bool>{true, false, true, false, true}));
  std::vector<int> closing;
  const std::vector<std::vector<int>> cycles = FundamentalCycles(5, edges, w, in, &closing);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(closing[0], 1);
  EXPECT_EQ(cycles[0], (std::vector<int>{1, 0, 2}));  // 1 -> 0 -> 2, closed by the edge 1-2
}

TEST(RigGraph, CandidatePairsAreConsecutiveOrAmongTheBestCovisiblePartners) {
  // Six cameras that all share a board; camera 0 shares the most with 5, then 4, 3, 2.
  Eigen::MatrixXi common = Eigen::MatrixXi::Constant(6, 6, 10);
  for (int k = 1; k < 6; ++k) common(0, k) = common(k, 0) = 10 + k;
  const std::vector<std::pair<int, int>> all = CandidatePairs(common, 5);
  EXPECT_EQ(all.size(), 15u);
  const std::vector<std::pair<int, int>> capped = CandidatePairs(common, 1);
  // Consecutive pairs, plus each camera's best partner: 0's is 5, every other camera's is 0.
  EXPECT_EQ(capped, (std::vector<std::pair<int, int>>{
                        {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {1, 2}, {2, 3}, {3, 4}, {4, 5}}));
  // Two cameras: the one pair; no common board: only the consecutive ones.
  EXPECT_EQ(CandidatePairs(Eigen::MatrixXi::Zero(2, 2)).size(), 1u);
  EXPECT_EQ(CandidatePairs(Eigen::MatrixXi::Zero(4, 4)).size(), 3u);
}

Matrix6d RandomCovariance(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0, 1);
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a.data()[i] = n(rng);
  return scale * (a * a.transpose() + Matrix6d::Identity());
}

TEST(RigGraph, ComposeAndInverseMatchTheClosedFormsAndMonteCarlo) {
  std::mt19937 rng(3);
  const Rigid3 A = ExpSE3((Vector6d() << 0.3, -0.5, 1.2, 0.1, -0.2, 0.3).finished());
  const Rigid3 B = ExpSE3((Vector6d() << -1.0, 0.2, 0.4, -0.05, 0.15, 0.6).finished());
  const Matrix6d ca = RandomCovariance(rng, 1e-6), cb = RandomCovariance(rng, 2e-6);
  SourcedTransform a, b;
  a.T = A;
  a.J.emplace(0, Eigen::MatrixXd::Identity(6, 6));
  b.T = B;
  b.J.emplace(1, Eigen::MatrixXd::Identity(6, 6));
  const std::vector<Eigen::MatrixXd> cov = {ca, cb};
  const SourcedTransform ab = Compose(a, b);
  EXPECT_LT((CrossCovariance(ab, ab, cov) - ComposeCovariance(A, ca, cb)).norm(), 1e-15);
  const SourcedTransform inv = Inverse(a);
  EXPECT_LT((CrossCovariance(inv, inv, cov) - InverseCovariance(A, ca)).norm(), 1e-15);
  // A * A^-1 is exactly the identity, with zero error: the same source cancels.
  const SourcedTransform loop = Compose(a, inv);
  EXPECT_LT(CrossCovariance(loop, loop, cov).norm(), 1e-18);
  // Monte Carlo of (A B)^-1 A: error sources combined through both.
  const SourcedTransform chain = Compose(Inverse(ab), a);
  const Matrix6d predicted = CrossCovariance(chain, chain, cov);
  const Eigen::LLT<Matrix6d> la(ca), lb(cb);
  std::normal_distribution<double> n(0, 1);
  Matrix6d sample = Matrix6d::Zero();
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    Vector6d za, zb;
    for (int i = 0; i < 6; ++i) {
      za(i) = n(rng);
      zb(i) = n(rng);
    }
    const Rigid3 Ap = ExpSE3(la.matrixL() * za) * A, Bp = ExpSE3(lb.matrixL() * zb) * B;
    const Vector6d d = LogSE3(((Ap * Bp).Inverse() * Ap) * chain.T.Inverse());
    sample += d * d.transpose() / trials;
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(sample(i, i), predicted(i, i), 0.05 * predicted(i, i)) << i;
  }
}

}  // namespace
}  // namespace rigcal::internal
