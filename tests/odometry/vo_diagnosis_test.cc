// Sequences the odometry cannot (fully) use come back with a status and a
// sentence naming the frames, never an exception or a number: no texture, no
// motion, pure rotation, tracking lost, unreadable images; plus option
// checks and determinism across OpenCV thread counts.
#include <cmath>
#include <cstdio>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/util/random.h"
#include "testing/test_util.h"
#include "textured_room.h"

namespace rigcal {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Writes `count` images made by `make(i)` as frame_%04d.png into `dir`.
template <typename Make>
void WriteImages(const std::string& dir, int count, Make make, std::vector<std::string>* ids,
                 std::vector<std::string>* paths) {
  for (int i = 0; i < count; ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "%04d", i);
    ids->push_back(id);
    paths->push_back(dir + "/frame_" + id + ".png");
    cv::imwrite(paths->back(), make(i));
  }
}

TEST(VoDiagnosis, FlatImagesHaveNoTexture) {
  const Camera camera = testing::EurocCamera(true);
  std::vector<std::string> ids, paths;
  WriteImages(testing::MakeTempDir("vo_flat"), 20, [&](int i) {
    cv::Mat image(camera.height, camera.width, CV_8U, cv::Scalar(128));
    Random rng(i + 1);
    for (int v = 0; v < image.rows; ++v) {
      for (int u = 0; u < image.cols; ++u) {
        image.at<uchar>(v, u) = static_cast<uchar>(std::lround(128 + rng.Normal(2.0)));
      }
    }
    return image;
  }, &ids, &paths);
  const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
  std::cout << VoStatusName(result.status) << ": " << result.message << "\n";
  EXPECT_EQ(result.status, VoStatus::kNoTexture);
  EXPECT_TRUE(Contains(result.message, "no texture in frames 0000..0019")) << result.message;
  EXPECT_TRUE(Contains(result.message, "min_features = 40")) << result.message;
  EXPECT_FALSE(result.IsUsable());
  EXPECT_EQ(result.stats.frames_read, 20);
  EXPECT_EQ(result.stats.frames_localised, 0);
  for (bool localised : result.localised) EXPECT_FALSE(localised);
  EXPECT_THROW(VisualOdometryMotions(result, {{"0000", "0005"}}), CheckError);
}

TEST(VoDiagnosis, IdenticalFramesHaveNoParallax) {
  const Camera camera = testing::EurocCamera(true);
  const cv::Mat image =
      testing::MakeTestRoom().Render(camera, testing::SmoothTrajectory(1)[0], {}, 5);
  std::vector<std::string> ids, paths;
  WriteImages(testing::MakeTempDir("vo_still"), 25, [&](int) { return image; }, &ids, &paths);
  const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
  std::cout << VoStatusName(result.status) << ": " << result.message << "\n";
  EXPECT_EQ(result.status, VoStatus::kNoParallax);
  EXPECT_TRUE(Contains(result.message, "cannot initialise on frames 0000..0024")) << result.message;
  EXPECT_TRUE(Contains(result.message, "0.00 deg")) << result.message;
  EXPECT_TRUE(Contains(result.message, "scale are unobservable")) << result.message;
  EXPECT_FALSE(result.IsUsable());
  EXPECT_GE(result.stats.median_tracked_features, 300);  // textured, just not moving
}

TEST(VoDiagnosis, PureRotationHasNoParallax) {
  // The test trajectory's rotations (1-4 deg per frame) without translation.
  const Camera camera = testing::EurocCamera(false);
  const std::vector<Rigid3> truth = testing::SmoothTrajectory(40, 1.0, 0.0);
  std::vector<std::string> ids, paths;
  testing::WriteSequence(testing::MakeTestRoom(), camera, truth,
                         testing::MakeTempDir("vo_rotation"), {}, 3, &ids, &paths);
  const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
  std::cout << VoStatusName(result.status) << ": " << result.message << "\n";
  EXPECT_EQ(result.status, VoStatus::kNoParallax);
  EXPECT_TRUE(Contains(result.message, "0.00 deg")) << result.message;
  EXPECT_TRUE(Contains(result.message, "a pure rotation explains the flow to within 0.0"))
      << result.message;
  EXPECT_FALSE(result.IsUsable());
}

TEST(VoDiagnosis, LostTrackingNamesTheFrameAndKeepsTheFramesBefore) {
  // 45 frames of the test trajectory, then the camera faces the other way.
  const Camera camera = testing::EurocCamera(true);
  std::vector<Rigid3> truth = testing::SmoothTrajectory(60);
  for (int i = 45; i < 60; ++i) {
    truth[i] = Rigid3(Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d::Zero()) *
               truth[i];
  }
  std::vector<std::string> ids, paths;
  testing::WriteSequence(testing::MakeTestRoom(), camera, truth, testing::MakeTempDir("vo_lost"),
                         {}, 4, &ids, &paths);
  const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
  std::cout << VoStatusName(result.status) << ": " << result.message << "\n";
  ASSERT_EQ(result.status, VoStatus::kLost);
  EXPECT_TRUE(Contains(result.message, "tracking lost at frame 0045")) << result.message;
  EXPECT_TRUE(Contains(result.message, "frames 0045..0059 are not localised")) << result.message;
  EXPECT_TRUE(result.IsUsable());
  EXPECT_GE(result.stats.frames_localised, 43);
  for (int i = 45; i < 60; ++i) EXPECT_FALSE(result.localised[i]) << i;
  // The frames before the loss still give motions.
  const CameraMotions motions = VisualOdometryMotions(result, {{"0005", "0020"}, {"0040", "0050"}});
  ASSERT_EQ(motions.motions.size(), 1u);
  const Rigid3 m_true = truth[5].Inverse() * truth[20];
  EXPECT_LT(RotationDistance(motions.motions[0].pose, m_true), 0.02 * M_PI / 180);
}

TEST(VoDiagnosis, UnreadableImagesAreSkippedAndNamed) {
  const Camera camera = testing::EurocCamera(false);
  const std::vector<Rigid3> truth = testing::SmoothTrajectory(40);
  const std::string dir = testing::MakeTempDir("vo_unreadable");
  std::vector<std::string> ids, paths;
  testing::WriteSequence(testing::MakeTestRoom(), camera, truth, dir, {}, 6, &ids, &paths);
  testing::WriteTextFile(paths[12], "not an image");
  paths[20] = dir + "/missing.png";
  cv::imwrite(paths[28], cv::Mat(100, 100, CV_8U, cv::Scalar(0)));
  // A truncated PNG: imread would decode its top and fill the rest with grey.
  const std::string png = ReadFileToString(paths[33]);
  testing::WriteTextFile(paths[33], png.substr(0, png.size() / 2));
  const VisualOdometryResult result = RunMonocularOdometry(camera, ids, paths);
  std::cout << VoStatusName(result.status) << ": " << result.message << "\n";
  ASSERT_EQ(result.status, VoStatus::kOk) << result.message;
  ASSERT_EQ(result.skipped_images.size(), 4u);
  EXPECT_TRUE(Contains(result.skipped_images[0], paths[12] + ": not a readable image (not a decodable image)"));
  EXPECT_TRUE(Contains(result.skipped_images[1], "missing.png"));
  EXPECT_TRUE(Contains(result.skipped_images[2], "100x100 pixels, the camera is 752x480"));
  EXPECT_TRUE(Contains(result.skipped_images[3], paths[33] + ": not a readable image (truncated PNG"));
  EXPECT_TRUE(Contains(result.message, "4 images skipped")) << result.message;
  EXPECT_EQ(result.stats.frames_read, 36);
  EXPECT_EQ(result.stats.frames_localised, 36);
  EXPECT_FALSE(result.localised[33]);
  EXPECT_FALSE(result.localised[12]);
  EXPECT_FALSE(result.localised[20]);
  EXPECT_TRUE(result.localised[21]);
  std::vector<std::pair<std::string, std::string>> skipped;
  const CameraMotions motions =
      VisualOdometryMotions(result, {{"0010", "0012"}, {"0010", "0025"}}, {}, &skipped);
  EXPECT_EQ(motions.motions.size(), 1u);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].second, "0012");
}

TEST(VoDiagnosis, OptionsAndArgumentsAreChecked) {
  const Camera camera = testing::EurocCamera(false);
  EXPECT_THROW(RunMonocularOdometry(camera, {"a", "b"}, {"a.png"}), InputError);
  Camera bad = camera;
  bad.params[0] = -1.0;
  EXPECT_THROW(RunMonocularOdometry(bad, {"a"}, {"a.png"}), InputError);
  auto field_of = [](const VisualOdometryOptions& options) {
    try {
      options.Check();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string();
  };
  VisualOdometryOptions options;
  EXPECT_EQ(field_of(options), "");
  options.klt_window_px = 20;
  EXPECT_EQ(field_of(options), "VisualOdometryOptions.klt_window_px");
  options = {};
  options.keyframe_tracked_ratio = 1.0;
  EXPECT_EQ(field_of(options), "VisualOdometryOptions.keyframe_tracked_ratio");
  options = {};
  options.min_pnp_inliers = 3;
  EXPECT_EQ(field_of(options), "VisualOdometryOptions.min_pnp_inliers");
  options = {};
  options.patch_window_px = 4;
  EXPECT_EQ(field_of(options), "VisualOdometryOptions.patch_window_px");
  EXPECT_THROW(RunMonocularOdometry(camera, {"a"}, {"a.png"}, options), InputError);
  // Fewer than two readable images.
  const VisualOdometryResult none = RunMonocularOdometry(camera, {"a"}, {"/nonexistent.png"});
  EXPECT_EQ(none.status, VoStatus::kNoImages);
  EXPECT_TRUE(Contains(none.message, "only 0 of 1 images are readable")) << none.message;
}

TEST(VoDiagnosis, ResultsDoNotDependOnThreadsOrTheGlobalRng) {
  const Camera camera = testing::EurocCamera(true);
  const std::vector<Rigid3> truth = testing::SmoothTrajectory(30);
  std::vector<std::string> ids, paths;
  testing::WriteSequence(testing::MakeTestRoom(), camera, truth,
                         testing::MakeTempDir("vo_determinism"), {}, 7, &ids, &paths);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  cv::setRNGSeed(1);
  const VisualOdometryResult a = RunMonocularOdometry(camera, ids, paths);
  cv::setNumThreads(std::max(2, threads));
  cv::setRNGSeed(12345);
  cv::theRNG().next();
  const VisualOdometryResult b = RunMonocularOdometry(camera, ids, paths);
  cv::setNumThreads(threads);
  ASSERT_EQ(a.status, VoStatus::kOk) << a.message;
  ASSERT_EQ(b.status, a.status);
  for (size_t i = 0; i < ids.size(); ++i) {
    ASSERT_EQ(a.localised[i], b.localised[i]);
    EXPECT_EQ(a.T_world_cam[i].ToMatrix(), b.T_world_cam[i].ToMatrix()) << i;
  }
  EXPECT_EQ(a.pose_cov, b.pose_cov);
}

}  // namespace
}  // namespace rigcal
