// Model C with an unknown scale (camera b from monocular visual odometry, model_ax_xb_scaled.h).
// Data: X with |xi| = 0.3 m; camera a's motions rotate 20-60 degrees about uniformly random
// axes and translate 0.5 m in a random direction; camera b's motions are S^-1(X^-1 M_a X) in
// VO units (s metres per VO unit). Noise: a left perturbation per motion with a full 6x6
// covariance of 1 mrad / 1 mm per axis (metric-equivalent; camera b's is given in VO units,
// translation sigma 1 mm / s). Fixed seeds; each Monte Carlo test prints its figures.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

#include "monte_carlo_stats.h"
#include "rigcal/estimation/cost_functions/ax_xb_scaled_residual.h"
#include "rigcal/estimation/model_ax_xb_scaled.h"
#include "rigcal/estimation/solvers/solve_ax_xb_scaled.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/simulation/paper_scenario.h"
#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Processor time since `start` (the machine's other load does not count).
double CpuSeconds(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

struct ScaledScenario {
  int count = 30;
  double min_angle = 20.0 * kDeg;
  double max_angle = 60.0 * kDeg;
  double t_norm = 0.5;        // |t_a|, m
  double xi_norm = 0.3;       // |xi|, m
  double scale = 0.25;        // m per VO unit
  double sigma_rot = 1e-3;    // rad
  double sigma_trans = 1e-3;  // m (metric-equivalent)
};

// S^-1(M) = (R, t / s).
Rigid3 Unscale(const Rigid3& m, double s) {
  return Rigid3(m.rotation, Eigen::Vector3d(m.translation / s));
}

// A full (correlated) covariance with the given per-axis sigmas: A A^T, A = diag(sigma)(I + G/4).
Matrix6d RandomCovariance(double sigma_rot, double sigma_trans, Random& rng) {
  Matrix6d g;
  for (int i = 0; i < 36; ++i) g(i) = rng.Normal(0.25);
  Vector6d d;
  d << sigma_rot, sigma_rot, sigma_rot, sigma_trans, sigma_trans, sigma_trans;
  const Matrix6d a = d.asDiagonal() * (Matrix6d::Identity() + g);
  return a * a.transpose();
}

// Camera b's covariance in VO units from its metric-equivalent one: D^-1 C D^-1, D = diag(I, sI).
Matrix6d ToVoUnits(const Matrix6d& metric, double s) {
  Vector6d d;
  d << 1.0, 1.0, 1.0, 1.0 / s, 1.0 / s, 1.0 / s;
  return d.asDiagonal() * metric * d.asDiagonal();
}

Rigid3 RandomExtrinsics(const ScaledScenario& sc, Random& rng) {
  return Rigid3(ExpSO3(rng.Uniform(0.0, M_PI) * RandomUnitVector(rng)),
                Eigen::Vector3d(sc.xi_norm * RandomUnitVector(rng)));
}

Rigid3 RandomMotion(const ScaledScenario& sc, Random& rng) {
  return Rigid3(ExpSO3(rng.Uniform(sc.min_angle, sc.max_angle) * RandomUnitVector(rng)),
                Eigen::Vector3d(sc.t_norm * RandomUnitVector(rng)));
}

// Measured motion pairs of the true camera-a motions `truth_a`; noise-free if `noise` is null.
std::vector<MotionPair> Measure(const Rigid3& x, double s, const std::vector<Rigid3>& truth_a,
                                const ScaledScenario& sc, Random& rng, Random* noise) {
  std::vector<MotionPair> motions;
  for (size_t k = 0; k < truth_a.size(); ++k) {
    const Matrix6d ca = RandomCovariance(sc.sigma_rot, sc.sigma_trans, rng);
    const Matrix6d cb = ToVoUnits(RandomCovariance(sc.sigma_rot, sc.sigma_trans, rng), s);
    const Rigid3 mb = Unscale(x.Inverse() * truth_a[k] * x, s);
    MotionPair m;
    m.a = {noise != nullptr ? PerturbLeft(truth_a[k], ca, *noise) : truth_a[k], ca};
    m.b = {noise != nullptr ? PerturbLeft(mb, cb, *noise) : mb, cb};
    m.from = 0;
    m.to = static_cast<int>(k) + 1;
    motions.push_back(m);
  }
  return motions;
}

// Error vector [LogSE3(est truth^-1); s_est - s].
Eigen::Matrix<double, 7, 1> Error7(const ScaledEstimationResult& r, const Rigid3& x, double s) {
  Eigen::Matrix<double, 7, 1> e;
  e.head<6>() = LogSE3(r.result.T_a_b * x.Inverse());
  e(6) = r.scale - s;
  return e;
}

bool Mentions(const ObservabilityDiagnosis& d, const std::string& text) {
  for (const auto& s : d.directions) {
    if (s.find(text) != std::string::npos) return true;
  }
  return false;
}

// Accumulates the Monte Carlo figures of the scaled estimator.
struct ScaleStats {
  testing::MonteCarloStats x;  // T_a_b: |xi| and 6D ratios, NEES on the 6x6 block
  double sum_nees7 = 0.0;
  double sum_sq_scale = 0.0, sum_crb_scale = 0.0;
  int trials = 0;
  void Add(const ScaledEstimationResult& r, const Rigid3& truth, double s, const Matrix7d& crb) {
    ++trials;
    x.Add(r.result.T_a_b, r.result.cov, truth, crb.topLeftCorner<6, 6>());
    const Eigen::Matrix<double, 7, 1> e = Error7(r, truth, s);
    sum_nees7 += e.dot(r.cov_with_scale.ldlt().solve(e));
    sum_sq_scale += e(6) * e(6);
    sum_crb_scale += crb(6, 6);
  }
  double Nees7() const { return sum_nees7 / trials; }
  double RatioScale() const { return std::sqrt(sum_sq_scale / sum_crb_scale); }
  void Print(const char* name, double seconds) const {
    std::printf(
        "%s: %d trials; NEES7 %.2f, NEES6 %.2f; RMSE/sqrt(CRB) s %.3f, |xi| %.3f, 6D %.3f; "
        "RMSE s %.3e m/VO; NEES6 with the CRB %.2f; %.2f ms CPU per estimate\n",
        name, trials, Nees7(), x.Nees(), RatioScale(), x.RatioXi(), x.Ratio6(),
        std::sqrt(sum_sq_scale / trials), x.NeesCrb(), 1e3 * seconds / trials);
  }
};

TEST(AxXbScaledResidual, ValueAndGradients) {
  Random rng(900);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3 x = testing::RandomRigid3(rng, 3.0, 1.0), m = testing::RandomRigid3(rng, 3.0, 5.0);
    const double s = rng.Uniform(0.1, 10.0);
    Vector6d na, nb;
    for (int i = 0; i < 6; ++i) {
      na(i) = rng.Normal(0.1);
      nb(i) = rng.Normal(0.1);
    }
    const Rigid3 ma = ExpSE3(na) * m;
    const Rigid3 mb = ExpSE3(nb) * Unscale(x.Inverse() * m * x, s);
    const Matrix6d la = RandomCovariance(0.5, 0.7, rng).llt().matrixL().solve(Matrix6d::Identity());
    const Matrix6d lb = RandomCovariance(0.3, 0.9, rng).llt().matrixL().solve(Matrix6d::Identity());
    std::unique_ptr<ceres::CostFunction> cost(AxXbScaledResidual::Create(ma, mb, la, lb));
    const auto bx = PackRigid3(x), bm = PackRigid3(m);
    const double u = std::log(s);
    const double* params[3] = {bx.data(), &u, bm.data()};
    Eigen::Matrix<double, 12, 1> r;
    ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
    EXPECT_LT((r.head<6>() - la * LogSE3(ma * m.Inverse())).norm(), 1e-10);
    EXPECT_LT((r.tail<6>() - lb * LogSE3(mb * Unscale(x.Inverse() * m * x, s).Inverse())).norm(),
              1e-10);
    Se3LeftManifold se3;
    const std::vector<const ceres::Manifold*> manifolds = {&se3, nullptr, &se3};
    ceres::NumericDiffOptions nd;
    ceres::GradientChecker checker(cost.get(), &manifolds, nd);
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(params, 1e-6, &results)) << results.error_log;
  }
}

TEST(ModelCWithScale, NoiseFreeRecoversTruth) {
  Random rng(901);
  for (double angle_deg : {20.0, 60.0, 120.0, 179.0}) {
    for (double s : {0.01, 0.25, 37.0}) {
      ScaledScenario sc;
      sc.min_angle = sc.max_angle = angle_deg * kDeg;
      sc.scale = s;
      const Rigid3 x = RandomExtrinsics(sc, rng);
      std::vector<Rigid3> truth_a;
      for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
      const auto motions = Measure(x, s, truth_a, sc, rng, nullptr);
      std::vector<Rigid3> ma, mb, cf;
      std::vector<double> cf_scale;
      for (const auto& m : motions) {
        ma.push_back(m.a.pose);
        mb.push_back(m.b.pose);
      }
      ASSERT_EQ(SolveAxXbScaled(ma, mb, &cf, &cf_scale), 1);
      EXPECT_LT(RotationDistance(cf[0], x), 1e-9) << angle_deg << " " << s;
      EXPECT_LT(TranslationDistance(cf[0], x), 1e-9) << angle_deg << " " << s;
      EXPECT_LT(std::abs(cf_scale[0] / s - 1.0), 1e-9) << angle_deg << " " << s;
      const ScaledEstimationResult r = EstimateModelCWithScale(motions);
      ASSERT_EQ(r.result.status, EstimationStatus::kOk) << r.result.message;
      EXPECT_LT(RotationDistance(r.result.T_a_b, x), 1e-9) << angle_deg << " " << s;
      EXPECT_LT(TranslationDistance(r.result.T_a_b, x), 1e-9) << angle_deg << " " << s;
      EXPECT_LT(std::abs(r.scale / s - 1.0), 1e-9) << angle_deg << " " << s;
      EXPECT_LT(std::abs(r.scale_closed_form / s - 1.0), 1e-9);
      EXPECT_LT(r.result.chi2, 1e-12);
      EXPECT_EQ(r.result.dof, 6 * sc.count - 7);
      EXPECT_EQ(r.result.observability.eigenvalues.size(), 7);
      EXPECT_LT((r.cov_with_scale.topLeftCorner<6, 6>() - r.result.cov).norm(),
                1e-9 * r.result.cov.norm());
    }
  }
}

// Runs `trials` Monte Carlo trials; every estimate must be usable and its scale positive.
ScaleStats RunMonteCarlo(const ScaledScenario& sc, int trials, uint64_t seed, double* seconds) {
  Random rng(seed);
  ScaleStats stats;
  double time = 0.0;
  for (int t = 0; t < trials; ++t) {
    const Rigid3 x = RandomExtrinsics(sc, rng);
    std::vector<Rigid3> truth_a;
    for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
    const auto motions = Measure(x, sc.scale, truth_a, sc, rng, &rng);
    std::vector<MotionPair> truth_motions = motions;
    for (int k = 0; k < sc.count; ++k) truth_motions[k].a.pose = truth_a[k];
    const std::clock_t start = std::clock();
    const ScaledEstimationResult r = EstimateModelCWithScale(motions);
    time += CpuSeconds(start);
    EXPECT_EQ(r.result.status, EstimationStatus::kOk) << r.result.message;
    if (!r.IsUsable()) continue;
    EXPECT_GT(r.scale, 0.0);
    stats.Add(r, x, sc.scale, CramerRaoBoundModelCWithScale(x, sc.scale, truth_motions));
  }
  *seconds = time;
  return stats;
}

TEST(ModelCWithScale, MaximumLikelihoodAttainsCramerRaoBound) {
  ScaledScenario sc;  // 30 motions, 20-60 degrees, 1 mrad / 1 mm, s = 0.25
  double seconds = 0.0;
  const ScaleStats f = RunMonteCarlo(sc, 500, 902, &seconds);
  f.Print("Model C with scale, 30 motions", seconds);
  ASSERT_EQ(f.trials, 500);
  EXPECT_NEAR(f.Nees7(), 7.0, 0.6);
  EXPECT_NEAR(f.x.Nees(), 6.0, 0.5);
  EXPECT_NEAR(f.RatioScale(), 1.0, 0.08);
  EXPECT_NEAR(f.x.RatioXi(), 1.0, 0.08);
  EXPECT_NEAR(f.x.Ratio6(), 1.0, 0.08);
}

TEST(ModelCWithScale, HundredMotionsFiguresAndRunTime) {
  ScaledScenario sc;
  sc.count = 100;
  sc.scale = 3.0;
  double seconds = 0.0;
  const ScaleStats f = RunMonteCarlo(sc, 150, 903, &seconds);
  f.Print("Model C with scale, 100 motions", seconds);
  ASSERT_EQ(f.trials, 150);
  EXPECT_NEAR(f.Nees7(), 7.0, 1.0);
  EXPECT_NEAR(f.RatioScale(), 1.0, 0.15);
  EXPECT_NEAR(f.x.RatioXi(), 1.0, 0.15);
}

TEST(ModelCWithScale, CovarianceEqualsCramerRaoBound) {
  Random rng(904);
  ScaledScenario sc;
  sc.count = 50;
  const Rigid3 x = RandomExtrinsics(sc, rng);
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
  const auto motions = Measure(x, sc.scale, truth_a, sc, rng, &rng);
  std::vector<MotionPair> truth_motions = motions;
  for (int k = 0; k < sc.count; ++k) truth_motions[k].a.pose = truth_a[k];
  const ScaledEstimationResult r = EstimateModelCWithScale(motions);
  ASSERT_EQ(r.result.status, EstimationStatus::kOk) << r.result.message;
  std::printf("%s\n", r.result.message.c_str());
  const Matrix7d crb = CramerRaoBoundModelCWithScale(x, sc.scale, truth_motions);
  // Compare in whitened form: sqrt(CRB)^-1 cov sqrt(CRB)^-T close to I.
  const Eigen::LLT<Matrix7d> llt(crb);
  Matrix7d w = r.cov_with_scale;
  llt.matrixL().solveInPlace(w);
  w.transposeInPlace();
  llt.matrixL().solveInPlace(w);
  EXPECT_LT((w - Matrix7d::Identity()).norm(), 0.05);
  EXPECT_NEAR(r.sigma_scale, std::sqrt(r.cov_with_scale(6, 6)), 1e-15);
  EXPECT_NEAR(r.result.chi2_per_dof, 1.0, 0.2);
  EXPECT_EQ(r.result.dof, 6 * 50 - 7);
  EXPECT_TRUE(r.result.rejected.empty());
  EXPECT_NE(r.result.message.find("Model C with scale:"), std::string::npos);
  EXPECT_NE(r.result.message.find("m per VO unit"), std::string::npos);
  // The closed form alone reports the inverse Fisher information at its estimate.
  EstimatorOptions closed;
  closed.maximum_likelihood = false;
  const ScaledEstimationResult c = EstimateModelCWithScale(motions, closed);
  ASSERT_EQ(c.result.status, EstimationStatus::kOk) << c.result.message;
  EXPECT_NEAR(c.sigma_scale / r.sigma_scale, 1.0, 0.05);
}

// Board odometry for camera a and VO poses for camera b (in VO units), motions between
// consecutive frames: neighbours share a pose, the joint covariances carry the correlations.
TEST(ModelCWithScale, CorrelatedConsecutiveMotions) {
  Random rng(905);
  ScaledScenario sc;
  sc.count = 21;  // poses -> 20 motions
  ScaleStats stats;
  double seconds = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3 x = RandomExtrinsics(sc, rng);
    const Rigid3 v_from_w = testing::RandomRigid3(rng, 3.0, 2.0);  // VO frame, metric
    std::vector<Rigid3> p_w_a = {testing::RandomRigid3(rng, 3.0, 1.0)};
    for (int i = 1; i < sc.count; ++i) p_w_a.push_back(p_w_a.back() * RandomMotion(sc, rng));
    std::vector<PosePair> poses;
    for (int i = 0; i < sc.count; ++i) {
      const Matrix6d ca = RandomCovariance(sc.sigma_rot, sc.sigma_trans, rng);
      const Matrix6d cb = ToVoUnits(RandomCovariance(sc.sigma_rot, sc.sigma_trans, rng), sc.scale);
      const Rigid3 p_v_b = Unscale(v_from_w * p_w_a[i] * x, sc.scale);
      poses.push_back({{PerturbLeft(p_w_a[i], ca, rng), ca}, {PerturbLeft(p_v_b, cb, rng), cb}, i});
    }
    MotionJointCovariance joint;
    const auto motions = MotionsFromPoses(poses, MotionGraph::kConsecutive, &joint);
    std::vector<MotionPair> truth_motions = motions;
    for (size_t k = 0; k < motions.size(); ++k) {
      truth_motions[k].a.pose = p_w_a[k].Inverse() * p_w_a[k + 1];
    }
    const std::clock_t start = std::clock();
    const ScaledEstimationResult r = EstimateModelCWithScale(motions, EstimatorOptions(), joint);
    seconds += CpuSeconds(start);
    ASSERT_EQ(r.result.status, EstimationStatus::kOk) << r.result.message;
    stats.Add(r, x, sc.scale, CramerRaoBoundModelCWithScale(x, sc.scale, truth_motions, joint));
  }
  stats.Print("Model C with scale, 20 correlated consecutive motions", seconds);
  EXPECT_NEAR(stats.Nees7(), 7.0, 0.8);
  EXPECT_NEAR(stats.RatioScale(), 1.0, 0.12);
  EXPECT_NEAR(stats.x.RatioXi(), 1.0, 0.12);
  EXPECT_NEAR(stats.x.Ratio6(), 1.0, 0.10);
}

TEST(ModelCWithScale, PureTranslationLeavesXiUnobservable) {
  Random rng(906);
  ScaledScenario sc;
  const Rigid3 x = RandomExtrinsics(sc, rng);
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) {
    truth_a.push_back(
        Rigid3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(sc.t_norm * RandomUnitVector(rng))));
  }
  const ScaledEstimationResult r =
      EstimateModelCWithScale(Measure(x, sc.scale, truth_a, sc, rng, &rng));
  std::printf("%s\n", r.result.message.c_str());
  EXPECT_EQ(r.result.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(r.result.observability.num_unobservable, 3);
  EXPECT_TRUE(Mentions(r.result.observability, "all of xi: the motions contain no rotation"));
  EXPECT_FALSE(Mentions(r.result.observability, "scale"));
  EXPECT_NE(r.result.observability.advice.find("Rotate the rig"), std::string::npos);
  EXPECT_TRUE(r.result.cov.array().isNaN().all());
  EXPECT_TRUE(r.cov_with_scale.array().isNaN().all());
  EXPECT_TRUE(std::isinf(r.sigma_scale));
  // The scale itself is determined by the translations (t_a = s R_x t_b).
  EXPECT_NEAR(r.scale / sc.scale, 1.0, 0.01);
}

// The rig rotates about camera b's centre: camera b's motions have no translation.
std::vector<MotionPair> RotationAboutCameraB(const ScaledScenario& sc, const Rigid3& x, Random& rng,
                                             Random* noise) {
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) {
    const Rigid3 mb(ExpSO3(rng.Uniform(sc.min_angle, sc.max_angle) * RandomUnitVector(rng)),
                    Eigen::Vector3d::Zero());
    truth_a.push_back(x * mb * x.Inverse());
  }
  return Measure(x, sc.scale, truth_a, sc, rng, noise);
}

TEST(ModelCWithScale, RotationAboutCameraBLeavesTheScaleUnobservable) {
  Random rng(907);
  ScaledScenario sc;
  for (bool noisy : {true, false}) {
    const Rigid3 x = RandomExtrinsics(sc, rng);
    const auto motions = RotationAboutCameraB(sc, x, rng, noisy ? &rng : nullptr);
    const ScaledEstimationResult r = EstimateModelCWithScale(motions);
    std::printf("%s\n  advice: %s\n", r.result.message.c_str(),
                r.result.observability.advice.c_str());
    EXPECT_EQ(r.result.status, EstimationStatus::kUnobservable) << noisy;
    EXPECT_EQ(r.result.observability.num_unobservable, 1) << noisy;
    EXPECT_TRUE(Mentions(r.result.observability,
                         "unobservable: the scale of camera b's odometry: its motions contain no "
                         "translation"))
        << noisy;
    EXPECT_NE(r.result.observability.advice.find("camera b translates"), std::string::npos);
    EXPECT_FALSE(Mentions(r.result.observability, "xi"));
    const ObservabilityDiagnosis& d = r.result.observability;
    EXPECT_LT(d.eigenvalues(0), d.unobservable_threshold) << noisy;
    EXPECT_GT(std::abs(d.eigenvectors(6, 0)), 0.99) << noisy;
    EXPECT_GT(d.eigenvalues(1), d.weak_threshold) << noisy;
    EXPECT_TRUE(std::isinf(r.sigma_scale));
    EXPECT_TRUE(r.result.cov.array().isNaN().all());
    // X itself is still determined by the data (camera a alone fixes it here).
    EXPECT_LT(TranslationDistance(r.result.T_a_b, x), 0.01);
    EXPECT_LT(RotationDistance(r.result.T_a_b, x), 0.01);
  }
}

TEST(ModelCWithScale, SingleAxisRotationLeavesTheAxisTranslationUnobservable) {
  Random rng(908);
  ScaledScenario sc;
  const Rigid3 x(ExpSO3(Eigen::Vector3d(0.3, -0.2, 1.0)), Eigen::Vector3d(0.2, -0.2, 0.1));
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) {
    truth_a.push_back(Rigid3(ExpSO3(rng.Uniform(0.3, 1.0) * Eigen::Vector3d::UnitZ()),
                             Eigen::Vector3d(sc.t_norm * RandomUnitVector(rng))));
  }
  const ScaledEstimationResult r =
      EstimateModelCWithScale(Measure(x, sc.scale, truth_a, sc, rng, &rng));
  std::printf("%s\n", r.result.message.c_str());
  EXPECT_EQ(r.result.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(r.result.observability.num_unobservable, 1);
  // (The axis is checked on the eigenvector: FormatAxis may print a tiny negative as -0.00.)
  EXPECT_TRUE(
      Mentions(r.result.observability, "unobservable: translation along the rotation axis"));
  EXPECT_TRUE(Mentions(r.result.observability, "1.00] of camera a"));
  EXPECT_FALSE(Mentions(r.result.observability, "scale"));
  EXPECT_NE(r.result.observability.advice.find("second, non-parallel axis"), std::string::npos);
  EXPECT_GT(std::abs(r.result.observability.eigenvectors.col(0).segment<3>(3).normalized().z()),
            0.99);
  EXPECT_TRUE(r.result.cov.array().isNaN().all());
}

TEST(ModelCWithScale, ScaleMustBePositive) {
  Random rng(909);
  ScaledScenario sc;
  const Rigid3 x = RandomExtrinsics(sc, rng);
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
  // Odometry whose translations point the wrong way (as if s < 0): rejected, not fitted.
  auto motions = Measure(x, -sc.scale, truth_a, sc, rng, &rng);
  const ScaledEstimationResult r = EstimateModelCWithScale(motions);
  std::printf("%s\n", r.result.message.c_str());
  EXPECT_EQ(r.result.status, EstimationStatus::kFailed);
  EXPECT_NE(r.result.message.find("<= 0"), std::string::npos);
  EXPECT_LT(r.scale_closed_form, 0.0);
  EXPECT_TRUE(std::isnan(r.scale));
  EXPECT_THROW(CramerRaoBoundModelCWithScale(x, 0.0, motions), CheckError);
  EXPECT_THROW(CramerRaoBoundModelCWithScale(x, -1.0, motions), CheckError);
}

TEST(ModelCWithScale, BadInputsFail) {
  Random rng(910);
  ScaledScenario sc;
  sc.count = 10;
  const Rigid3 x = RandomExtrinsics(sc, rng);
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
  const auto good = Measure(x, sc.scale, truth_a, sc, rng, &rng);
  auto bad = good;
  bad[3].b.cov(4, 4) = -1.0;
  const ScaledEstimationResult r = EstimateModelCWithScale(bad);
  EXPECT_EQ(r.result.status, EstimationStatus::kFailed);
  EXPECT_NE(r.result.message.find("measurement 3"), std::string::npos) << r.result.message;
  EXPECT_TRUE(std::isnan(r.scale));
  MotionJointCovariance wrong;
  wrong.b = Eigen::MatrixXd::Identity(12, 12);
  const ScaledEstimationResult rj = EstimateModelCWithScale(good, EstimatorOptions(), wrong);
  EXPECT_EQ(rj.result.status, EstimationStatus::kFailed);
  EXPECT_NE(rj.result.message.find("joint covariance of camera b"), std::string::npos)
      << rj.result.message;
  EXPECT_EQ(EstimateModelCWithScale({good[0]}).result.status, EstimationStatus::kUnobservable);
  EXPECT_EQ(EstimateModelCWithScale({}).result.status, EstimationStatus::kUnobservable);
  EstimatorOptions options;
  options.outlier_probability = 2.0;
  EXPECT_THROW(EstimateModelCWithScale(good, options), CheckError);
}

TEST(ModelCWithScale, OutlierIsRejected) {
  Random rng(911);
  ScaledScenario sc;
  sc.count = 40;
  const Rigid3 x = RandomExtrinsics(sc, rng);
  std::vector<Rigid3> truth_a;
  for (int k = 0; k < sc.count; ++k) truth_a.push_back(RandomMotion(sc, rng));
  auto motions = Measure(x, sc.scale, truth_a, sc, rng, &rng);
  motions[7].b.pose.translation += Eigen::Vector3d(0.0, 0.05, 0.0) / sc.scale;  // ~50 sigma
  const ScaledEstimationResult r = EstimateModelCWithScale(motions);
  ASSERT_EQ(r.result.status, EstimationStatus::kOk) << r.result.message;
  EXPECT_EQ(r.result.rejected, std::vector<int>({7}));
  EXPECT_LT(std::abs(r.scale - sc.scale), 5.0 * r.sigma_scale);
  EstimatorOptions keep;
  keep.reject_outliers = false;
  const ScaledEstimationResult biased = EstimateModelCWithScale(motions, keep);
  EXPECT_GT(std::abs(biased.scale - sc.scale), 2.0 * std::abs(r.scale - sc.scale));
}

}  // namespace
}  // namespace rigcal
