// The rendered stereo sets of test_images/ (rendered again here with all 30
// frames of their trajectories), detected with rigcal's detectors:
//  - intrinsics calibrated per camera within 0.1% (fx, fy, cx, cy) of the
//    ground-truth camchain;
//  - board poses (true intrinsics) whose NEES against groundtruth/
//    cam_board_poses.csv averages 6 +- 1, for both pixel-noise models;
//  - with calibrated intrinsics, pose NEES with and without the intrinsics'
//    covariance (CovarianceWithIntrinsics), the NEES of the Model C input's
//    stacked motions (MakeMotionPairs with / without Sigma_K) and of Model C's
//    extrinsics (printed; loose bounds on the propagated ones).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "rigcal/detection/board_detector.h"
#include "rigcal/estimation/model_ax_xb.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/pose/board_odometry.h"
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
  std::vector<CameraBoardPoses> calibrated_poses(dataset.NumCameras());
  std::vector<Eigen::MatrixXd> intrinsics_cov(dataset.NumCameras());
  std::vector<CameraObservations> observations(dataset.NumCameras());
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
    observations[c] = obs;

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
        const bool calibrated = camera == &calib.camera;
        double nees = 0.0, nees_k = 0.0, sigma = 0.0;
        int n = 0;
        for (const BoardPose& pose : poses.poses) {
          const auto it = true_poses.find({pose.frame_id, c, pose.board_id});
          if (!pose.IsUsable() || it == true_poses.end()) continue;
          nees += BoardPoseNees(pose, it->second);
          if (calibrated) nees_k += BoardPoseNees(pose, it->second, calib.covariance);
          sigma += pose.sigma_px;
          ++n;
        }
        ASSERT_GT(n, 20);
        nees /= n;
        std::printf("  NEES (%s sigma, mean %.4f px; %s intrinsics): %.2f over %d poses, "
                    "RMS %.4f px\n",
                    PixelNoiseModelName(noise), sigma / n, calibrated ? "calibrated" : "true",
                    nees, n, poses.RmsPx());
        if (calibrated) {
          std::printf("    with the intrinsics' covariance (CovarianceWithIntrinsics): %.2f\n",
                      nees_k / n);
          // Measured 0.9-5.6 on both sets (Sigma_K is conservative on the checkerboard).
          EXPECT_LT(nees_k / n, 9.0) << obs.camera_name;
          if (noise == PixelNoiseModel::kResiduals) {
            calibrated_poses[c] = poses;
            intrinsics_cov[c] = calib.covariance;
          }
        }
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
  // Model C input of cam0 -> cam1 from the calibrated poses: NEES of each
  // camera's stacked motions (per motion) under the block-diagonal (exact
  // intrinsics) and the intrinsics-propagated joint covariance.
  ASSERT_FALSE(calibrated_poses[0].poses.empty());
  const int board = calibrated_poses[0].poses.front().board_id;
  const FrameSynchronization frames = SynchronizeFrames(observations);
  for (MotionPairSelection selection :
       {MotionPairSelection::kConsecutive, MotionPairSelection::kLargeRotation}) {
    BoardOdometryOptions options;
    options.selection = selection;
    for (const bool with_k : {false, true}) {
      const ModelCInput input =
          with_k ? MakeMotionPairs(calibrated_poses[0], board, calibrated_poses[1], board, frames,
                                   options,
                                   intrinsics_cov[0], intrinsics_cov[1])
                 : MakeMotionPairs(calibrated_poses[0], board, calibrated_poses[1], board, frames,
                                   options);
      ASSERT_GE(input.motions.size(), 20u);
      std::printf("%s: Model C motions (%s, %zu), calibrated intrinsics, %s:", GetParam().c_str(),
                  MotionPairSelectionName(selection), input.motions.size(),
                  with_k ? "joint with Sigma_K" : "exact intrinsics");
      for (int c = 0; c < 2; ++c) {
        const Eigen::MatrixXd& joint = c == 0 ? input.joint.a : input.joint.b;
        Eigen::VectorXd e(6 * input.motions.size());
        for (size_t k = 0; k < input.motions.size(); ++k) {
          const MotionPair& m = input.motions[k];
          const Rigid3 P_from = true_poses.at({frames.frame_ids[m.from], c, board}).Inverse();
          const Rigid3 P_to = true_poses.at({frames.frame_ids[m.to], c, board}).Inverse();
          const Rigid3& estimate = c == 0 ? m.a.pose : m.b.pose;
          e.segment<6>(6 * k) = LogSE3(estimate * (P_from.Inverse() * P_to).Inverse());
        }
        const double nees = e.dot(joint.llt().solve(e)) / input.motions.size();
        std::printf(" cam%d NEES %.2f", c, nees);
        if (with_k) {
          EXPECT_GT(nees, 1.5) << "cam" << c;
          EXPECT_LT(nees, 9.0) << "cam" << c;
        }
      }
      std::printf("\n");
      // Model C itself (X = T_cam0_cam1) against the true extrinsics.
      ASSERT_TRUE(truth.cameras[1].T_cn_cnm1.has_value());
      const Rigid3 X_true = truth.cameras[1].T_cn_cnm1->Inverse();
      const EstimationResult x = EstimateModelC(input.motions, EstimatorOptions(), input.joint);
      if (x.IsUsable()) {
        const Vector6d e = LogSE3(x.T_a_b * X_true.Inverse());
        const double xi_error = x.T_a_b.translation.norm() - X_true.translation.norm();
        std::printf("    Model C: NEES %.2f (6 dof), |xi| error %.3f mm = %.2f sigma_xi "
                    "(%.3f mm), rotation error %.4f deg\n",
                    e.dot(x.cov.ldlt().solve(e)), 1e3 * xi_error,
                    xi_error / SigmaTranslationNorm(x.T_a_b, x.cov),
                    1e3 * SigmaTranslationNorm(x.T_a_b, x.cov),
                    RotationDistance(x.T_a_b, X_true) * 180.0 / M_PI);
      } else {
        std::printf("    Model C: %s\n", x.message.c_str());
      }
    }
  }
  EXPECT_NEAR(set_nees / set_poses, 6.0, 1.0);
  std::printf("%s: render %.1f s, total %.1f s\n", GetParam().c_str(), render_s,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

INSTANTIATE_TEST_SUITE_P(Sets, TestImagesTest,
                         ::testing::Values("stereo_checkerboard", "stereo_aprilgrid"));

}  // namespace
}  // namespace rigcal
