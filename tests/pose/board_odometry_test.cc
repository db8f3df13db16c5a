// Board odometry: motion covariances and cross-covariances against Monte
// Carlo, pair selection, and the Model C input of a synthetic stereo rig.
#include <cstdio>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "pose_test_util.h"
#include "testing/test_util.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/pose/board_odometry.h"
#include "rigcal/data/frame_sync.h"

namespace rigcal {
namespace {

Matrix6d RandomCov(Random& rng) {
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = rng.Normal(1e-3);
  return a * a.transpose() + 1e-7 * Matrix6d::Identity();
}

TEST(BoardOdometry, JointCovarianceMatchesMonteCarlo) {
  Random rng(40);
  std::vector<PoseWithCovariance> poses;
  for (int i = 0; i < 4; ++i) poses.push_back({testing::RandomRigid3(rng, 2.0, 0.5), RandomCov(rng)});
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {1, 3}};
  const CameraMotions motions = MotionsFromBoardPoses(poses, pairs);
  ASSERT_EQ(motions.joint_cov.rows(), 18);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((motions.joint_cov.block<6, 6>(6 * k, 6 * k) - motions.motions[k].cov).norm(),
              1e-12);
    const Rigid3 expected = poses[pairs[k].first].pose.Inverse() * poses[pairs[k].second].pose;
    EXPECT_LT(RotationDistance(motions.motions[k].pose, expected), 1e-12);
  }
  std::vector<Eigen::LLT<Matrix6d>> llts;
  for (const auto& p : poses) llts.emplace_back(p.cov);
  Eigen::MatrixXd sample = Eigen::MatrixXd::Zero(18, 18);
  const int n = 20000;
  for (int s = 0; s < n; ++s) {
    std::vector<Rigid3> noisy;
    for (int i = 0; i < 4; ++i) {
      Vector6d z;
      for (int k = 0; k < 6; ++k) z(k) = rng.Normal();
      noisy.push_back(ExpSE3(llts[i].matrixL() * z) * poses[i].pose);
    }
    Eigen::VectorXd e(18);
    for (int k = 0; k < 3; ++k) {
      const Rigid3 m = noisy[pairs[k].first].Inverse() * noisy[pairs[k].second];
      e.segment<6>(6 * k) = LogSE3(m * motions.motions[k].pose.Inverse());
    }
    sample += e * e.transpose() / n;
  }
  // Includes the cross-covariance blocks of motions sharing pose 1.
  EXPECT_LT((sample - motions.joint_cov).norm(), 0.05 * motions.joint_cov.norm());
  const double cross = motions.joint_cov.block<6, 6>(0, 6).norm();
  EXPECT_GT(cross, 0.1 * motions.motions[0].cov.norm());
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(motions.joint_cov).info(), Eigen::Success);
}

TEST(BoardOdometry, PairSelection) {
  Random rng(41);
  std::vector<Rigid3> poses;
  for (int i = 0; i < 12; ++i) poses.push_back(testing::RandomRigid3(rng, 1.5, 0.5));
  auto total = [&](const std::vector<std::pair<int, int>>& pairs) {
    double sum = 0.0;
    for (const auto& [a, b] : pairs) sum += RotationAngle(poses[a].Inverse() * poses[b]);
    return sum;
  };
  BoardOdometryOptions options;
  const auto consecutive = SelectMotionPairs(poses, {}, options);
  ASSERT_EQ(consecutive.size(), 11u);
  for (int i = 0; i < 11; ++i) EXPECT_EQ(consecutive[i], std::make_pair(i, i + 1));
  options.selection = MotionPairSelection::kLargeRotation;
  const auto large = SelectMotionPairs(poses, {}, options);
  ASSERT_EQ(large.size(), 11u);  // a spanning tree
  EXPECT_GT(total(large), total(consecutive));
  std::printf("mean theta: consecutive %.3f rad, large-rotation %.3f rad\n", total(consecutive) / 11,
              total(large) / 11);
  // A tree: the joint covariance is positive definite.
  std::vector<PoseWithCovariance> with_cov;
  for (const Rigid3& p : poses) with_cov.push_back({p, RandomCov(rng)});
  const CameraMotions motions = MotionsFromBoardPoses(with_cov, large);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(motions.joint_cov).info(), Eigen::Success);
  // Threshold: every kept motion rotates at least min_rotation_rad.
  options.min_rotation_rad = 2.0;
  for (const auto& [a, b] : SelectMotionPairs(poses, {}, options)) {
    EXPECT_GE(RotationAngle(poses[a].Inverse() * poses[b]), 2.0);
  }
}

TEST(BoardOdometry, StereoRigMotionsSatisfyAxEqualsXb) {
  const Camera camera{CameraModelId::kPinholeRadtan, 752, 480,
                      {458.654, 457.296, 367.215, 248.375, -0.28, 0.074, 0.0002, 0.00002}};
  const Board board = MakeAprilGrid(AprilGridParams());
  const Rigid3 T_a_b(ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(0.11, 0.0, 0.001));
  Random rng(42);
  CameraObservations obs_a, obs_b;
  obs_a.camera_name = "cam0";
  obs_b.camera_name = "cam1";
  for (int f = 0; f < 10; ++f) {
    const Rigid3 T_a_board = testing::RandomVisibleView(camera, board, rng, 1.0, 0.7, 60);
    const Rigid3 T_b_board = T_a_b.Inverse() * T_a_board;
    FrameObservations fa, fb;
    fa.frame_id = fb.frame_id = std::to_string(100 + f);
    fa.result.boards.push_back(testing::ProjectBoard(camera, board, T_a_board, 0.0, rng));
    fb.result.boards.push_back(testing::ProjectBoard(camera, board, T_b_board, 0.0, rng));
    obs_a.frames.push_back(fa);
    if (f != 3) obs_b.frames.push_back(fb);  // cam1 lacks frame 103
  }
  BoardPoseOptions pose_options;
  pose_options.min_residual_sigma_px = 0.1;
  const CameraBoardPoses a = EstimateBoardPoses(camera, obs_a, pose_options);
  const CameraBoardPoses b = EstimateBoardPoses(camera, obs_b, pose_options);
  const FrameSynchronization frames = SynchronizeFrames({obs_a, obs_b});
  for (MotionPairSelection selection :
       {MotionPairSelection::kConsecutive, MotionPairSelection::kLargeRotation}) {
    BoardOdometryOptions options;
    options.selection = selection;
    const ModelCInput input = MakeMotionPairs(a, 0, b, 0, frames, options);
    EXPECT_EQ(input.frames.size(), 9u);
    ASSERT_EQ(input.motions.size(), 8u);
    EXPECT_EQ(input.joint.a.rows(), 48);
    for (const MotionPair& m : input.motions) {
      const Rigid3 lhs = m.a.pose * T_a_b, rhs = T_a_b * m.b.pose;
      EXPECT_LT(RotationDistance(lhs, rhs), 1e-9);
      EXPECT_LT(TranslationDistance(lhs, rhs), 1e-9);
      EXPECT_NE(frames.frame_ids[m.from], "103");
    }
  }
  // Model A/B pose pairs: T_board_a^-1 T_board_b = T_a_b.
  const std::vector<PosePair> pairs = MakePosePairs(a, 0, b, 0, &frames);
  ASSERT_EQ(pairs.size(), 9u);
  for (const PosePair& p : pairs) {
    EXPECT_LT(RotationDistance(p.a.pose.Inverse() * p.b.pose, T_a_b), 1e-9);
    EXPECT_NE(frames.frame_ids.at(p.frame), "103");
  }
  // Odometry of a single camera covers all its frames.
  EXPECT_EQ(ComputeBoardOdometry(a, 0).motions.size(), 9u);
}

TEST(FrameSync, ReportsFramesOnlySomeCamerasHave) {
  std::vector<CameraObservations> cameras(3);
  const std::vector<std::vector<std::string>> ids = {
      {"1", "2", "10", "3"}, {"2", "3", "10"}, {"1", "2", "3", "10", "11"}};
  for (int c = 0; c < 3; ++c) {
    cameras[c].camera_name = "cam" + std::to_string(c);
    for (const std::string& id : ids[c]) {
      FrameObservations frame;
      frame.frame_id = id;
      if (!(c == 2 && id == "3")) frame.result.boards.emplace_back();
      cameras[c].frames.push_back(frame);
    }
  }
  const FrameSynchronization sync = SynchronizeFrames(cameras);
  EXPECT_EQ(sync.frame_ids, (std::vector<std::string>{"1", "2", "3", "10", "11"}));
  EXPECT_EQ(sync.CompleteFrameIds(), (std::vector<std::string>{"2", "3", "10"}));
  EXPECT_EQ(sync.ObservedByAllFrameIds(), (std::vector<std::string>{"2", "10"}));
  EXPECT_EQ(sync.PartialFrameIds(), (std::vector<std::string>{"1", "11"}));
  EXPECT_EQ(sync.state[2][2], FrameState::kNoBoard);
  EXPECT_EQ(sync.frame_index[3][0], 2);  // "10" is cameras[0].frames[2]
  const std::string report = sync.Report();
  std::printf("%s", report.c_str());
  EXPECT_NE(report.find("cam1 lacks 2 frames: 1, 11"), std::string::npos);
  EXPECT_NE(report.find("cam0 lacks 1 frames: 11"), std::string::npos);
  EXPECT_NE(report.find("cam2 sees no board in 1 frames: 3"), std::string::npos);
}

}  // namespace
}  // namespace rigcal
