// Model B (AX=YB) estimator tests on the paper's Section V setup
// (rigcal/simulation/paper_scenario.h). Monte Carlo tests use fixed seeds and small trial counts
// and print their measured figures.
#include "rigcal/estimation/model_ax_yb.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"

namespace rigcal {
namespace {


bool Mentions(const ObservabilityDiagnosis& d, const std::string& text) {
  for (const auto& s : d.directions) {
    if (s.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ModelB, NoiseFreeRecoversTruth) {
  Random rng(900);
  for (double theta_deg : {10.0, 60.0, 120.0, 180.0}) {
    PaperScenario setup;
    setup.theta = theta_deg * M_PI / 180.0;
    setup.count = 20;
    const auto truth = MakePaperTruth(setup, rng);
    const EstimationResult r = EstimateModelB(MakeModelBPairs(truth, setup, nullptr));
    ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
    EXPECT_LT(RotationDistance(r.T_a_b, truth.T_a_b), 1e-9) << theta_deg;
    EXPECT_LT(TranslationDistance(r.T_a_b, truth.T_a_b), 1e-9) << theta_deg;
    EXPECT_LT(RotationDistance(r.T_w_v, truth.T_w_v), 1e-9) << theta_deg;
    EXPECT_LT(TranslationDistance(r.T_w_v, truth.T_w_v), 1e-9) << theta_deg;
  }
}

TEST(ModelB, MaximumLikelihoodAttainsCramerRaoBound) {
  for (double theta_deg : {30.0, 90.0, 170.0}) {
    Random rng(901 + static_cast<int>(theta_deg));
    PaperScenario setup;
    setup.theta = theta_deg * M_PI / 180.0;
    setup.count = 100;
    testing::MonteCarloStats ml, closed;
    for (int trial = 0; trial < 150; ++trial) {
      const auto truth = MakePaperTruth(setup, rng);
      const auto pairs = MakeModelBPairs(truth, setup, &rng);
      const EstimationResult r = EstimateModelB(pairs);
      ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
      const Matrix6d crb = CramerRaoBoundModelB(truth.T_a_b, truth.T_w_v, pairs);
      ml.Add(r.T_a_b, r.cov, truth.T_a_b, crb);
      closed.Add(r.T_a_b_closed_form, r.cov, truth.T_a_b, crb);
    }
    std::printf(
        "Model B theta %5.1f deg: RMSE|xi| %.3e m, sqrt(CRB) %.3e m, ratio %.3f; 6D "
        "ratio %.3f; NEES %.2f | Shah closed form: ratio %.3f, 6D %.3f\n",
        theta_deg, ml.RmseXi(), ml.SqrtCrbXi(), ml.RatioXi(), ml.Ratio6(), ml.Nees(),
        closed.RatioXi(), closed.Ratio6());
    EXPECT_NEAR(ml.RatioXi(), 1.0, 0.10);
    EXPECT_NEAR(ml.Ratio6(), 1.0, 0.10);
    EXPECT_NEAR(ml.Nees(), 6.0, 1.0);
  }
}

TEST(ModelB, CovarianceOfBothUnknownsMatchesBound) {
  Random rng(905);
  PaperScenario setup;
  setup.count = 50;
  const auto truth = MakePaperTruth(setup, rng);
  const auto pairs = MakeModelBPairs(truth, setup, &rng);
  const EstimationResult r = EstimateModelB(pairs);
  ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
  Matrix6d crb_w_v;
  const Matrix6d crb = CramerRaoBoundModelB(truth.T_a_b, truth.T_w_v, pairs, &crb_w_v);
  EXPECT_LT((r.cov - crb).norm(), 0.02 * crb.norm());
  EXPECT_LT((r.cov_w_v - crb_w_v).norm(), 0.02 * crb_w_v.norm());
  EXPECT_EQ(r.dof, 6 * 50 - 12);
}

TEST(ModelB, PureTranslationIsUnobservable) {
  Random rng(906);
  PaperScenario setup;
  setup.theta = 0.0;
  setup.count = 30;
  const auto truth = MakePaperTruth(setup, rng);
  const EstimationResult r = EstimateModelB(MakeModelBPairs(truth, setup, &rng));
  std::printf("%s\n", r.message.c_str());
  EXPECT_EQ(r.status, EstimationStatus::kUnobservable);
  EXPECT_GE(r.observability.num_unobservable, 3);
  EXPECT_TRUE(Mentions(r.observability, "all of xi together with eta"));
  EXPECT_TRUE(r.cov.array().isNaN().all());
  EXPECT_TRUE(r.cov_w_v.array().isNaN().all());
  EXPECT_NE(r.observability.advice.find("Rotate the rig"), std::string::npos);
}

TEST(ModelB, SingleAxisRotationIsUnobservableAlongTheAxis) {
  Random rng(907);
  PaperScenario setup;
  const Matrix6d cov = PaperCovariance(setup);
  const Rigid3 x(ExpSO3(Eigen::Vector3d(0.3, -0.2, 1.0)), Eigen::Vector3d(0.6, -0.8, 0.0));
  const Rigid3 y(ExpSO3(Eigen::Vector3d(-1.0, 0.5, 0.2)), Eigen::Vector3d(0.0, 0.6, 0.8));
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  std::vector<PosePair> pairs;
  for (int i = 0; i < 30; ++i) {
    const Rigid3 w_a(ExpSO3(rng.Uniform(-2.0, 2.0) * axis), 10.0 * RandomUnitVector(rng));
    pairs.push_back({{PerturbLeft(w_a, cov, rng), cov},
                     {PerturbLeft(y.Inverse() * w_a * x, cov, rng), cov},
                     i});
  }
  const EstimationResult r = EstimateModelB(pairs);
  std::printf("%s\n", r.message.c_str());
  EXPECT_EQ(r.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(r.observability.num_unobservable, 1);
  EXPECT_TRUE(
      Mentions(r.observability,
               "translation of T_a_b along the rotation axis [0.71 0.71 0.00] of camera a"));
  EXPECT_TRUE(Mentions(r.observability, "translation of T_w_v along [0.71 0.71 0.00]"));
  EXPECT_NE(r.observability.advice.find("second, non-parallel axis"), std::string::npos);
}

}  // namespace
}  // namespace rigcal
