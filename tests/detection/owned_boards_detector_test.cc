// ChArUco and circle-grid detection on renders (issue 20), measured against the truth and
// side by side with OpenCV's own pipelines on the same images:
// cv::aruco::interpolateCornersCharuco (after detectMarkers) and cv::findCirclesGrid.
#include <filesystem>
#include <iostream>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "detection_test_util.h"
#include "rigcal/detection/charuco_detector.h"
#include "rigcal/detection/circlegrid_detector.h"
#include "rigcal/io/target_yaml.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

std::string RenderedSet(const std::string& name) {
  const std::string dir = std::string(RIGCAL_RENDERED_DIR) + "/" + name;
  return fs::exists(dir + "/groundtruth/corners.csv") ? dir : "";
}

// Runs `detect` on every image of a rendered set and matches it with the truth.
template <typename Detect>
testing::MatchStats MatchSet(const std::string& dir, const TargetSet& targets, Detect detect) {
  const testing::CornerTruth truth = testing::ReadCornerTruth(dir + "/groundtruth/corners.csv");
  testing::MatchStats stats;
  for (int cam = 0; fs::exists(dir + "/cam" + std::to_string(cam)); ++cam) {
    for (const auto& e : fs::directory_iterator(dir + "/cam" + std::to_string(cam))) {
      const auto it = truth.find({e.path().stem().string(), cam});
      const std::map<int, Eigen::Vector2d> none;
      stats.Add(testing::Match(targets, it == truth.end() ? none : it->second,
                               detect(cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE))));
    }
  }
  return stats;
}

// OpenCV's ChArUco corners (testing::OpenCvCharucoCorners) as a detection result.
DetectionResult OpenCvCharuco(const Board& board, const cv::Mat& gray, bool unshift) {
  DetectionResult result;
  BoardObservation obs;
  obs.board_id = board.id();
  for (const auto& [id, pixel] : testing::OpenCvCharucoCorners(board, gray, unshift)) {
    CornerObservation c;
    c.corner_id = id;
    c.pixel = pixel;
    obs.corners.push_back(c);
  }
  if (!obs.corners.empty()) result.boards.push_back(obs);
  return result;
}

TEST(OwnedBoards, CharucoOnRenderedStereoSetBeatsOpenCv) {
  const std::string dir = RenderedSet("stereo_charuco");
  ASSERT_FALSE(dir.empty()) << "render fixture stereo_charuco missing";
  const TargetSet targets = ReadTargetYaml(dir + "/target.yaml");
  ASSERT_TRUE(targets.board(0).IsCharuco());
  const CharucoDetector detector(targets, CharucoDetectorOptions());
  const testing::MatchStats ours =
      MatchSet(dir, targets, [&](const cv::Mat& g) { return detector.Detect(g); });
  const testing::MatchStats opencv = MatchSet(
      dir, targets, [&](const cv::Mat& g) { return OpenCvCharuco(targets.board(0), g, false); });
  const testing::MatchStats unshifted = MatchSet(
      dir, targets, [&](const cv::Mat& g) { return OpenCvCharuco(targets.board(0), g, true); });
  std::cout << "[ charuco ] rigcal: " << ours.ToString() << "\n[ charuco ] OpenCV "
            << "interpolateCornersCharuco: " << opencv.ToString()
            << "\n[ charuco ] the same less OpenCV 4.6's +0.5 px shift: " << unshifted.ToString()
            << "\n";
  EXPECT_GT(opencv.Rms(), 0.6);  // the half-pixel shift: 0.69 px
  EXPECT_EQ(ours.wrong, 0);
  EXPECT_GE(ours.Recall(), 0.99);  // measured 0.995
  EXPECT_LE(ours.Rms(), 0.012);    // measured 0.0085 px (RMS of the 2D error)
  EXPECT_LT(ours.Rms(), 0.5 * unshifted.Rms());
  EXPECT_GE(ours.Recall(), opencv.Recall() - 0.01);
}

TEST(OwnedBoards, AsymmetricCircleGridOnRenderedStereoSetBeatsOpenCv) {
  const std::string dir = RenderedSet("stereo_acircles");
  ASSERT_FALSE(dir.empty()) << "render fixture stereo_acircles missing";
  const TargetSet targets = ReadTargetYaml(dir + "/target.yaml");
  ASSERT_TRUE(targets.board(0).IsCircleGrid());
  const CircleGridDetector ours_detector(targets, CircleGridDetectorOptions());
  CircleGridDetectorOptions no_correction;
  no_correction.correct_perspective = false;
  const CircleGridDetector centroid_only(targets, no_correction);
  CircleGridDetectorOptions raw;
  raw.refine_centers = false;  // cv::findCirclesGrid's centres, labelled by rigcal
  const CircleGridDetector opencv_detector(targets, raw);
  const testing::MatchStats ours =
      MatchSet(dir, targets, [&](const cv::Mat& g) { return ours_detector.Detect(g); });
  const testing::MatchStats centroids =
      MatchSet(dir, targets, [&](const cv::Mat& g) { return centroid_only.Detect(g); });
  const testing::MatchStats opencv =
      MatchSet(dir, targets, [&](const cv::Mat& g) { return opencv_detector.Detect(g); });
  std::cout << "[ circles ] rigcal: " << ours.ToString()
            << "\n[ circles ] rigcal without the centroid offsets: " << centroids.ToString()
            << "\n[ circles ] OpenCV findCirclesGrid: " << opencv.ToString() << "\n";
  EXPECT_EQ(ours.wrong, 0);
  EXPECT_GE(ours.Recall(), 0.995);  // measured 0.9997
  EXPECT_LE(ours.Rms(), 0.008);     // measured 0.0065 px (RMS of the 2D error)
  EXPECT_LT(ours.Rms(), centroids.Rms());
  EXPECT_LT(ours.Rms(), 0.25 * opencv.Rms());
}

// Two-row grids and images of noise: no exception escapes (OpenCV's circle-grid finder asserts
// on some small layouts), at most warnings.
TEST(OwnedBoards, SmallGridsAndNoiseImagesNeverThrow) {
  CircleGridParams p;
  p.rows = 2;
  p.cols = 3;
  p.spacing = 0.03;
  p.asymmetric = true;
  CircleGridParams q = p;
  q.asymmetric = false;
  CharucoParams c;
  c.squares_x = c.squares_y = 3;
  c.dictionary = "DICT_4X4_50";
  const TargetSet targets({MakeCircleGrid(p, 0), MakeCircleGrid(q, 1), MakeCharucoBoard(c, 2)});
  const CircleGridDetector circles(targets, CircleGridDetectorOptions());
  const CharucoDetector charuco(targets, CharucoDetectorOptions());
  cv::Mat noise(240, 320, CV_8UC1);
  cv::RNG rng(7);
  for (int i = 0; i < 20; ++i) {
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    if (i % 2) cv::threshold(noise, noise, 200, 255, cv::THRESH_BINARY);  // sparse dark blobs
    EXPECT_NO_THROW(circles.Detect(noise));
    EXPECT_NO_THROW(charuco.Detect(noise));
  }
}

}  // namespace
}  // namespace rigcal
