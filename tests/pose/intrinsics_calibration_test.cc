// Intrinsics calibration: ground truth recovery on synthetic projections (both
// models), rejection of outlier and mirrored frames, and the real webcam
// checkerboard set against cv::calibrateCamera on the same detections.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pose_test_util.h"
#include "rigcal/detection/board_detector.h"
#include "rigcal/pose/intrinsics_calibration.h"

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
Board Checkerboard(double spacing = 0.04) {
  CheckerboardParams params;
  params.rows = 6;
  params.cols = 9;
  params.row_spacing = params.col_spacing = spacing;
  return MakeCheckerboard(params);
}

CameraObservations SyntheticObservations(const Camera& camera, const Board& board, int frames,
                                         double sigma_px, Random& rng, double distance) {
  CameraObservations observations;
  observations.camera_name = "cam0";
  observations.width = camera.width;
  observations.height = camera.height;
  for (int f = 0; f < frames; ++f) {
    const Rigid3 truth = testing::RandomVisibleView(camera, board, rng, distance, 0.8,
                                                    board.NumCorners() * 2 / 3);
    FrameObservations frame;
    frame.frame_id = std::to_string(f);
    frame.result.status = DetectionStatus::kOk;
    frame.result.boards.push_back(testing::ProjectBoard(camera, board, truth, sigma_px, rng));
    observations.frames.push_back(frame);
  }
  return observations;
}

void ExpectIntrinsicsNear(const Camera& truth, const IntrinsicsCalibrationResult& result,
                          double relative) {
  ASSERT_TRUE(result.success) << result.message;
  const Eigen::VectorXd sd = result.StdDev();
  ASSERT_EQ(sd.size(), 8);
  for (int i = 0; i < 4; ++i) {
    const double error = result.camera.params[i] - truth.params[i];
    EXPECT_LT(std::abs(error), relative * truth.params[i]) << "param " << i;
    EXPECT_LT(std::abs(error), 4.0 * sd(i)) << "param " << i << " sigma " << sd(i);
  }
  for (int i = 4; i < 8; ++i) {
    EXPECT_LT(std::abs(result.camera.params[i] - truth.params[i]), 4.0 * sd(i) + 1e-9)
        << "param " << i << " sigma " << sd(i);
  }
}

TEST(IntrinsicsCalibration, RecoversRadtanAndEquidistantCameras) {
  const Board grid = MakeAprilGrid(AprilGridParams());
  int seed = 20;
  for (const Camera& truth : {EurocCam0(), EquiCamera()}) {
    Random rng(++seed);
    const CameraObservations obs = SyntheticObservations(truth, grid, 25, 0.2, rng, 0.9);
    const IntrinsicsCalibrationResult result = CalibrateIntrinsics(truth.model_id, obs);
    std::printf("%s", result.BriefReport().c_str());
    ExpectIntrinsicsNear(truth, result, 1e-3);
    EXPECT_TRUE(result.rejected.empty());
    EXPECT_NEAR(result.rms_px, 0.2 * std::sqrt(2.0), 0.02);  // per-corner 2D RMS of sigma 0.2
    EXPECT_EQ(result.poses.size(), 25u);
  }
}

TEST(IntrinsicsCalibration, RejectsOutlierAndMirroredFrames) {
  const Camera truth = EurocCam0();
  const Board board = Checkerboard();
  Random rng(30);
  CameraObservations obs = SyntheticObservations(truth, board, 20, 0.2, rng, 0.7);
  // Frame 4: wrong correspondences (corner ids shifted by one column).
  for (CornerObservation& c : obs.frames[4].result.boards[0].corners) {
    c.pixel += Eigen::Vector2d(rng.Normal(4.0), rng.Normal(4.0));
  }
  // Frame 11: mirrored ordering (a flipped checkerboard).
  obs.frames[11].result.boards[0] =
      testing::MirrorCheckerboard(board, obs.frames[11].result.boards[0]);
  // Frame 15: too few corners.
  obs.frames[15].result.boards[0].corners.resize(5);
  const IntrinsicsCalibrationResult result = CalibrateIntrinsics(truth.model_id, obs);
  std::printf("%s", result.BriefReport().c_str());
  ASSERT_TRUE(result.success);
  std::vector<std::string> rejected;
  for (const RejectedFrame& r : result.rejected) rejected.push_back(r.frame_id);
  std::sort(rejected.begin(), rejected.end());
  EXPECT_EQ(rejected, (std::vector<std::string>{"11", "15", "4"}));
  EXPECT_EQ(result.num_frames_used, 17);
  ExpectIntrinsicsNear(truth, result, 5e-3);  // 918 corners: cy sigma is 1.1 px
}

TEST(IntrinsicsCalibration, TooFewFramesFails) {
  const Camera truth = EurocCam0();
  Random rng(31);
  const CameraObservations obs =
      SyntheticObservations(truth, MakeAprilGrid(AprilGridParams()), 2, 0.2, rng, 0.9);
  const IntrinsicsCalibrationResult result = CalibrateIntrinsics(truth.model_id, obs);
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("min_frames"), std::string::npos);
}

// cv::calibrateCamera with the same 4-coefficient radtan model; per-corner RMS.
double OpenCvRms(const CameraObservations& obs, Camera* camera) {
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const FrameObservations& frame : obs.frames) {
    for (const BoardObservation& board : frame.result.boards) {
      object_points.emplace_back();
      image_points.emplace_back();
      for (const CornerObservation& c : board.corners) {
        object_points.back().emplace_back(c.point_in_board.x(), c.point_in_board.y(), 0.0f);
        image_points.back().emplace_back(c.pixel.x(), c.pixel.y());
      }
    }
  }
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms =
      cv::calibrateCamera(object_points, image_points, cv::Size(obs.width, obs.height), k, d,
                          rvecs, tvecs, cv::CALIB_FIX_K3);
  *camera = {CameraModelId::kPinholeRadtan, obs.width, obs.height,
             {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2),
              d.at<double>(0), d.at<double>(1), d.at<double>(2), d.at<double>(3)}};
  return rms;
}

TEST(IntrinsicsCalibration, WebcamCheckerboardNoWorseThanOpenCv) {
  const std::string dir = testing::SharedDataDir() + "/sourishg_stereo_9x6";
  if (testing::SharedDataDir().empty() || !std::filesystem::is_directory(dir)) {
    GTEST_SKIP() << "../shared/data/sourishg_stereo_9x6 not found";
  }
  const TargetSet targets({Checkerboard(0.02423)});
  BoardDetector detector(targets, DetectorOptions());
  for (const std::string prefix : {"left", "right"}) {
    CameraObservations obs;
    obs.camera_name = prefix;
    for (int i = 1; i <= 29; ++i) {
      cv::Mat gray;
      FrameObservations frame;
      frame.frame_id = std::to_string(i);
      frame.result = detector.DetectFile(dir + "/" + prefix + std::to_string(i) + ".jpg", 0, 0,
                                         &gray);
      obs.width = gray.cols;
      obs.height = gray.rows;
      if (!frame.result.boards.empty()) obs.frames.push_back(frame);
    }
    ASSERT_GE(obs.frames.size(), 20u) << prefix;
    Camera cv_camera;
    const double cv_rms = OpenCvRms(obs, &cv_camera);
    const IntrinsicsCalibrationResult ours = CalibrateIntrinsics(CameraModelId::kPinholeRadtan, obs);
    IntrinsicsCalibrationOptions all_frames;
    all_frames.max_rejection_rounds = 0;
    all_frames.reject_flipped = false;
    const IntrinsicsCalibrationResult ours_all =
        CalibrateIntrinsics(CameraModelId::kPinholeRadtan, obs, all_frames);
    std::printf("webcam %s: %zu frames detected; cv::calibrateCamera RMS %.6f px (fx %.3f); "
                "rigcal %.6f px on all frames (fx %.3f), %.6f px on %d kept frames (fx %.3f, "
                "%zu rejected)\n",
                prefix.c_str(), obs.frames.size(), cv_rms, cv_camera.fx(), ours_all.rms_px,
                ours_all.camera.fx(), ours.rms_px, ours.num_frames_used, ours.camera.fx(),
                ours.rejected.size());
    std::printf("%s", ours.BriefReport().c_str());
    ASSERT_TRUE(ours.success && ours_all.success);
    // Same frames, same model, same objective: no worse than OpenCV (to 0.1%).
    EXPECT_LE(ours_all.rms_px, cv_rms * 1.001);
    EXPECT_LE(ours.rms_px, cv_rms * 1.001);
  }
}

}  // namespace
}  // namespace rigcal
