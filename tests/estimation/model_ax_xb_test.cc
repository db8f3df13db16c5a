// Model C (AX=XB) estimator tests on the paper's Section V setup (see
// rigcal/simulation/paper_scenario.h for the data protocol). Monte Carlo tests use fixed seeds and
// small trial counts; each prints its measured figures.
#include "rigcal/estimation/model_ax_xb.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {


TEST(ModelC, NoiseFreeRecoversTruthUpTo180Degrees) {
  Random rng(600);
  for (double theta_deg : {5.0, 30.0, 90.0, 150.0, 179.0, 179.999, 180.0}) {
    PaperScenario setup;
    setup.theta = theta_deg * M_PI / 180.0;
    setup.count = 20;
    const auto truth = MakePaperTruth(setup, rng);
    const auto motions = MakeModelCMotions(truth, setup, nullptr);
    const EstimationResult r = EstimateModelC(motions);
    ASSERT_EQ(r.status, EstimationStatus::kOk) << theta_deg << ": " << r.message;
    EXPECT_LT(RotationDistance(r.T_a_b, truth.T_a_b), 1e-9) << theta_deg;
    EXPECT_LT(TranslationDistance(r.T_a_b, truth.T_a_b), 1e-9) << theta_deg;
    EXPECT_LT(RotationDistance(r.T_a_b_closed_form, truth.T_a_b), 1e-9) << theta_deg;
    EXPECT_LT(TranslationDistance(r.T_a_b_closed_form, truth.T_a_b), 1e-9) << theta_deg;
  }
}

struct McFigures {
  testing::MonteCarloStats ml;
  double seconds = 0.0;
};

McFigures RunMonteCarlo(const PaperScenario& setup, int trials, uint64_t seed) {
  McFigures f;
  Random rng(seed);
  const auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < trials; ++t) {
    const auto truth = MakePaperTruth(setup, rng);
    const auto motions = MakeModelCMotions(truth, setup, &rng);
    const EstimationResult r = EstimateModelC(motions);
    EXPECT_EQ(r.status, EstimationStatus::kOk) << r.message;
    if (r.status != EstimationStatus::kOk) continue;
    f.ml.Add(r.T_a_b, r.cov, truth.T_a_b, CramerRaoBoundModelC(truth.T_a_b, motions));
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

TEST(ModelC, MaximumLikelihoodAttainsCramerRaoBound) {
  for (double theta_deg : {10.0, 90.0, 180.0}) {
    PaperScenario setup;
    setup.theta = theta_deg * M_PI / 180.0;
    setup.count = 100;  // the paper's 100 motions per trajectory
    const McFigures f = RunMonteCarlo(setup, 250, 601 + static_cast<int>(theta_deg));
    std::printf(
        "Model C theta %5.1f deg: RMSE|xi| %.3e m, sqrt(CRB) %.3e m, ratio %.3f; "
        "6D ratio %.3f; NEES %.2f (vs CRB %.2f); %.1f ms/trial\n",
        theta_deg, f.ml.RmseXi(), f.ml.SqrtCrbXi(), f.ml.RatioXi(), f.ml.Ratio6(), f.ml.Nees(),
        f.ml.NeesCrb(), 1e3 * f.seconds / f.ml.trials);
    EXPECT_NEAR(f.ml.RatioXi(), 1.0, 0.10);
    EXPECT_NEAR(f.ml.Ratio6(), 1.0, 0.10);
    EXPECT_NEAR(f.ml.Nees(), 6.0, 1.0);
  }
}

// Motions about random axes, as in the paper, but with rotation magnitudes drawn per motion.
std::vector<MotionPair> SingleAxisMotions(const Rigid3& x, const Eigen::Vector3d& axis,
                                          Random& rng) {
  PaperScenario setup;
  std::vector<MotionPair> motions;
  const Matrix6d cov = PaperCovariance(setup);
  for (int i = 0; i < 30; ++i) {
    const Rigid3 m(ExpSO3(rng.Uniform(0.3, 2.0) * axis), 10.0 * RandomUnitVector(rng));
    motions.push_back({{PerturbLeft(m, cov, rng), cov},
                       {PerturbLeft(x.Inverse() * m * x, cov, rng), cov},
                       0,
                       i + 1});
  }
  return motions;
}

bool Mentions(const ObservabilityDiagnosis& d, const std::string& text) {
  for (const auto& s : d.directions) {
    if (s.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ModelC, PureTranslationIsUnobservable) {
  Random rng(610);
  PaperScenario setup;
  setup.theta = 0.0;
  setup.count = 30;
  const auto truth = MakePaperTruth(setup, rng);
  const EstimationResult r = EstimateModelC(MakeModelCMotions(truth, setup, &rng));
  std::printf("%s\n", r.message.c_str());
  EXPECT_EQ(r.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(r.observability.num_unobservable, 3);
  EXPECT_TRUE(Mentions(r.observability, "all of xi: the motions contain no rotation"));
  EXPECT_NE(r.observability.advice.find("Rotate the rig"), std::string::npos);
  EXPECT_TRUE(r.cov.array().isNaN().all());
  EXPECT_TRUE(std::isinf(r.sigma_xi_norm));
  EXPECT_LT(r.observability.theta_max, 0.01);
}

TEST(ModelC, SingleAxisRotationIsUnobservableAlongTheAxis) {
  Random rng(611);
  const Rigid3 x(ExpSO3(Eigen::Vector3d(0.3, -0.2, 1.0)), Eigen::Vector3d(0.6, -0.8, 0.0));
  const EstimationResult r = EstimateModelC(SingleAxisMotions(x, Eigen::Vector3d::UnitZ(), rng));
  std::printf("%s\n", r.message.c_str());
  EXPECT_EQ(r.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(r.observability.num_unobservable, 1);
  EXPECT_TRUE(Mentions(r.observability,
                       "translation along the rotation axis [0.00 0.00 1.00] of camera a"));
  EXPECT_NE(r.observability.advice.find("second, non-parallel axis"), std::string::npos);
  EXPECT_GT(std::abs(r.observability.eigenvectors.col(0).tail<3>().normalized().z()), 0.99);
  EXPECT_TRUE(r.cov.array().isNaN().all());
}

TEST(ModelC, SmallRotationsAreWeakButObservable) {
  Random rng(612);
  PaperScenario setup;
  setup.theta = 3.0 * M_PI / 180.0;
  setup.count = 50;
  const auto truth = MakePaperTruth(setup, rng);
  const EstimationResult r = EstimateModelC(MakeModelCMotions(truth, setup, &rng));
  EXPECT_EQ(r.status, EstimationStatus::kOk) << r.message;
  EXPECT_EQ(r.observability.num_weak, 3);
  EXPECT_TRUE(Mentions(r.observability, "weak: translation of T_a_b"));
  EXPECT_NE(r.observability.advice.find("rotations are small"), std::string::npos);
  EXPECT_NEAR(r.observability.theta_median, setup.theta, 0.01);
}

TEST(ModelC, TooFewMotionsAreUnobservable) {
  Random rng(613);
  PaperScenario setup;
  setup.count = 1;
  const auto truth = MakePaperTruth(setup, rng);
  EXPECT_EQ(EstimateModelC(MakeModelCMotions(truth, setup, nullptr)).status,
            EstimationStatus::kUnobservable);
  EXPECT_EQ(EstimateModelC({}).status, EstimationStatus::kUnobservable);
}

TEST(ModelC, InvalidCovarianceFails) {
  Random rng(614);
  PaperScenario setup;
  setup.count = 10;
  const auto truth = MakePaperTruth(setup, rng);
  auto motions = MakeModelCMotions(truth, setup, &rng);
  motions[3].b.cov(4, 4) = -1.0;
  const EstimationResult r = EstimateModelC(motions);
  EXPECT_EQ(r.status, EstimationStatus::kFailed);
  EXPECT_NE(r.message.find("measurement 3"), std::string::npos) << r.message;
  EstimatorOptions bad;
  bad.outlier_probability = 2.0;
  EXPECT_THROW(bad.Check(), CheckError);
  EXPECT_THROW(EstimateModelC(motions, bad), CheckError);
}

TEST(ModelC, CovarianceEqualsInverseFisherInformation) {
  // ceres::Covariance (marginal over the nuisance motions) at the estimate vs the Schur
  // complement CRB at the truth: equal to first order in the noise.
  Random rng(615);
  PaperScenario setup;
  setup.theta = 1.0;
  setup.count = 50;
  const auto truth = MakePaperTruth(setup, rng);
  const auto motions = MakeModelCMotions(truth, setup, &rng);
  const EstimationResult r = EstimateModelC(motions);
  ASSERT_EQ(r.status, EstimationStatus::kOk);
  const Matrix6d crb = CramerRaoBoundModelC(truth.T_a_b, motions);
  EXPECT_LT((r.cov - crb).norm(), 0.02 * crb.norm());
  EXPECT_NEAR(r.chi2_per_dof, 1.0, 0.2);
  EXPECT_EQ(r.dof, 6 * 50 - 6);
  EXPECT_EQ(r.used.size(), 50u);
  EXPECT_TRUE(r.rejected.empty());
}

TEST(ModelC, OutlierIsRejected) {
  Random rng(616);
  PaperScenario setup;
  setup.theta = 1.0;
  setup.count = 40;
  const auto truth = MakePaperTruth(setup, rng);
  auto motions = MakeModelCMotions(truth, setup, &rng);
  motions[7].b.pose.translation += Eigen::Vector3d(0.3, 0.0, 0.0);  // 30 sigma
  const EstimationResult r = EstimateModelC(motions);
  ASSERT_EQ(r.status, EstimationStatus::kOk) << r.message;
  ASSERT_EQ(r.rejected, std::vector<int>({7}));
  EXPECT_EQ(r.used.size(), 39u);
  EXPECT_GT(r.measurement_chi2[7], 100.0);
  EXPECT_LT(TranslationDistance(r.T_a_b, truth.T_a_b),
            5.0 * std::sqrt(r.cov.bottomRightCorner<3, 3>().trace()));
  // Without the outlier test the estimate is pulled away.
  EstimatorOptions keep;
  keep.reject_outliers = false;
  const EstimationResult biased = EstimateModelC(motions, keep);
  EXPECT_TRUE(biased.rejected.empty());
  EXPECT_GT(TranslationDistance(biased.T_a_b, truth.T_a_b),
            2.0 * TranslationDistance(r.T_a_b, truth.T_a_b));
  // A robust loss alone also resists it.
  EstimatorOptions robust = keep;
  robust.robust_loss = RobustLoss::kCauchy;
  const EstimationResult rr = EstimateModelC(motions, robust);
  ASSERT_EQ(rr.status, EstimationStatus::kOk);
  EXPECT_LT(TranslationDistance(rr.T_a_b, truth.T_a_b),
            TranslationDistance(biased.T_a_b, truth.T_a_b));
}

}  // namespace
}  // namespace rigcal
