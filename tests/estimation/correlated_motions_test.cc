// Model C with correlated motions (MotionJointCovariance): board odometry forms motions
// between consecutive frames, so neighbouring motions share a pose. Data protocol as in
// rigcal/simulation/paper_scenario.h, but the noise is on each camera's absolute poses.
#include <gtest/gtest.h>

#include <cstdio>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/estimation/model_ax_xb.h"

namespace rigcal {
namespace {


// Board odometry: each camera's absolute poses are measured independently and motions are
// formed between consecutive frames, so neighbouring motions share a pose and are correlated.
// The joint-covariance estimator sits at its bound with honest covariances; ignoring the
// correlation (per-motion covariances only) loses accuracy and misreports its covariance.
TEST(ModelC, CorrelatedConsecutiveMotions) {
  Random rng(617);
  PaperScenario setup;
  setup.theta = 1.0;
  setup.count = 21;  // poses -> 20 motions
  testing::MonteCarloStats joint_stats, ignored_stats;
  for (int trial = 0; trial < 100; ++trial) {
    const auto truth = MakePaperTruth(setup, rng);  // camera_a = P_w_a of 21 frames
    const auto poses = MakeModelBPairs(truth, setup, &rng);  // P_w_a, P_v_b
    MotionJointCovariance joint;
    const auto motions = MotionsFromPoses(poses, MotionGraph::kConsecutive, &joint);
    // The bound, from the TRUE motions with the joint covariance.
    std::vector<MotionPair> true_motions = motions;
    for (size_t k = 0; k < motions.size(); ++k) {
      true_motions[k].a.pose = truth.camera_a[k].Inverse() * truth.camera_a[k + 1];
    }
    const Matrix6d crb = CramerRaoBoundModelC(truth.T_a_b, true_motions, joint);
    const EstimationResult with = EstimateModelC(motions, EstimatorOptions(), joint);
    EstimatorOptions no_rejection;  // the marginal chi2 test is miscalibrated when ignoring
    no_rejection.reject_outliers = false;
    const EstimationResult without = EstimateModelC(motions, no_rejection);
    ASSERT_EQ(with.status, EstimationStatus::kOk) << with.message;
    ASSERT_EQ(without.status, EstimationStatus::kOk) << without.message;
    joint_stats.Add(with.T_a_b, with.cov, truth.T_a_b, crb);
    ignored_stats.Add(without.T_a_b, without.cov, truth.T_a_b, crb);
  }
  std::printf("Correlated motions, joint:   RMSE/sqrt(CRB) |xi| %.3f, 6D %.3f, NEES %.2f\n",
              joint_stats.RatioXi(), joint_stats.Ratio6(), joint_stats.Nees());
  std::printf("Correlated motions, ignored: RMSE/sqrt(CRB) |xi| %.3f, 6D %.3f, NEES %.2f\n",
              ignored_stats.RatioXi(), ignored_stats.Ratio6(), ignored_stats.Nees());
  EXPECT_NEAR(joint_stats.Ratio6(), 1.0, 0.10);
  EXPECT_NEAR(joint_stats.Nees(), 6.0, 1.0);
  EXPECT_GT(ignored_stats.Ratio6(), 1.2);
  EXPECT_GT(std::abs(ignored_stats.Nees() - 6.0), 2.0);
}

}  // namespace
}  // namespace rigcal
