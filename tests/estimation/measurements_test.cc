// MotionsFromPoses: motions and their (joint) covariances against sampling.
#include "rigcal/data/measurements.h"

#include <gtest/gtest.h>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"

namespace rigcal {
namespace {

TEST(MotionsFromPoses, JointCovarianceMatchesSampling) {
  Random rng(1000);
  PaperScenario setup;
  setup.count = 4;
  setup.sigma_rot = 0.01;
  setup.sigma_trans = 0.05;
  const auto truth = MakePaperTruth(setup, rng);
  const auto poses = MakeModelBPairs(truth, setup, nullptr);
  for (MotionGraph graph : {MotionGraph::kConsecutive, MotionGraph::kStar}) {
    MotionJointCovariance joint;
    const auto motions = MotionsFromPoses(poses, graph, &joint);
    ASSERT_EQ(motions.size(), 3u);
    ASSERT_EQ(joint.a.rows(), 18);
    EXPECT_EQ(motions[2].to, 3);
    EXPECT_EQ(motions[2].from, graph == MotionGraph::kConsecutive ? 2 : 0);
    const int samples = 20000;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(18, 18);
    for (int s = 0; s < samples; ++s) {
      const auto noisy = MakeModelBPairs(truth, setup, &rng);
      const auto noisy_motions = MotionsFromPoses(noisy, graph);
      Eigen::VectorXd e(18);
      for (int k = 0; k < 3; ++k) {
        e.segment<6>(6 * k) = LogSE3(noisy_motions[k].a.pose * motions[k].a.pose.Inverse());
      }
      sum += e * e.transpose();
    }
    const Eigen::MatrixXd sampled = sum / samples;
    EXPECT_LT((sampled - joint.a).norm(), 0.05 * joint.a.norm());
    EXPECT_LT((joint.a.block<6, 6>(0, 0) - motions[0].a.cov).norm(), 1e-12);
  }
  EXPECT_TRUE(MotionsFromPoses({poses[0]}, MotionGraph::kStar).empty());
}

}  // namespace
}  // namespace rigcal
