// RunRigBundleAdjustment on synthetic rigs (rig_test_util.h): exact recovery from noise-free
// corners, honest covariances (NEES over Monte Carlo trials with the intrinsics free), Model B
// with a second board, three cameras, agreement with ceres::Covariance, unobservable data.
#include <cmath>
#include <cstdio>

#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include "rig_test_util.h"
#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/geometry/se3_manifold.h"
#include "rigcal/data/frame_sync.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/rig/cost_functions/rig_reprojection_error.h"
#include "rigcal/rig/rig_bundle_adjustment.h"
#include "rigcal/pose/rig_initialization.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

using testing::Nees;

// Initial guess: the truth perturbed by ~1 degree and ~1 cm.
RigInitialGuess PerturbedGuess(const testing::SyntheticRig& rig, Random& rng) {
  RigInitialGuess guess;
  for (const Rigid3& T : rig.T_cam_cam0) {
    Vector6d d;
    d << testing::RandomRotationVector(rng, 0.02), Eigen::Vector3d::Constant(0.01);
    guess.T_cam_cam0.push_back(ExpSE3(d) * T);
  }
  return guess;
}

TEST(RigBundleAdjustmentTest, NoiseFreeRecoversExtrinsicsAndIntrinsics) {
  Random rng(11);
  const testing::SyntheticRig rig = testing::MakeStereoRig(3, 12, rng);
  const std::vector<CameraObservations> obs = testing::Observe(rig, 0.0, rng);
  std::vector<Camera> start;
  for (const Camera& c : rig.cameras) start.push_back(testing::PerturbIntrinsics(c, 0.01, rng));
  RigBundleAdjustmentOptions options;
  options.refine_intrinsics = {true};
  options.noise_model = PixelNoiseModel::kFixed;
  options.huber_loss_px = 0.0;
  options.function_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.max_iterations = 200;
  const RigBundleAdjustmentResult result =
      testing::AdjustRig(start, obs, rig.targets, PerturbedGuess(rig, rng), options);
  std::printf("%s", result.BriefReport().c_str());
  ASSERT_TRUE(result.IsUsable()) << result.message;
  for (int k = 1; k < 3; ++k) {
    EXPECT_LT(RotationDistance(result.cameras[k].T_cam_cam0, rig.T_cam_cam0[k]), 1e-9);
    EXPECT_LT(TranslationDistance(result.cameras[k].T_cam_cam0, rig.T_cam_cam0[k]), 1e-9);
  }
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(result.cameras[k].camera.params[i], rig.cameras[k].params[i],
                  1e-7 * std::max(1.0, std::abs(rig.cameras[k].params[i])));
    }
  }
  EXPECT_LT(result.rms_px, 1e-7);
  EXPECT_EQ(result.num_corners_rejected, 0);
}

TEST(RigBundleAdjustmentTest, NoiseFreeModelBRecoversBoardToBoard) {
  Random rng(12);
  const testing::SyntheticRig rig = testing::MakeNonOverlappingRig(12, rng);
  const std::vector<CameraObservations> obs = testing::Observe(rig, 0.0, rng);
  RigBundleAdjustmentOptions options;
  options.noise_model = PixelNoiseModel::kFixed;
  options.function_tolerance = options.parameter_tolerance = options.gradient_tolerance = 1e-16;
  const RigBundleAdjustmentResult result =
      testing::AdjustRig(rig.cameras, obs, rig.targets, PerturbedGuess(rig, rng), options);
  std::printf("%s", result.BriefReport().c_str());
  ASSERT_TRUE(result.IsUsable()) << result.message;
  EXPECT_LT(RotationDistance(result.cameras[1].T_cam_cam0, rig.T_cam_cam0[1]), 1e-9);
  EXPECT_LT(TranslationDistance(result.cameras[1].T_cam_cam0, rig.T_cam_cam0[1]), 1e-9);
  ASSERT_EQ(result.boards.size(), 2u);
  EXPECT_EQ(result.boards[0].board_id, 0);
  EXPECT_LT(TranslationDistance(result.boards[1].T_ref_board, rig.T_ref_board1), 1e-9);
  EXPECT_LT(RotationDistance(result.boards[1].T_ref_board, rig.T_ref_board1), 1e-9);
  EXPECT_TRUE(result.boards[1].cov.allFinite());
}

// NEES of T_cam1_cam0 over Monte Carlo trials (fixed geometry, new noise each trial).
struct NeesStats {
  double rig_nees = 0.0;
  double pose_level_nees = 0.0;  // pose-level Model A with per-camera calibrated intrinsics
  double rig_rmse_trans = 0.0, predicted_sigma_trans = 0.0;
  double chi2_per_dof = 0.0;
};

NeesStats MonteCarlo(const testing::SyntheticRig& rig, int trials, double sigma, bool free,
                     bool with_pose_level, uint64_t seed) {
  NeesStats s;
  Random rng(seed);
  RigBundleAdjustmentOptions options;
  if (free) options.refine_intrinsics = {true};
  for (int t = 0; t < trials; ++t) {
    const std::vector<CameraObservations> obs = testing::Observe(rig, sigma, rng);
    const RigBundleAdjustmentResult r =
        testing::AdjustRig(rig.cameras, obs, rig.targets, PerturbedGuess(rig, rng), options);
    EXPECT_TRUE(r.IsUsable()) << r.message;
    if (!r.IsUsable()) continue;
    s.rig_nees += Nees(r.cameras[1].T_cam_cam0, rig.T_cam_cam0[1], r.cameras[1].cov) / trials;
    s.rig_rmse_trans +=
        std::pow(TranslationDistance(r.cameras[1].T_cam_cam0, rig.T_cam_cam0[1]), 2) / trials;
    s.predicted_sigma_trans += r.cameras[1].cov.bottomRightCorner<3, 3>().trace() / trials;
    s.chi2_per_dof += r.chi2_per_dof / trials;
    if (!with_pose_level) continue;
    // Pose level: intrinsics calibrated per camera, board poses, Model A (T_a_b = T_cam0_cam1).
    std::vector<CameraBoardPoses> poses;
    for (int k = 0; k < 2; ++k) {
      const IntrinsicsCalibrationResult c = CalibrateIntrinsics(rig.cameras[k].model_id, obs[k]);
      poses.push_back(EstimateBoardPoses(c.camera, obs[k]));
    }
    const EstimationResult a = EstimateModelA(MakePosePairs(poses[0], 0, poses[1], 0));
    const Matrix6d cov = InverseCovariance(a.T_a_b, a.cov);
    s.pose_level_nees += Nees(a.T_a_b.Inverse(), rig.T_cam_cam0[1], cov) / trials;
  }
  s.rig_rmse_trans = std::sqrt(s.rig_rmse_trans);
  s.predicted_sigma_trans = std::sqrt(s.predicted_sigma_trans);
  return s;
}

TEST(RigBundleAdjustmentTest, MonteCarloNeesWithFreeIntrinsics) {
  Random rng(21);
  const testing::SyntheticRig rig = testing::MakeStereoRig(2, 10, rng, 4);
  const int trials = 120;
  const NeesStats s = MonteCarlo(rig, trials, 0.3, true, false, 22);
  std::printf("intrinsics free, %d trials, sigma 0.3 px: rig BA NEES %.2f (chi2/dof %.3f), "
              "translation RMSE %.3f mm vs predicted %.3f mm\n",
              trials, s.rig_nees, s.chi2_per_dof, 1e3 * s.rig_rmse_trans,
              1e3 * s.predicted_sigma_trans);
  EXPECT_NEAR(s.rig_nees, 6.0, 1.0);  // statistical sd of the mean: sqrt(12 / 120) = 0.32
  EXPECT_NEAR(s.chi2_per_dof, 1.0, 0.02);
  EXPECT_NEAR(s.rig_rmse_trans / s.predicted_sigma_trans, 1.0, 0.2);
}

// Why the joint adjustment matters: pose-level Model A from board poses computed with
// calibrated intrinsics reports far too small a covariance (the intrinsics error is shared by
// every frame), while with the true intrinsics it is honest.
TEST(RigBundleAdjustmentTest, PoseLevelWithCalibratedIntrinsicsIsOptimistic) {
  Random rng(23);
  const testing::SyntheticRig rig = testing::MakeStereoRig(2, 10, rng, 4);
  const int trials = 15;
  double nees_true = 0.0, nees_calibrated = 0.0, nees_rig = 0.0;
  RigBundleAdjustmentOptions options;
  options.refine_intrinsics = {true};
  for (int t = 0; t < trials; ++t) {
    const std::vector<CameraObservations> obs = testing::Observe(rig, 0.3, rng);
    std::vector<CameraBoardPoses> calibrated, truth;
    std::vector<Camera> cameras;
    for (int k = 0; k < 2; ++k) {
      const IntrinsicsCalibrationResult c = CalibrateIntrinsics(rig.cameras[k].model_id, obs[k]);
      cameras.push_back(c.camera);
      calibrated.push_back(EstimateBoardPoses(c.camera, obs[k]));
      truth.push_back(EstimateBoardPoses(rig.cameras[k], obs[k]));
    }
    for (int which = 0; which < 2; ++which) {
      const auto& poses = which == 0 ? truth : calibrated;
      const EstimationResult a = EstimateModelA(MakePosePairs(poses[0], 0, poses[1], 0));
      const double nees = Nees(a.T_a_b.Inverse(), rig.T_cam_cam0[1],
                               InverseCovariance(a.T_a_b, a.cov)) / trials;
      (which == 0 ? nees_true : nees_calibrated) += nees;
    }
    const RigBundleAdjustmentResult r =
        testing::AdjustRig(cameras, obs, rig.targets, PerturbedGuess(rig, rng), options);
    ASSERT_TRUE(r.IsUsable());
    nees_rig += Nees(r.cameras[1].T_cam_cam0, rig.T_cam_cam0[1], r.cameras[1].cov) / trials;
  }
  std::printf("%d trials: pose-level Model A NEES %.1f with true intrinsics, %.1f with "
              "calibrated ones; rig BA (intrinsics free, started from the calibrated) %.1f\n",
              trials, nees_true, nees_calibrated, nees_rig);
  EXPECT_LT(nees_true, 10.0);
  EXPECT_GT(nees_calibrated, 3.0 * nees_true);
  EXPECT_LT(nees_rig, 10.0);
}

TEST(RigBundleAdjustmentTest, MonteCarloNeesFixedIntrinsicsModelB) {
  Random rng(31);
  const testing::SyntheticRig rig = testing::MakeNonOverlappingRig(12, rng, 4);
  const int trials = 60;
  const NeesStats s = MonteCarlo(rig, trials, 0.3, false, false, 32);
  std::printf("Model B, intrinsics fixed, %d trials: NEES %.2f, chi2/dof %.3f\n", trials,
              s.rig_nees, s.chi2_per_dof);
  EXPECT_NEAR(s.rig_nees, 6.0, 1.2);
}

// The Schur-complement covariance equals ceres::Covariance over the same problem.
TEST(RigBundleAdjustmentTest, CovarianceMatchesCeresCovariance) {
  Random rng(41);
  const testing::SyntheticRig rig = testing::MakeStereoRig(2, 6, rng);
  const std::vector<CameraObservations> obs = testing::Observe(rig, 0.3, rng);
  RigBundleAdjustmentOptions options;
  options.refine_intrinsics = {false, true};
  options.huber_loss_px = 0.0;
  const RigBundleAdjustmentResult r =
      testing::AdjustRig(rig.cameras, obs, rig.targets, PerturbedGuess(rig, rng), options);
  ASSERT_TRUE(r.IsUsable()) << r.message;

  Se3LeftManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<std::vector<double>> intrinsics = {r.cameras[0].camera.params,
                                                 r.cameras[1].camera.params};
  auto extrinsic = PackRigid3(r.cameras[1].T_cam_cam0);
  std::map<std::string, std::array<double, 7>> poses;
  for (const RigFramePose& p : r.frame_poses) poses[p.frame_id] = PackRigid3(p.T_cam0_board);
  for (int k = 0; k < 2; ++k) {
    for (const FrameObservations& f : obs[k].frames) {
      for (const CornerObservation& c : f.result.boards[0].corners) {
        double* pose = poses.at(f.frame_id).data();
        if (k == 0) {
          problem.AddResidualBlock(RigReprojectionError<PinholeRadtanModel, 1>::Create(
                                       c.pixel, c.point_in_board, r.cameras[0].sigma_px),
                                   nullptr, intrinsics[0].data(), pose);
        } else {
          problem.AddResidualBlock(RigReprojectionError<PinholeRadtanModel, 2>::Create(
                                       c.pixel, c.point_in_board, r.cameras[1].sigma_px),
                                   nullptr, intrinsics[1].data(), extrinsic.data(), pose);
        }
        problem.SetManifold(pose, &manifold);
      }
    }
  }
  problem.SetManifold(extrinsic.data(), &manifold);
  problem.SetParameterBlockConstant(intrinsics[0].data());
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  ASSERT_TRUE(covariance.Compute({{extrinsic.data(), extrinsic.data()},
                                  {intrinsics[1].data(), intrinsics[1].data()}},
                                 &problem));
  Matrix6d expected;
  covariance.GetCovarianceBlockInTangentSpace(extrinsic.data(), extrinsic.data(), expected.data());
  Eigen::Matrix<double, 8, 8> expected_intrinsics;
  covariance.GetCovarianceBlock(intrinsics[1].data(), intrinsics[1].data(),
                                expected_intrinsics.data());
  EXPECT_LT((r.cameras[1].cov - expected).norm(), 1e-6 * expected.norm());
  EXPECT_LT((r.cameras[1].intrinsics_cov - expected_intrinsics).norm(),
            1e-6 * expected_intrinsics.norm());
  EXPECT_EQ(r.cameras[0].intrinsics_cov.size(), 0);

  // Pair(0, 1): T_cam0_cam1 with the covariance transported.
  const EstimationResult pair = r.Pair(0, 1);
  EXPECT_LT(TranslationDistance(pair.T_a_b, r.cameras[1].T_cam_cam0.Inverse()), 1e-12);
  EXPECT_LT((pair.cov - InverseCovariance(r.cameras[1].T_cam_cam0, r.cameras[1].cov)).norm(),
            1e-9 * pair.cov.norm());
}

TEST(RigBundleAdjustmentTest, ThreeCamerasAndInitialization) {
  Random rng(51);
  const testing::SyntheticRig rig = testing::MakeStereoRig(3, 15, rng);
  const std::vector<CameraObservations> obs = testing::Observe(rig, 0.2, rng);
  const RigInitialization init = InitializeRigExtrinsics(rig.cameras, obs, rig.targets);
  ASSERT_TRUE(init.success) << init.message;
  const RigBundleAdjustmentResult r =
      RunRigBundleAdjustment(rig.cameras, obs, rig.targets, init.guess);
  std::printf("%s", r.BriefReport().c_str());
  ASSERT_TRUE(r.IsUsable()) << r.message;
  for (int k = 1; k < 3; ++k) {
    const Matrix6d& cov = r.cameras[k].cov;
    EXPECT_LT(Nees(r.cameras[k].T_cam_cam0, rig.T_cam_cam0[k], cov), 22.5);  // chi2(6) 99.9%
    EXPECT_EQ(r.cameras[k].observability.num_weak + r.cameras[k].observability.num_unobservable,
              0);
  }
  // Pair(1, 2) = T_cam1_cam2.
  const EstimationResult pair = r.Pair(1, 2);
  const Rigid3 truth = rig.T_cam_cam0[1] * rig.T_cam_cam0[2].Inverse();
  EXPECT_LT(Nees(pair.T_a_b, truth, pair.cov), 22.5);
}

TEST(RigBundleAdjustmentTest, OutlierCornersAreRejected) {
  Random rng(61);
  const testing::SyntheticRig rig = testing::MakeStereoRig(2, 10, rng);
  std::vector<CameraObservations> obs = testing::Observe(rig, 0.2, rng);
  int planted = 0;
  for (auto& f : obs[1].frames) {
    f.result.boards[0].corners[3].pixel += Eigen::Vector2d(6.0, -4.0);
    ++planted;
  }
  const RigBundleAdjustmentResult r =
      testing::AdjustRig(rig.cameras, obs, rig.targets, PerturbedGuess(rig, rng));
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_GE(r.cameras[1].num_corners_rejected, planted);
  EXPECT_LE(r.cameras[1].num_corners_rejected, planted + 3);
  EXPECT_NEAR(r.cameras[1].sigma_px, 0.2, 0.02);
}

TEST(RigBundleAdjustmentTest, ModelBSingleAxisRotationIsUnobservable) {
  // Rig rotating about one axis only (roll about the optical axis): Model B cannot separate
  // the translation of T_cam1_cam0 along that axis from the board-to-board transform.
  Random rng(71);
  testing::SyntheticRig rig = testing::MakeNonOverlappingRig(1, rng);
  rig.T_cam0_board0.clear();
  const double half = 0.5 * rig.targets.board(0).Size().x();
  const Rigid3 T_cam_board(Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal()),
                           Eigen::Vector3d(-half, half, 1.0));
  for (int f = 0; f < 10; ++f) {
    const Rigid3 roll(ExpSO3(Eigen::Vector3d(0, 0, 0.6 * f - 3.0)), Eigen::Vector3d::Zero());
    rig.T_cam0_board0.push_back(roll * T_cam_board);
  }
  const std::vector<CameraObservations> obs = testing::Observe(rig, 0.2, rng);
  const RigBundleAdjustmentResult r =
      testing::AdjustRig(rig.cameras, obs, rig.targets, PerturbedGuess(rig, rng));
  std::printf("%s", r.BriefReport().c_str());
  EXPECT_EQ(r.status, EstimationStatus::kUnobservable);
  EXPECT_FALSE(r.cameras[1].observability.directions.empty());
}

TEST(RigBundleAdjustmentTest, OptionsCheck) {
  RigBundleAdjustmentOptions options;
  options.Check();
  options.huber_loss_px = -1.0;
  EXPECT_THROW(options.Check(), InputError);
  options = RigBundleAdjustmentOptions();
  options.outlier_probability = 1.0;
  EXPECT_THROW(options.Check(), InputError);
  options = RigBundleAdjustmentOptions();
  options.min_corners_per_view = 3;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace rigcal
