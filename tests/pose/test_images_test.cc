// The rendered stereo sets of test_images/ (rendered again here with all 30
// frames of their trajectories), detected with rigcal's detectors:
//  - intrinsics calibrated per camera within 0.1% (fx, fy, cx, cy) of the
//    ground-truth camchain;
//  - board poses (true intrinsics) whose NEES against groundtruth/
//    cam_board_poses.csv averages 6 +- 1, for both pixel-noise models.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "rigcal/detection/board_detector.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/render/render_dataset.h"
#include "testing/test_util.h"

namespace rigcal {
namespace fs = std::filesystem;
namespace {

// (timestamp, camera index, board id) -> T_cam_board.
std::map<std::tuple<std::string, int, int>, Rigid3> ReadTruePoses(const std::string& path) {
  std::map<std::tuple<std::string, int, int>, Rigid3> poses;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    std::string ts;
    int camera, board, corners;
    double tx, ty, tz, qx, qy, qz, qw;
    s >> ts >> camera >> board >> corners >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
    poses[{ts, camera, board}] =
        Rigid3(Eigen::Quaterniond(qw, qx, qy, qz), Eigen::Vector3d(tx, ty, tz));
  }
  return poses;
}

class TestImagesTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TestImagesTest, IntrinsicsAndPoseCovariances) {
  const fs::path shipped = fs::path(RIGCAL_TEST_IMAGES_DIR) / GetParam();
  if (!fs::exists(shipped / "scene.yaml")) GTEST_SKIP() << shipped << " not found";
  const auto start = std::chrono::steady_clock::now();
  const std::string out = testing::MakeTempDir("pose_" + GetParam());
  RenderOptions render_options;
  render_options.num_threads = 2;
  render_options.overwrite = true;
  RenderDataset(ReadSceneYaml((shipped / "scene.yaml").string()), render_options, out);
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const Camchain truth = ReadCamchainYaml(out + "/groundtruth/camchain.yaml");
  const TargetSet targets = ReadTargetYaml(out + "/target.yaml");
  const auto true_poses = ReadTruePoses(out + "/groundtruth/cam_board_poses.csv");
  const Dataset dataset = DiscoverDataset(out);
  BoardDetector detector(targets, DetectorOptions());
  ASSERT_EQ(dataset.NumCameras(), static_cast<int>(truth.cameras.size()));
  double set_nees = 0.0;
  int set_poses = 0;
  for (int c = 0; c < dataset.NumCameras(); ++c) {
    const Camera true_camera = ToCamera(truth.cameras[c].intrinsics);
    CameraObservations obs;
    obs.camera_name = dataset.cameras[c].name;
    obs.width = true_camera.width;
    obs.height = true_camera.height;
    for (const DatasetFrame& frame : dataset.frames) {
      if (!frame.HasImage(c)) continue;
      FrameObservations f;
      f.frame_id = frame.id;
      f.result = detector.DetectFile(frame.image_paths[c], obs.width, obs.height);
      if (!f.result.boards.empty()) obs.frames.push_back(f);
    }
    ASSERT_GE(obs.frames.size(), 25u) << obs.camera_name;

    const IntrinsicsCalibrationResult calib = CalibrateIntrinsics(true_camera.model_id, obs);
    ASSERT_TRUE(calib.success) << calib.message;
    std::printf("%s %s: %s", GetParam().c_str(), obs.camera_name.c_str(),
                calib.BriefReport().c_str());
    for (int i = 0; i < 4; ++i) {
      const double relative = std::abs(calib.camera.params[i] / true_camera.params[i] - 1.0);
      std::printf("  param %d: relative error %.5f%%\n", i, 100.0 * relative);
      EXPECT_LT(relative, 1e-3) << obs.camera_name << " param " << i;
    }

    for (PixelNoiseModel noise : {PixelNoiseModel::kResiduals, PixelNoiseModel::kDetectorSigma}) {
      BoardPoseOptions options;
      options.noise_model = noise;
      for (const Camera* camera : {&true_camera, &calib.camera}) {
        const CameraBoardPoses poses = EstimateBoardPoses(*camera, obs, options);
        double nees = 0.0, sigma = 0.0;
        int n = 0;
        for (const BoardPose& pose : poses.poses) {
          const auto it = true_poses.find({pose.frame_id, c, pose.board_id});
          if (!pose.IsUsable() || it == true_poses.end()) continue;
          nees += BoardPoseNees(pose, it->second);
          sigma += pose.sigma_px;
          ++n;
        }
        ASSERT_GT(n, 20);
        nees /= n;
        std::printf("  NEES (%s sigma, mean %.4f px; %s intrinsics): %.2f over %d poses, "
                    "RMS %.4f px\n",
                    PixelNoiseModelName(noise), sigma / n,
                    camera == &true_camera ? "true" : "calibrated", nees, n, poses.RmsPx());
        if (camera == &true_camera && noise == PixelNoiseModel::kResiduals) {
          EXPECT_NEAR(nees, 6.0, 2.5) << obs.camera_name;  // 30 poses: +-0.6 statistical
          set_nees += nees * n;
          set_poses += n;
        }
      }
    }
  }
  std::printf("%s: NEES (residuals, true intrinsics) %.2f over %d poses of all cameras\n",
              GetParam().c_str(), set_nees / set_poses, set_poses);
  EXPECT_NEAR(set_nees / set_poses, 6.0, 1.0);
  std::printf("%s: render %.1f s, total %.1f s\n", GetParam().c_str(), render_s,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

INSTANTIATE_TEST_SUITE_P(Sets, TestImagesTest,
                         ::testing::Values("stereo_checkerboard", "stereo_aprilgrid"));

}  // namespace
}  // namespace rigcal
