// Closed-form solvers: exact on noise-free data for rotations up to 180 degrees, and close to
// the truth under the paper's noise (in particular Park-Martin near theta = pi, where the sign
// of Log's axis flips under noise and OpenCV 4.6's quaternion-based methods fail).
#include <gtest/gtest.h>

#include "monte_carlo_stats.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/estimation/solvers/solve_ax_b.h"
#include "rigcal/estimation/solvers/solve_ax_xb_park_martin.h"
#include "rigcal/estimation/solvers/solve_ax_yb_shah.h"

namespace rigcal {
namespace {


struct Split {
  std::vector<Rigid3> a, b;
};

template <typename Pairs>
Split SplitPoses(const Pairs& pairs) {
  Split s;
  for (const auto& p : pairs) {
    s.a.push_back(p.a.pose);
    s.b.push_back(p.b.pose);
  }
  return s;
}

const double kThetasDeg[] = {1.0, 10.0, 45.0, 90.0, 135.0, 170.0, 179.9, 180.0};

TEST(SolveAxB, ExactOnNoiseFreeData) {
  Random rng(800);
  for (double deg : kThetasDeg) {
    PaperScenario setup;
    setup.theta = deg * M_PI / 180.0;
    setup.count = 10;
    const auto truth = MakePaperTruth(setup, rng);
    const Split s = SplitPoses(MakeModelAPairs(truth, setup, nullptr));
    std::vector<Rigid3> x;
    ASSERT_EQ(SolveAxB(s.a, s.b, &x), 1);
    EXPECT_LT(RotationDistance(x[0], truth.T_a_b), 1e-12) << deg;
    EXPECT_LT(TranslationDistance(x[0], truth.T_a_b), 1e-12) << deg;
  }
  std::vector<Rigid3> x;
  EXPECT_EQ(SolveAxB({}, {}, &x), 0);
}

TEST(SolveAxYbShah, ExactOnNoiseFreeData) {
  Random rng(801);
  for (double deg : kThetasDeg) {
    PaperScenario setup;
    setup.theta = deg * M_PI / 180.0;
    setup.count = 10;
    const auto truth = MakePaperTruth(setup, rng);
    const Split s = SplitPoses(MakeModelBPairs(truth, setup, nullptr));
    std::vector<Rigid3> x, y;
    ASSERT_EQ(SolveAxYbShah(s.a, s.b, &x, &y), 1);
    EXPECT_LT(RotationDistance(x[0], truth.T_a_b), 1e-10) << deg;
    EXPECT_LT(TranslationDistance(x[0], truth.T_a_b), 1e-9) << deg;
    EXPECT_LT(RotationDistance(y[0], truth.T_w_v), 1e-10) << deg;
    EXPECT_LT(TranslationDistance(y[0], truth.T_w_v), 1e-9) << deg;
  }
}

TEST(SolveAxXbParkMartin, ExactOnNoiseFreeDataUpTo180Degrees) {
  Random rng(802);
  for (double deg : kThetasDeg) {
    PaperScenario setup;
    setup.theta = deg * M_PI / 180.0;
    setup.count = 10;
    const auto truth = MakePaperTruth(setup, rng);
    const Split s = SplitPoses(MakeModelCMotions(truth, setup, nullptr));
    std::vector<Rigid3> x;
    ASSERT_EQ(SolveAxXbParkMartin(s.a, s.b, &x), 1);
    EXPECT_LT(RotationDistance(x[0], truth.T_a_b), 1e-10) << deg;
    EXPECT_LT(TranslationDistance(x[0], truth.T_a_b), 1e-9) << deg;
  }
}

TEST(SolveAxXbParkMartin, HandlesAxisSignFlipsNearPiUnderNoise) {
  // At theta = 180 deg about half of the noisy Log(R_A), Log(R_B) come out with opposite
  // axis signs; without the disambiguation the Procrustes rotation is garbage.
  Random rng(803);
  for (double deg : {175.0, 179.0, 180.0}) {
    PaperScenario setup;
    setup.theta = deg * M_PI / 180.0;
    setup.count = 50;
    for (int trial = 0; trial < 10; ++trial) {
      const auto truth = MakePaperTruth(setup, rng);
      const Split s = SplitPoses(MakeModelCMotions(truth, setup, &rng));
      std::vector<Rigid3> x;
      ASSERT_EQ(SolveAxXbParkMartin(s.a, s.b, &x), 1);
      EXPECT_LT(RotationDistance(x[0], truth.T_a_b), 2e-3) << deg;
      EXPECT_LT(TranslationDistance(x[0], truth.T_a_b), 2e-2) << deg;
    }
  }
}

TEST(SolveAxYbShah, CloseToTruthUnderNoise) {
  Random rng(804);
  PaperScenario setup;
  setup.theta = 1.0;
  setup.count = 50;
  for (int trial = 0; trial < 10; ++trial) {
    const auto truth = MakePaperTruth(setup, rng);
    const Split s = SplitPoses(MakeModelBPairs(truth, setup, &rng));
    std::vector<Rigid3> x, y;
    ASSERT_EQ(SolveAxYbShah(s.a, s.b, &x, &y), 1);
    EXPECT_LT(RotationDistance(x[0], truth.T_a_b), 2e-3);
    EXPECT_LT(TranslationDistance(x[0], truth.T_a_b), 5e-2);
  }
}

}  // namespace
}  // namespace rigcal
