// Propagation of the intrinsics' uncertainty into board poses and board
// odometry (board_pose.h, board_odometry.h):
//  - BoardPose::d_pose_d_intrinsics (implicit function theorem) against
//    finite differences of poses re-solved with perturbed intrinsics;
//  - the structure of JointCovarianceWithIntrinsics and of the Model C input;
//  - Monte Carlo: intrinsics calibrated from noisy synthetic views, poses with
//    the calibrated intrinsics: NEES of the poses (marginal) and of the stacked
//    motions of both cameras of a stereo rig (joint), with and without the
//    intrinsics' covariance.
#include <cstdio>
#include <map>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "pose_test_util.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/pose/board_odometry.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

Camera EurocCam0() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359,
           1.76187114e-05}};
}
Camera EquiCamera() {
  return {CameraModelId::kPinholeEquidistant, 752, 480,
          {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}

// Central differences of the re-solved pose, column j = d delta / d params_j.
Eigen::Matrix<double, 6, Eigen::Dynamic> FiniteDifferenceJacobian(
    const Camera& camera, const BoardObservation& observation, const BoardPose& pose,
    const BoardPoseOptions& options) {
  const int n = static_cast<int>(camera.params.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, n);
  for (int j = 0; j < n; ++j) {
    const double h = j < 4 ? 1e-4 * camera.params[j] : 1e-5;
    Vector6d delta[2];
    for (int s = 0; s < 2; ++s) {
      Camera perturbed = camera;
      perturbed.params[j] += s == 0 ? h : -h;
      const BoardPose re = EstimateBoardPose(perturbed, observation, options, &pose.T_cam_board);
      EXPECT_TRUE(re.HasPose());
      delta[s] = LogSE3(re.T_cam_board * pose.T_cam_board.Inverse());
    }
    jacobian.col(j) = (delta[0] - delta[1]) / (2.0 * h);
  }
  return jacobian;
}

TEST(IntrinsicsPropagation, PoseSensitivityMatchesFiniteDifferences) {
  const Board board = MakeAprilGrid(AprilGridParams());
  Random rng(60);
  for (const Camera& camera : {EurocCam0(), EquiCamera()}) {
    for (PixelNoiseModel noise : {PixelNoiseModel::kResiduals, PixelNoiseModel::kDetectorSigma}) {
      for (double sigma_px : {0.0, 0.3}) {
        const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 1.0, 0.7, 60);
        BoardObservation observation = testing::ProjectBoard(camera, board, truth, sigma_px, rng);
        if (noise == PixelNoiseModel::kDetectorSigma) {
          // Unequal weights, so that W does not cancel from J_K.
          for (size_t i = 0; i < observation.corners.size(); ++i) {
            observation.corners[i].sigma_px = 0.1 + 0.05 * (i % 5);
          }
        }
        BoardPoseOptions options;
        options.noise_model = noise;
        const BoardPose pose = EstimateBoardPose(camera, observation, options);
        ASSERT_TRUE(pose.IsUsable()) << pose.message;
        ASSERT_EQ(pose.d_pose_d_intrinsics.cols(), 8);
        const auto fd = FiniteDifferenceJacobian(camera, observation, pose, options);
        const double error = (fd - pose.d_pose_d_intrinsics).norm() / fd.norm();
        std::printf("%s, %s weights, noise %.1f px: |J_K - FD| / |FD| = %.2e\n",
                    CameraModelName(camera.model_id).c_str(), PixelNoiseModelName(noise),
                    sigma_px, error);
        // Exact without noise up to the differences' truncation (measured
        // ~1.5e-6). With noise, J_K uses the Gauss-Newton Hessian and drops the
        // residual-times-second-derivative terms, which the re-solved poses
        // contain (measured 0.6-1.2% overall, up to 4% in the weakly
        // determined distortion columns at 0.3 px).
        const bool exact = sigma_px == 0.0;
        EXPECT_LT(error, exact ? 1e-5 : 2.5e-2);
        for (int j = 0; j < 8; ++j) {
          EXPECT_LT((fd.col(j) - pose.d_pose_d_intrinsics.col(j)).norm(),
                    (exact ? 1e-3 : 0.08) * fd.col(j).norm() + 1e-12)
              << "param " << j;
        }
        // Board frame: J_K of T_board_cam = -Ad(T_board_cam) J_K.
        const Rigid3 T_board_cam = pose.T_cam_board.Inverse();
        Camera perturbed = camera;
        perturbed.params[0] += 0.01;
        const BoardPose re = EstimateBoardPose(perturbed, observation, options, &pose.T_cam_board);
        const Vector6d moved = LogSE3(re.T_cam_board.Inverse() * T_board_cam.Inverse());
        EXPECT_LT((moved - 0.01 * pose.BoardFromCamIntrinsicsJacobian().col(0)).norm(),
                  (exact ? 1e-2 : 5e-2) * moved.norm());
        EXPECT_LT((-Adjoint(T_board_cam) * pose.d_pose_d_intrinsics -
                   pose.BoardFromCamIntrinsicsJacobian()).norm(),
                  1e-12 * pose.d_pose_d_intrinsics.norm());
      }
    }
  }
}

TEST(IntrinsicsPropagation, JointCovarianceStructure) {
  const Camera camera = EurocCam0();
  const Board board = MakeAprilGrid(AprilGridParams());
  Random rng(61);
  std::vector<BoardPose> poses;
  for (int i = 0; i < 3; ++i) {
    const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 1.0, 0.7, 60);
    poses.push_back(EstimateBoardPose(camera, testing::ProjectBoard(camera, board, truth, 0.2, rng)));
    ASSERT_TRUE(poses.back().IsUsable());
  }
  const std::vector<const BoardPose*> ptrs = {&poses[0], &poses[1], &poses[2]};
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(8, 8);
  const Eigen::MatrixXd sigma_k = 1e-2 * a * a.transpose();
  for (PoseDirection direction : {PoseDirection::kCamFromBoard, PoseDirection::kBoardFromCam}) {
    const Eigen::MatrixXd joint = JointCovarianceWithIntrinsics(ptrs, sigma_k, direction);
    ASSERT_EQ(joint.rows(), 18);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(joint).info(), Eigen::Success);
    for (int i = 0; i < 3; ++i) {
      const bool cam = direction == PoseDirection::kCamFromBoard;
      const auto j_i = cam ? poses[i].d_pose_d_intrinsics : poses[i].BoardFromCamIntrinsicsJacobian();
      for (int j = 0; j < 3; ++j) {
        const auto j_j =
            cam ? poses[j].d_pose_d_intrinsics : poses[j].BoardFromCamIntrinsicsJacobian();
        Matrix6d expected = j_i * sigma_k * j_j.transpose();
        if (i == j) {
          expected += cam ? poses[i].cov : poses[i].BoardFromCam().cov;
        }
        EXPECT_LT((joint.block<6, 6>(6 * i, 6 * j) - expected).norm(), 1e-9 * expected.norm());
      }
      if (cam) {
        EXPECT_LT((joint.block<6, 6>(6 * i, 6 * i) - CovarianceWithIntrinsics(poses[i], sigma_k))
                      .norm(),
                  1e-12 * joint.norm());
      }
    }
    // Empty Sigma_K: block-diagonal.
    const Eigen::MatrixXd plain = JointCovarianceWithIntrinsics(ptrs, Eigen::MatrixXd(), direction);
    EXPECT_EQ((plain.block<6, 6>(0, 6).norm()), 0.0);
  }
  EXPECT_THROW(CovarianceWithIntrinsics(poses[0], Eigen::MatrixXd::Identity(4, 4)), CheckError);
}

// One trial of the Monte Carlo: a stereo rig looks at a board from `frames`
// poses; each camera is calibrated from its own noisy views.
struct StereoTrial {
  IntrinsicsCalibrationResult calib[2];
  std::map<std::string, Rigid3> T_cam_board_true[2];
  FrameSynchronization frames;
};

StereoTrial RunStereoTrial(const Camera cameras[2], const Rigid3& T_a_b, const Board& board,
                           int frames, double sigma_px, Random& rng) {
  StereoTrial trial;
  CameraObservations obs[2];
  for (int c = 0; c < 2; ++c) {
    obs[c].camera_name = "cam" + std::to_string(c);
    obs[c].width = cameras[c].width;
    obs[c].height = cameras[c].height;
  }
  for (int f = 0; f < frames; ++f) {
    Rigid3 T[2];
    for (int attempt = 0; attempt < 100; ++attempt) {
      T[0] = testing::RandomVisibleView(cameras[0], board, rng, 0.8, 0.8, 100);
      T[1] = T_a_b.Inverse() * T[0];
      Random dummy(1);
      if (testing::ProjectBoard(cameras[1], board, T[1], 0.0, dummy).NumCorners() >= 100) break;
    }
    for (int c = 0; c < 2; ++c) {
      FrameObservations frame;
      frame.frame_id = std::to_string(f);
      frame.result.status = DetectionStatus::kOk;
      frame.result.boards.push_back(testing::ProjectBoard(cameras[c], board, T[c], sigma_px, rng));
      obs[c].frames.push_back(frame);
      trial.T_cam_board_true[c][frame.frame_id] = T[c];
    }
  }
  trial.frames = SynchronizeFrames({obs[0], obs[1]});
  IntrinsicsCalibrationOptions options;
  options.max_rejection_rounds = 0;
  for (int c = 0; c < 2; ++c) trial.calib[c] = CalibrateIntrinsics(cameras[c].model_id, obs[c], options);
  return trial;
}

// e^T cov^-1 e of the stacked motion errors (left perturbation) of one camera.
double StackedMotionNees(const ModelCInput& input, const FrameSynchronization& frames,
                         bool camera_b, const Eigen::MatrixXd& joint,
                         const std::map<std::string, Rigid3>& truth) {
  const int k_count = static_cast<int>(input.motions.size());
  Eigen::VectorXd e(6 * k_count);
  for (int k = 0; k < k_count; ++k) {
    const MotionPair& m = input.motions[k];
    const Rigid3 P_from = truth.at(frames.frame_ids[m.from]).Inverse();
    const Rigid3 P_to = truth.at(frames.frame_ids[m.to]).Inverse();
    const Rigid3& estimate = camera_b ? m.b.pose : m.a.pose;
    e.segment<6>(6 * k) = LogSE3(estimate * (P_from.Inverse() * P_to).Inverse());
  }
  return e.dot(joint.llt().solve(e));
}

TEST(IntrinsicsPropagation, MonteCarloNeesOfPosesAndMotions) {
  const Camera cameras[2] = {
      EurocCam0(),
      {CameraModelId::kPinholeRadtan, 752, 480,
       {457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.55590700e-05}}};
  const Rigid3 T_a_b(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(0.11, 0.0, 0.001));
  const Board board = MakeAprilGrid(AprilGridParams());
  constexpr int kTrials = 24, kFrames = 10;
  constexpr double kSigmaPx = 0.3;
  Random rng(62);
  double pose_nees[2] = {0, 0}, motion_nees[2] = {0, 0}, marginal_nees[2] = {0, 0};
  int num_poses = 0, num_motions = 0;
  for (int t = 0; t < kTrials; ++t) {
    const StereoTrial trial = RunStereoTrial(cameras, T_a_b, board, kFrames, kSigmaPx, rng);
    CameraBoardPoses poses[2];
    for (int c = 0; c < 2; ++c) {
      ASSERT_TRUE(trial.calib[c].success) << trial.calib[c].message;
      ASSERT_EQ(trial.calib[c].covariance.rows(), 8);
      poses[c].camera_name = "cam" + std::to_string(c);
      poses[c].poses = trial.calib[c].poses;
      for (const BoardPose& pose : poses[c].poses) {
        if (!pose.IsUsable()) continue;
        const Rigid3& truth = trial.T_cam_board_true[c].at(pose.frame_id);
        pose_nees[0] += BoardPoseNees(pose, truth);
        pose_nees[1] += BoardPoseNees(pose, truth, trial.calib[c].covariance);
        ++num_poses;
      }
    }
    const ModelCInput plain = MakeMotionPairs(poses[0], 0, poses[1], 0, trial.frames);
    const ModelCInput inflated = MakeMotionPairs(poses[0], 0, poses[1], 0, trial.frames,
                                                 BoardOdometryOptions(),
                                                 trial.calib[0].covariance,
                                                 trial.calib[1].covariance);
    ASSERT_EQ(inflated.motions.size(), static_cast<size_t>(kFrames - 1));
    ASSERT_EQ(inflated.frames, plain.frames);
    for (int c = 0; c < 2; ++c) {
      const Eigen::MatrixXd& joint = c == 0 ? inflated.joint.a : inflated.joint.b;
      ASSERT_EQ(joint.rows(), 6 * (kFrames - 1));
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(joint).info(), Eigen::Success);
      motion_nees[0] += StackedMotionNees(plain, trial.frames, c == 1,
                                          c == 0 ? plain.joint.a : plain.joint.b,
                                          trial.T_cam_board_true[c]);
      motion_nees[1] +=
          StackedMotionNees(inflated, trial.frames, c == 1, joint, trial.T_cam_board_true[c]);
      for (size_t k = 0; k < inflated.motions.size(); ++k) {
        const PoseWithCovariance& m = c == 0 ? inflated.motions[k].a : inflated.motions[k].b;
        EXPECT_LT((m.cov - joint.block<6, 6>(6 * k, 6 * k)).norm(), 1e-15 * joint.norm());
      }
      // The marginal motions alone (each motion's own cov).
      ModelCInput single = inflated;
      for (size_t k = 0; k < single.motions.size(); ++k) {
        const Matrix6d cov = c == 0 ? single.motions[k].a.cov : single.motions[k].b.cov;
        ModelCInput one;
        one.frames = single.frames;
        one.motions = {single.motions[k]};
        marginal_nees[1] +=
            StackedMotionNees(one, trial.frames, c == 1, cov, trial.T_cam_board_true[c]);
      }
      num_motions += kFrames - 1;
    }
  }
  const double pose_plain = pose_nees[0] / num_poses, pose_inflated = pose_nees[1] / num_poses;
  const double motion_plain = motion_nees[0] / num_motions;
  const double motion_inflated = motion_nees[1] / num_motions;
  std::printf("%d trials x 2 cameras x %d frames, sigma %.1f px:\n"
              "  pose NEES: exact intrinsics %.2f, with Sigma_K %.2f (%d poses)\n"
              "  stacked motions NEES per motion: block-diagonal %.2f, joint with Sigma_K %.2f;"
              " marginal with Sigma_K %.2f (%d motions)\n",
              kTrials, kFrames, kSigmaPx, pose_plain, pose_inflated, num_poses, motion_plain,
              motion_inflated, marginal_nees[1] / num_motions, num_motions);
  EXPECT_NEAR(pose_inflated, 6.0, 1.0);
  EXPECT_GT(pose_plain, 9.0);
  EXPECT_NEAR(motion_inflated, 6.0, 1.0);
  EXPECT_GT(motion_plain, 7.5);
}

}  // namespace
}  // namespace rigcal
