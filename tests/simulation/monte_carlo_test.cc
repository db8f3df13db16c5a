// The Monte Carlo reproduces what must hold of the paper's Fig. 4 (issue 8's acceptance), with
// reduced trial counts and fixed seeds. Monte Carlo error: with N trials the relative standard
// error of an RMSE is about 1/sqrt(2N) (Gaussian errors): 2.2% for N = 1000, so the 10% margin
// to the Cramer-Rao bound is 4.5 standard errors; comparisons between two models use 3
// combined standard errors. Each test prints its figures.
#include "rigcal/simulation/monte_carlo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<double> Degrees(std::initializer_list<double> deg) {
  std::vector<double> out;
  for (double d : deg) out.push_back(d * kDeg);
  return out;
}

void Print(const SimulationResult& r, const char* title) {
  std::printf("%s (%d trials per theta, %.1f s wall on %d threads)\n", title, r.options.trials,
              r.wall_seconds, r.threads_used);
  std::printf("%6s | %-25s | %-25s | %-25s\n", "theta", "A: RMSE sqrtCRB TableI", "B", "C");
  for (size_t i = 0; i < r.options.thetas.size(); ++i) {
    std::printf("%6.0f", r.options.thetas[i] / kDeg);
    for (MlModel m : r.options.models) {
      const SimulationRow& row = r.Row(static_cast<int>(i), m);
      std::printf(" | %7.3f %7.3f %8.3f ", 1e3 * row.rmse_xi_norm, 1e3 * row.sqrt_crb_xi_norm,
                  1e3 * row.table1_mean_sigma_xi_norm);
    }
    std::printf("\n");
  }
}

// Random rotation axes, 1000 trials at the reference angles (plus 5 degrees).
class RandomAxesSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SimulationOptions o;
    o.thetas = Degrees({5, 10, 30, 60, 90, 120, 150, 180});
    o.trials = 1000;
    o.seed = 8;
    o.threads = 2;
    result_ = std::make_unique<SimulationResult>(RunSimulation(o));
    Print(*result_, "random axes");
  }
  static void TearDownTestSuite() { result_.reset(); }

  static double Rmse(int i, MlModel m) { return result_->Row(i, m).rmse_xi_norm; }
  static double Se(int i, MlModel m) {  // standard error of the RMSE
    return Rmse(i, m) / std::sqrt(2.0 * result_->options.trials);
  }
  static int Count() { return static_cast<int>(result_->options.thetas.size()); }
  static double Theta(int i) { return result_->options.thetas[i]; }

  static std::unique_ptr<SimulationResult> result_;
};

std::unique_ptr<SimulationResult> RandomAxesSweep::result_;

TEST_F(RandomAxesSweep, NoFailures) {
  for (const SimulationRow& row : result_->rows) {
    EXPECT_EQ(row.failed, 0) << MlModelName(row.model) << " " << row.theta / kDeg;
    EXPECT_LE(row.mean_iterations, 6.0);
  }
}

TEST_F(RandomAxesSweep, ModelAIsFlat) {
  double lo = INFINITY, hi = 0.0;
  for (int i = 0; i < Count(); ++i) {
    lo = std::min(lo, Rmse(i, MlModel::kA));
    hi = std::max(hi, Rmse(i, MlModel::kA));
  }
  std::printf("Model A max/min RMSE = %.3f\n", hi / lo);
  EXPECT_LE(hi / lo, 1.3);
}

TEST_F(RandomAxesSweep, ModelCDecreasesAndBeatsAFrom90Degrees) {
  for (int i = 1; i < Count(); ++i) {
    // Decreasing within Monte Carlo noise; its bound strictly.
    EXPECT_LT(
        Rmse(i, MlModel::kC),
        Rmse(i - 1, MlModel::kC) + 3.0 * std::hypot(Se(i, MlModel::kC), Se(i - 1, MlModel::kC)))
        << Theta(i) / kDeg;
    EXPECT_LT(result_->Row(i, MlModel::kC).sqrt_crb_xi_norm,
              result_->Row(i - 1, MlModel::kC).sqrt_crb_xi_norm)
        << Theta(i) / kDeg;
  }
  for (int i = 0; i < Count(); ++i) {
    if (Theta(i) < 89.0 * kDeg) continue;
    EXPECT_LT(Rmse(i, MlModel::kC), Rmse(i, MlModel::kA)) << Theta(i) / kDeg;
  }
  const int last = Count() - 1;
  ASSERT_NEAR(Theta(last), M_PI, 1e-12);
  const double ratio = Rmse(last, MlModel::kC) / Rmse(last, MlModel::kA);
  std::printf("C/A at 180 deg = %.3f\n", ratio);
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 0.7);
}

TEST_F(RandomAxesSweep, ModelBNeverBeatsAAndDegeneratesTowardsZero) {
  for (int i = 0; i < Count(); ++i) {
    EXPECT_GT(Rmse(i, MlModel::kB),
              Rmse(i, MlModel::kA) - 3.0 * std::hypot(Se(i, MlModel::kB), Se(i, MlModel::kA)))
        << Theta(i) / kDeg;
  }
  // theta = 5, 10, 30 degrees: B grows like 1/theta towards 0 and is far worse than A.
  EXPECT_GT(Rmse(0, MlModel::kB), 1.5 * Rmse(1, MlModel::kB));
  EXPECT_GT(Rmse(1, MlModel::kB), 2.0 * Rmse(2, MlModel::kB));
  EXPECT_GT(Rmse(1, MlModel::kB), 5.0 * Rmse(1, MlModel::kA));
  EXPECT_GT(result_->Row(0, MlModel::kB).weak, result_->options.trials / 2);
}

TEST_F(RandomAxesSweep, EveryModelWithinTenPercentOfItsBoundFrom10Degrees) {
  for (const SimulationRow& row : result_->rows) {
    if (row.theta < 9.9 * kDeg) continue;
    EXPECT_NEAR(row.rmse_xi_norm / row.sqrt_crb_xi_norm, 1.0, 0.10)
        << MlModelName(row.model) << " " << row.theta / kDeg;
    // The full translation and rotation errors also sit at their bounds.
    EXPECT_NEAR(row.rmse_translation / row.sqrt_crb_translation, 1.0, 0.10)
        << MlModelName(row.model) << " " << row.theta / kDeg;
    EXPECT_NEAR(row.rmse_rotation / row.sqrt_crb_rotation, 1.0, 0.10)
        << MlModelName(row.model) << " " << row.theta / kDeg;
  }
}

TEST_F(RandomAxesSweep, TableIPredictionInCsv) {
  const std::string csv = SimulationCsv(*result_);
  EXPECT_NE(csv.find("table1_sigma_xi_norm_m"), std::string::npos);
  EXPECT_NE(csv.find("table1_mean_sigma_xi_norm_m"), std::string::npos);
  EXPECT_NE(csv.find("sqrt_crb_xi_norm_m"), std::string::npos);
  for (const SimulationRow& row : result_->rows) {
    const bool b_at_180 = row.model == MlModel::kB && std::abs(row.theta - M_PI) < 1e-9;
    // Eq. 43 is infinite at theta = 180 deg (its second degeneration zone); finite elsewhere.
    EXPECT_EQ(std::isfinite(row.table1_sigma_xi_norm), !b_at_180);
    EXPECT_EQ(std::isfinite(row.table1_mean_sigma_xi_norm), !b_at_180);
    if (!b_at_180) {
      EXPECT_GT(row.table1_mean_sigma_xi_norm, 0.0);
      // PredictModelX (the product's reading) and the simulator's own mean reading agree.
      EXPECT_NEAR(row.table1_sigma_xi_norm / row.table1_mean_sigma_xi_norm, 1.0, 1e-6);
    }
  }
  // Eq. 21 drops the direction noise: with isotropic noise it is sqrt(3) too low (README, "rigcal simulate").
  const double a = result_->Row(4, MlModel::kA).sqrt_crb_xi_norm /
                   result_->Row(4, MlModel::kA).table1_mean_sigma_xi_norm;
  EXPECT_NEAR(a, std::sqrt(3.0), 0.1);
}

// Axes perpendicular to xi: the paper's Fig. 4 claims come back (README, "rigcal simulate").
TEST(PerpendicularAxes, ReproducesThePapersClaims) {
  SimulationOptions o;
  o.scenario.axes = RotationAxes::kPerpendicular;
  o.thetas = Degrees({30, 50, 70, 120, 170, 180});
  o.trials = 300;
  o.seed = 9;
  o.threads = 2;
  const SimulationResult r = RunSimulation(o);
  Print(r, "perpendicular axes");
  const auto rmse = [&](int i, MlModel m) { return r.Row(i, m).rmse_xi_norm; };
  EXPECT_GT(rmse(1, MlModel::kC), rmse(1, MlModel::kA));  // 50 deg: A better
  EXPECT_LT(rmse(2, MlModel::kC), rmse(2, MlModel::kA));  // 70 deg: C better
  const double c_over_a = rmse(5, MlModel::kC) / rmse(5, MlModel::kA);
  const double crb_c_over_a =
      r.Row(5, MlModel::kC).sqrt_crb_xi_norm / r.Row(5, MlModel::kA).sqrt_crb_xi_norm;
  std::printf("perpendicular: C/A at 180 deg = %.3f (bounds %.3f)\n", c_over_a, crb_c_over_a);
  EXPECT_NEAR(crb_c_over_a, 0.5, 0.05);
  EXPECT_NEAR(c_over_a, 0.5, 0.1);
  // Model B's second degeneration zone: xi unobservable at 180 deg (R xi = -xi for every pose).
  EXPECT_FALSE(std::isfinite(r.Row(5, MlModel::kB).sqrt_crb_xi_norm));
  EXPECT_GT(r.Row(5, MlModel::kB).weak, o.trials / 2);  // flagged at the estimate
  EXPECT_GT(r.Row(5, MlModel::kB).failed, 0);           // LM does not converge on the flat cost
  EXPECT_GT(r.Row(4, MlModel::kB).sqrt_crb_xi_norm, 3.0 * r.Row(3, MlModel::kB).sqrt_crb_xi_norm);
  EXPECT_GT(rmse(4, MlModel::kB), 3.0 * rmse(4, MlModel::kA));
  for (int i = 0; i < 5; ++i) {
    for (MlModel m : o.models) {
      EXPECT_NEAR(r.Row(i, m).rmse_xi_norm / r.Row(i, m).sqrt_crb_xi_norm, 1.0, 0.15)
          << MlModelName(m) << " " << o.thetas[i] / kDeg;
    }
  }
}

TEST(Determinism, SameCsvForAnyThreadCount) {
  SimulationOptions o;
  o.thetas = Degrees({20, 180});
  o.trials = 15;
  o.seed = 123;
  o.threads = 1;
  const std::string one = SimulationCsv(RunSimulation(o));
  o.threads = 2;
  const std::string two = SimulationCsv(RunSimulation(o));
  o.threads = 3;
  const std::string three = SimulationCsv(RunSimulation(o));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  // A model's results do not depend on which other models run.
  o.models = {MlModel::kC};
  const SimulationResult c_only = RunSimulation(o);
  o.models = {MlModel::kA, MlModel::kB, MlModel::kC};
  const SimulationResult all = RunSimulation(o);
  EXPECT_EQ(c_only.Row(1, MlModel::kC).rmse_xi_norm, all.Row(1, MlModel::kC).rmse_xi_norm);
  // Another seed gives other numbers.
  o.seed = 124;
  EXPECT_NE(SimulationCsv(RunSimulation(o)), one);
}

TEST(Options, CheckNamesTheField) {
  SimulationOptions o;
  o.trials = 0;
  EXPECT_THROW(RunSimulation(o), CheckError);
  o = SimulationOptions();
  o.thetas = {4.0};
  EXPECT_THROW(o.Check(), CheckError);
  o = SimulationOptions();
  o.models = {MlModel::kA, MlModel::kA};
  EXPECT_THROW(o.Check(), CheckError);
  EXPECT_EQ(SimulationOptions::DefaultThetas().size(), 19u);
}

TEST(ClosedFormInit, SameRmseAsTruthInit) {
  SimulationOptions o;
  o.thetas = Degrees({20, 120});
  o.trials = 30;
  o.threads = 2;
  const SimulationResult truth = RunSimulation(o);
  o.init = SimulationInit::kClosedForm;
  const SimulationResult cf = RunSimulation(o);
  for (size_t i = 0; i < truth.rows.size(); ++i) {
    EXPECT_NEAR(cf.rows[i].rmse_xi_norm, truth.rows[i].rmse_xi_norm,
                1e-3 * truth.rows[i].rmse_xi_norm);
    EXPECT_EQ(cf.rows[i].failed, 0);
  }
}

}  // namespace
}  // namespace rigcal
