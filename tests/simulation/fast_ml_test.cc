// The Monte Carlo's lean ML solver against rigcal's estimators: same estimate, same bounds.
#include "rigcal/simulation/fast_ml.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_xb.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/simulation/paper_scenario.h"

namespace rigcal {
namespace {

TEST(FastMl, LeftJacobianInverseMatchesFiniteDifferences) {
  Random rng(3);
  for (double scale : {1e-4, 0.3, 2.5}) {
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi(i) = rng.Normal();
    xi.head<3>() *= scale / xi.head<3>().norm();
    // J_l^-1 = d Log(Exp(d) Exp(xi)) / d d at d = 0.
    Matrix6d numeric;
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vector6d d = Vector6d::Zero();
      d(j) = h;
      numeric.col(j) = (LogSE3(ExpSE3(d) * ExpSE3(xi)) - LogSE3(ExpSE3(-d) * ExpSE3(xi))) / (2 * h);
    }
    EXPECT_LT((LeftJacobianInverseSE3(xi) - numeric).norm(), 1e-7) << scale;
  }
}

struct Case {
  MlModel model;
  double theta_deg;
  RotationAxes axes;
};

// Estimates of the product's estimator (ML, Gaussian loss, no outlier test) and the lean
// solver, from the truth and from the closed form, on the same noisy data.
TEST(FastMl, SameEstimateAndBoundAsRigcalEstimators) {
  const Case cases[] = {{MlModel::kA, 30, RotationAxes::kRandom},
                        {MlModel::kA, 150, RotationAxes::kPerpendicular},
                        {MlModel::kB, 20, RotationAxes::kRandom},
                        {MlModel::kB, 120, RotationAxes::kPerpendicular},
                        {MlModel::kC, 10, RotationAxes::kRandom},
                        {MlModel::kC, 180, RotationAxes::kRandom},
                        {MlModel::kC, 90, RotationAxes::kPerpendicular}};
  Random rng(77);
  EstimatorOptions eo;
  eo.reject_outliers = false;
  eo.compute_covariance = true;
  for (const Case& c : cases) {
    PaperScenario s;
    s.theta = c.theta_deg * M_PI / 180.0;
    s.count = 30;
    s.axes = c.axes;
    const PaperTruth truth = MakePaperTruth(s, rng);
    FastMlProblem problem, clean;
    EstimationResult ref;
    Matrix6d crb_ref;
    if (c.model == MlModel::kC) {
      const auto motions = MakeModelCMotions(truth, s, &rng);
      problem = MakeFastMlProblem(motions);
      clean = MakeFastMlProblem(MakeModelCMotions(truth, s, nullptr));
      ref = EstimateModelC(motions, eo);
      crb_ref = CramerRaoBoundModelC(truth.T_a_b, MakeModelCMotions(truth, s, nullptr));
    } else {
      const auto pairs = c.model == MlModel::kA ? MakeModelAPairs(truth, s, &rng)
                                                : MakeModelBPairs(truth, s, &rng);
      problem = MakeFastMlProblem(c.model, pairs);
      clean =
          MakeFastMlProblem(c.model, c.model == MlModel::kA ? MakeModelAPairs(truth, s, nullptr)
                                                            : MakeModelBPairs(truth, s, nullptr));
      ref = c.model == MlModel::kA ? EstimateModelA(pairs, eo) : EstimateModelB(pairs, eo);
      // The product's bound takes the a poses as the truth: give it the noise-free ones.
      const auto clean_pairs = c.model == MlModel::kA ? MakeModelAPairs(truth, s, nullptr)
                                                      : MakeModelBPairs(truth, s, nullptr);
      crb_ref = c.model == MlModel::kA
                    ? CramerRaoBoundModelA(truth.T_a_b, clean_pairs)
                    : CramerRaoBoundModelB(truth.T_a_b, truth.T_w_v, clean_pairs);
    }
    const std::string what = std::string("Model ") + MlModelName(c.model) + " theta " +
                             std::to_string(c.theta_deg) + " " + RotationAxesName(c.axes);
    ASSERT_EQ(ref.status, EstimationStatus::kOk) << what << ": " << ref.message;
    const FastMlResult from_truth = SolveFastMl(problem, truth.T_a_b, truth.T_w_v);
    Rigid3 x0, y0;
    ASSERT_TRUE(FastMlClosedForm(problem, &x0, &y0)) << what;
    const FastMlResult from_cf = SolveFastMl(problem, x0, y0);
    for (const FastMlResult* r : {&from_truth, &from_cf}) {
      ASSERT_TRUE(r->converged) << what;
      EXPECT_LE(r->iterations, 8) << what;
      // The estimates agree to a small fraction of their standard deviation.
      EXPECT_LT(TranslationDistance(r->T_a_b, ref.T_a_b), 1e-3 * ref.sigma_xi_norm) << what;
      EXPECT_LT(RotationDistance(r->T_a_b, ref.T_a_b),
                1e-3 * std::sqrt(ref.cov.topLeftCorner<3, 3>().trace()))
          << what;
      EXPECT_NEAR(r->final_cost, ref.chi2, 1e-6 * ref.chi2) << what;
      EXPECT_LT((r->cov.topLeftCorner<6, 6>() - ref.cov).norm(), 1e-4 * ref.cov.norm()) << what;
      EXPECT_FALSE(r->unobservable) << what;
    }
    const Matrix6d crb = FastCramerRaoBound(clean, truth.T_a_b, truth.T_w_v);
    EXPECT_LT((crb - crb_ref).norm(), 1e-9 * crb_ref.norm()) << what;
  }
}

TEST(FastMl, FlagsTheDegenerateCases) {
  Random rng(5);
  PaperScenario s;
  s.count = 20;
  // Model C without rotation: xi unobservable.
  s.theta = 0.0;
  PaperTruth truth = MakePaperTruth(s, rng);
  FastMlResult r =
      SolveFastMl(MakeFastMlProblem(MakeModelCMotions(truth, s, &rng)), truth.T_a_b, Rigid3());
  EXPECT_TRUE(r.unobservable);
  EXPECT_FALSE(FastCramerRaoBound(MakeFastMlProblem(MakeModelCMotions(truth, s, nullptr)),
                                  truth.T_a_b, Rigid3())
                   .allFinite());
  // Model B at theta = 180 deg about axes perpendicular to xi: R xi = -xi for every pose.
  s.theta = M_PI;
  s.axes = RotationAxes::kPerpendicular;
  truth = MakePaperTruth(s, rng);
  EXPECT_FALSE(
      FastCramerRaoBound(MakeFastMlProblem(MlModel::kB, MakeModelBPairs(truth, s, nullptr)),
                         truth.T_a_b, truth.T_w_v)
          .allFinite());
  // Model C at 5 degrees: weak, not unobservable.
  s.theta = 5.0 * M_PI / 180.0;
  s.axes = RotationAxes::kRandom;
  truth = MakePaperTruth(s, rng);
  r = SolveFastMl(MakeFastMlProblem(MakeModelCMotions(truth, s, &rng)), truth.T_a_b, Rigid3());
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.weak);
  EXPECT_FALSE(r.unobservable);
}

}  // namespace
}  // namespace rigcal
