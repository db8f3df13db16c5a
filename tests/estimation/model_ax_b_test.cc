// Model A (AX=B) estimator tests on the paper's Section V setup
// (rigcal/simulation/paper_scenario.h). Monte Carlo tests use fixed seeds and small trial counts
// and print their measured figures.
#include "rigcal/estimation/model_ax_b.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {


TEST(ModelA, NoiseFreeRecoversTruth) {
  Random rng(500);
  for (double theta_deg : {0.0, 30.0, 90.0, 180.0}) {
    PaperScenario setup;
    setup.theta = theta_deg * M_PI / 180.0;
    setup.count = 20;
    const auto truth = MakePaperTruth(setup, rng);
    const EstimationResult r = EstimateModelA(MakeModelAPairs(truth, setup, nullptr));
    ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
    EXPECT_LT(RotationDistance(r.T_a_b, truth.T_a_b), 1e-9);
    EXPECT_LT(TranslationDistance(r.T_a_b, truth.T_a_b), 1e-9);
    EXPECT_LT(r.chi2, 1e-12);
  }
  // A single pair suffices.
  PaperScenario setup;
  setup.count = 1;
  const auto truth = MakePaperTruth(setup, rng);
  const EstimationResult r = EstimateModelA(MakeModelAPairs(truth, setup, nullptr));
  ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
  EXPECT_LT(TranslationDistance(r.T_a_b, truth.T_a_b), 1e-9);
}

TEST(ModelA, MaximumLikelihoodAttainsCramerRaoBound) {
  Random rng(501);
  PaperScenario setup;
  setup.theta = M_PI / 2;
  setup.count = 100;
  testing::MonteCarloStats ml, closed;
  for (int trial = 0; trial < 250; ++trial) {
    const auto truth = MakePaperTruth(setup, rng);
    const auto pairs = MakeModelAPairs(truth, setup, &rng);
    const EstimationResult r = EstimateModelA(pairs);
    ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
    const Matrix6d crb = CramerRaoBoundModelA(truth.T_a_b, pairs);
    ml.Add(r.T_a_b, r.cov, truth.T_a_b, crb);
    closed.Add(r.T_a_b_closed_form, r.cov, truth.T_a_b, crb);
  }
  std::printf(
      "Model A theta 90 deg: RMSE|xi| %.3e m, sqrt(CRB) %.3e m, ratio %.3f; 6D ratio "
      "%.3f; NEES %.2f | closed form: ratio %.3f, 6D %.3f\n",
      ml.RmseXi(), ml.SqrtCrbXi(), ml.RatioXi(), ml.Ratio6(), ml.Nees(), closed.RatioXi(),
      closed.Ratio6());
  EXPECT_NEAR(ml.RatioXi(), 1.0, 0.10);
  EXPECT_NEAR(ml.Ratio6(), 1.0, 0.10);
  EXPECT_NEAR(ml.Nees(), 6.0, 1.0);
}

TEST(ModelA, UnequalNoiseFavoursMaximumLikelihood) {
  // Noise levels that differ between frames (boards near and far: sigma x1 to x20) and
  // between the cameras: the unweighted SE(3) mean ignores it, maximum likelihood does not.
  Random rng(502);
  PaperScenario setup;
  setup.theta = M_PI / 2;
  setup.count = 50;
  testing::MonteCarloStats ml, closed;
  for (int trial = 0; trial < 100; ++trial) {
    const auto truth = MakePaperTruth(setup, rng);
    std::vector<PosePair> pairs;
    for (size_t i = 0; i < truth.camera_a.size(); ++i) {
      const Rigid3 w_a = truth.camera_a[i], w_b = w_a * truth.T_a_b;
      const double sa = std::exp(rng.Uniform(0.0, std::log(20.0)));
      const double sb = std::exp(rng.Uniform(0.0, std::log(20.0)));
      const Matrix6d ca = sa * sa * PaperCovariance(setup);
      const Matrix6d cb = sb * sb * PaperCovariance(setup);
      pairs.push_back({{PerturbLeft(w_a, ca, rng), ca},
                       {PerturbLeft(w_b, cb, rng), cb},
                       static_cast<int>(i)});
    }
    const EstimationResult r = EstimateModelA(pairs);
    ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
    const Matrix6d crb = CramerRaoBoundModelA(truth.T_a_b, pairs);
    ml.Add(r.T_a_b, r.cov, truth.T_a_b, crb);
    closed.Add(r.T_a_b_closed_form, r.cov, truth.T_a_b, crb);
  }
  std::printf("Model A unequal noise: ML 6D ratio %.3f NEES %.2f; closed form 6D ratio %.3f\n",
              ml.Ratio6(), ml.Nees(), closed.Ratio6());
  EXPECT_NEAR(ml.Ratio6(), 1.0, 0.10);
  EXPECT_NEAR(ml.Nees(), 6.0, 1.0);
  EXPECT_GT(closed.Ratio6(), 1.5 * ml.Ratio6());
}

TEST(ModelA, OutlierIsRejected) {
  Random rng(503);
  PaperScenario setup;
  setup.count = 30;
  const auto truth = MakePaperTruth(setup, rng);
  auto pairs = MakeModelAPairs(truth, setup, &rng);
  pairs[4].b.pose = ExpSE3((Vector6d() << 0.05, 0, 0, 0, 0, 0).finished()) * pairs[4].b.pose;
  const EstimationResult r = EstimateModelA(pairs);
  ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
  EXPECT_EQ(r.rejected, std::vector<int>({4}));
  EXPECT_LT(RotationDistance(r.T_a_b, truth.T_a_b), 1e-3);
}

TEST(ModelA, ClosedFormOnlyOption) {
  Random rng(504);
  PaperScenario setup;
  setup.count = 30;
  const auto truth = MakePaperTruth(setup, rng);
  const auto pairs = MakeModelAPairs(truth, setup, &rng);
  EstimatorOptions options;
  options.maximum_likelihood = false;
  const EstimationResult r = EstimateModelA(pairs, options);
  ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.termination, "closed form");
  EXPECT_LT(RotationDistance(r.T_a_b, r.T_a_b_closed_form), 1e-15);
  const Matrix6d crb = CramerRaoBoundModelA(truth.T_a_b, pairs);
  EXPECT_LT((r.cov - crb).norm(), 0.02 * crb.norm());
  EXPECT_TRUE(std::isfinite(r.sigma_xi_norm));
}

}  // namespace
}  // namespace rigcal
