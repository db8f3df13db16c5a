// Board poses: exactness on noise-free projections, covariance consistency
// (NEES) on synthetic projections with known pixel noise, quality flags, and
// the real EuRoC AprilGrid detections with the Kalibr reference intrinsics.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "pose_test_util.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/pose/board_pose.h"

namespace rigcal {
namespace {

Camera EurocCam0() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359,
           1.76187114e-05}};
}
Camera EurocCam1() {
  return {CameraModelId::kPinholeRadtan, 752, 480,
          {457.587, 456.134, 379.999, 255.238, -0.28368365, 0.07451284, -0.00010473, -3.555e-05}};
}
Camera EquiCamera() {
  return {CameraModelId::kPinholeEquidistant, 752, 480,
          {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}
Board Grid() { return MakeAprilGrid(AprilGridParams()); }
Board Checkerboard() {
  CheckerboardParams params;
  params.rows = 6;
  params.cols = 9;
  params.row_spacing = params.col_spacing = 0.04;
  return MakeCheckerboard(params);
}

TEST(BoardPose, NoiseFreeProjectionsGiveTheExactPose) {
  for (const Camera& camera : {EurocCam0(), EquiCamera()}) {
    Random rng(3);
    const Board board = Grid();
    for (int trial = 0; trial < 20; ++trial) {
      const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 1.0, 0.8, 40);
      const BoardObservation obs = testing::ProjectBoard(camera, board, truth, 0.0, rng);
      BoardPoseOptions options;
      options.min_residual_sigma_px = 1e-3;
      const BoardPose pose = EstimateBoardPose(camera, obs, options);
      ASSERT_TRUE(pose.IsUsable()) << pose.message;
      EXPECT_LT(RotationDistance(pose.T_cam_board, truth), 1e-9);
      EXPECT_LT(TranslationDistance(pose.T_cam_board, truth), 1e-9);
      EXPECT_LT(pose.rms_px, 1e-6);
    }
  }
}

// Mean NEES over many poses of synthetic projections with Gaussian pixel noise.
double MeanNees(const Camera& camera, const Board& board, PixelNoiseModel noise_model,
                double sigma_px, int trials, uint64_t seed, double* mean_rms = nullptr) {
  Random rng(seed);
  BoardPoseOptions options;
  options.noise_model = noise_model;
  options.fixed_sigma_px = sigma_px;
  double sum = 0.0, sum_rms = 0.0;
  int count = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 0.9, 0.9, 20);
    const BoardObservation obs = testing::ProjectBoard(camera, board, truth, sigma_px, rng);
    const BoardPose pose = EstimateBoardPose(camera, obs, options);
    if (!pose.HasPose()) continue;
    sum += BoardPoseNees(pose, truth);
    sum_rms += pose.rms_px;
    ++count;
  }
  EXPECT_GT(count, trials * 9 / 10);
  if (mean_rms != nullptr) *mean_rms = sum_rms / count;
  return sum / count;
}

TEST(BoardPose, CovarianceIsConsistentOnSyntheticProjections) {
  struct Case {
    const char* name;
    Camera camera;
    Board board;
    PixelNoiseModel noise;
    double sigma;
  };
  const std::vector<Case> cases = {
      {"radtan aprilgrid residuals", EurocCam0(), Grid(), PixelNoiseModel::kResiduals, 0.3},
      {"radtan aprilgrid detector", EurocCam0(), Grid(), PixelNoiseModel::kDetectorSigma, 0.3},
      {"radtan checkerboard residuals", EurocCam0(), Checkerboard(), PixelNoiseModel::kResiduals,
       0.5},
      {"equi aprilgrid residuals", EquiCamera(), Grid(), PixelNoiseModel::kResiduals, 0.2},
      {"equi checkerboard fixed", EquiCamera(), Checkerboard(), PixelNoiseModel::kFixed, 0.2},
  };
  uint64_t seed = 100;
  for (const Case& c : cases) {
    const double nees = MeanNees(c.camera, c.board, c.noise, c.sigma, 600, ++seed);
    std::printf("NEES %-32s %.3f (600 poses)\n", c.name, nees);
    // Standard error of the mean of 600 chi2(6) is 0.14; 6 +- 1 is the acceptance.
    EXPECT_NEAR(nees, 6.0, 0.6) << c.name;
  }
}

TEST(BoardPose, BoardFromCamTransportsTheCovariance) {
  Random rng(8);
  const Camera camera = EurocCam0();
  const Board board = Grid();
  const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 1.0, 0.6, 40);
  const BoardPose pose =
      EstimateBoardPose(camera, testing::ProjectBoard(camera, board, truth, 0.3, rng));
  const PoseWithCovariance p = pose.BoardFromCam();
  EXPECT_LT(RotationDistance(p.pose, pose.T_cam_board.Inverse()), 1e-15);
  // Sample left perturbations of T_cam_board and compare the spread of T_board_cam.
  const Eigen::LLT<Matrix6d> llt(pose.cov);
  Matrix6d sample = Matrix6d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z(k) = rng.Normal();
    const Rigid3 perturbed = ExpSE3(llt.matrixL() * z) * pose.T_cam_board;
    const Vector6d e = LogSE3(perturbed.Inverse() * p.pose.Inverse());
    sample += e * e.transpose() / n;
  }
  EXPECT_LT((sample - p.cov).norm(), 0.05 * p.cov.norm());
}

TEST(BoardPose, QualityFlags) {
  Random rng(9);
  const Camera camera = EurocCam0();
  const Board board = Grid();
  const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 1.0, 0.5, 100);
  BoardObservation obs = testing::ProjectBoard(camera, board, truth, 0.2, rng);

  BoardObservation few = obs;
  few.corners.resize(5);
  EXPECT_EQ(EstimateBoardPose(camera, few).quality, BoardPoseQuality::kTooFewCorners);

  // One tag's four corners only, far away: tilt and translation barely separable.
  BoardObservation one_tag = obs;
  one_tag.corners.resize(4);
  BoardPoseOptions four;
  four.min_corners = 4;
  const Rigid3 far(truth.rotation, truth.translation * 6.0);
  BoardObservation one_tag_far = testing::ProjectBoard(camera, board, far, 0.2, rng);
  one_tag_far.corners.resize(std::min(4, one_tag_far.NumCorners()));
  const BoardPose ill = EstimateBoardPose(camera, one_tag_far, four);
  std::printf("condition number: full board %.1f, one tag at 6x distance %.1f\n",
              EstimateBoardPose(camera, obs).condition_number, ill.condition_number);
  EXPECT_EQ(ill.quality, BoardPoseQuality::kIllConditioned) << ill.condition_number;
  EXPECT_TRUE(ill.HasPose());

  BoardObservation corrupted = obs;
  for (int i = 0; i < corrupted.NumCorners(); i += 3) corrupted.corners[i].pixel.x() += 8.0;
  EXPECT_EQ(EstimateBoardPose(camera, corrupted).quality, BoardPoseQuality::kHighResidual);

  // Collinear corners (one row of a checkerboard): no pose.
  const Board checker = Checkerboard();
  const Rigid3 view = testing::RandomVisibleView(camera, checker, rng, 0.8, 0.3, 54);
  BoardObservation row = testing::ProjectBoard(camera, checker, view, 0.2, rng);
  row.corners.resize(9);
  EXPECT_FALSE(EstimateBoardPose(camera, row).IsUsable());
}

TEST(BoardPose, MirroredCheckerboardIsFlaggedFlipped) {
  Random rng(10);
  const Camera camera = EurocCam0();
  const Board board = Checkerboard();
  CameraObservations observations;
  observations.camera_name = "cam0";
  for (int f = 0; f < 8; ++f) {
    const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, 0.8, 0.6, 54);
    FrameObservations frame;
    frame.frame_id = std::to_string(f);
    frame.result.boards.push_back(testing::ProjectBoard(camera, board, truth, 0.2, rng));
    if (f == 5) frame.result.boards[0] = testing::MirrorCheckerboard(board, frame.result.boards[0]);
    observations.frames.push_back(frame);
  }
  const CameraBoardPoses poses = EstimateBoardPoses(camera, observations);
  ASSERT_EQ(poses.poses.size(), 8u);
  for (const BoardPose& pose : poses.poses) {
    EXPECT_EQ(pose.quality == BoardPoseQuality::kFlipped, pose.frame_id == "5") << pose.frame_id;
  }
  EXPECT_LT(poses.poses[5].rms_px, 0.5);  // it fits: only the facing test catches it
  EXPECT_NE(poses.BriefReport().find("flipped"), std::string::npos);
}

class EurocTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string data = testing::SharedDataDir();
    dir_ = data + "/euroc_cam_april";
    if (data.empty() || !std::filesystem::is_directory(dir_)) {
      GTEST_SKIP() << "../shared/data/euroc_cam_april not found";
    }
  }
  std::string dir_;
};

TEST_F(EurocTest, PosesForAllThirtyFramesWithReferenceIntrinsics) {
  const CameraObservations obs0 = testing::ReadEurocAprilCsvFolder(dir_ + "/cam0", "cam0", 752, 480);
  const CameraObservations obs1 = testing::ReadEurocAprilCsvFolder(dir_ + "/cam1", "cam1", 752, 480);
  ASSERT_EQ(obs0.frames.size(), 30u);
  ASSERT_EQ(obs1.frames.size(), 30u);
  // Reference extrinsics T_cam0_cam1 (EuRoC sensor.yaml).
  Eigen::Matrix3d r;
  r << 0.999997256478, -0.002317135723, -0.000343393121, 0.002312067192, 0.999898048507,
      -0.014090668453, 0.000376008102, 0.014089835847, 0.999900662638;
  const Rigid3 T_cam0_cam1(r, Eigen::Vector3d(0.110074137800, -0.000156612054, 0.000889382785));
  for (PixelNoiseModel noise : {PixelNoiseModel::kResiduals, PixelNoiseModel::kDetectorSigma}) {
    BoardPoseOptions options;
    options.noise_model = noise;
    const CameraBoardPoses p0 = EstimateBoardPoses(EurocCam0(), obs0, options);
    const CameraBoardPoses p1 = EstimateBoardPoses(EurocCam1(), obs1, options);
    EXPECT_EQ(p0.NumUsable(), 30) << p0.BriefReport();
    EXPECT_EQ(p1.NumUsable(), 30) << p1.BriefReport();
    // Stereo consistency: cam0's pose against cam1's mapped through the reference
    // extrinsics; NEES over cov0 + transported cov1 (the reference's own error ignored).
    double max_condition = 0.0;
    for (const BoardPose& pose : p0.poses) max_condition = std::max(max_condition, pose.condition_number);
    for (const BoardPose& pose : p1.poses) max_condition = std::max(max_condition, pose.condition_number);
    std::printf("EuRoC max condition number %.1f\n", max_condition);
    double nees = 0.0, max_rms = 0.0;
    int n = 0;
    for (const BoardPose& pose0 : p0.poses) {
      max_rms = std::max(max_rms, pose0.rms_px);
      const BoardPose* pose1 = p1.Find(pose0.frame_id, 0);
      if (pose1 == nullptr) continue;
      const Rigid3 via1 = T_cam0_cam1 * pose1->T_cam_board;
      const Matrix6d cov = pose0.cov + ComposeCovariance(T_cam0_cam1, Matrix6d::Zero(), pose1->cov);
      const Vector6d e = LogSE3(via1 * pose0.T_cam_board.Inverse());
      nees += e.dot(cov.ldlt().solve(e));
      ++n;
    }
    std::printf("EuRoC (%s sigma): RMS cam0 %.4f px, cam1 %.4f px, worst frame %.4f px, "
                "mean sigma used %.4f px; stereo NEES %.2f over %d frames\n",
                PixelNoiseModelName(noise), p0.RmsPx(), p1.RmsPx(), max_rms,
                p0.poses[0].sigma_px, nees / n, n);
    EXPECT_EQ(n, 30);
    // Measured: cam0 0.29 px, cam1 0.78 px (cam1's first nine frames 0.9-2.3 px).
    EXPECT_LT(p0.RmsPx(), 0.4);
    EXPECT_LT(p1.RmsPx(), 1.0);
    EXPECT_LT(max_condition, 100.0);
  }
}

}  // namespace
}  // namespace rigcal
