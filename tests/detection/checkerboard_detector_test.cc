#include "rigcal/detection/checkerboard_detector.h"

#include <filesystem>
#include <iostream>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "detection_test_util.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/random.h"
#include "synthetic_board.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

TargetSet Checkerboard(int cols, int rows) {
  CheckerboardParams p;
  p.cols = cols;
  p.rows = rows;
  p.row_spacing = p.col_spacing = 0.04;
  return TargetSet({MakeCheckerboard(p)});
}

std::map<int, Eigen::Vector2d> Corners(const DetectionResult& r) {
  std::map<int, Eigen::Vector2d> out;
  for (const auto& b : r.boards)
    for (const auto& c : b.corners) out[c.corner_id] = c.pixel;
  return out;
}

// The real webcam stereo set: the 9x6 board in all 29 pairs, with corner 0 on
// the same physical corner in both cameras of every pair.
TEST(CheckerboardDetector, RealWebcamStereoSetAllPairs) {
  const std::string dir = testing::SharedDataDir("sourishg_stereo_9x6");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/sourishg_stereo_9x6 is missing";
  const TargetSet targets = Checkerboard(9, 6);
  CheckerboardDetector detector(targets, CheckerboardDetectorOptions());
  int pairs = 0;
  for (int i = 1; i <= 29; ++i) {
    SCOPED_TRACE(i);
    const cv::Mat left = cv::imread(dir + "/left" + std::to_string(i) + ".jpg", cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(dir + "/right" + std::to_string(i) + ".jpg", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(left.empty());
    ASSERT_FALSE(right.empty());
    const auto l = Corners(detector.Detect(left)), r = Corners(detector.Detect(right));
    ASSERT_EQ(l.size(), 54u);
    ASSERT_EQ(r.size(), 54u);
    EXPECT_LT((l.at(0) - r.at(0)).norm(), (l.at(0) - r.at(53)).norm());
    EXPECT_LT((l.at(8) - r.at(8)).norm(), (l.at(8) - r.at(45)).norm());
    ++pairs;
  }
  EXPECT_EQ(pairs, 29);
}

TEST(CheckerboardDetector, RenderedStereoSet) {
  const std::string dir = testing::TestImagesDir("stereo_checkerboard");
  if (dir.empty()) GTEST_SKIP() << "test_images/stereo_checkerboard is missing";
  const TargetSet targets = ReadTargetYaml(dir + "/target.yaml");
  const testing::CornerTruth truth = testing::ReadCornerTruth(dir + "/groundtruth/corners.csv");
  CheckerboardDetector detector(targets, CheckerboardDetectorOptions());
  testing::MatchStats stats;
  for (int cam = 0; fs::exists(dir + "/cam" + std::to_string(cam)); ++cam) {
    for (const auto& e : fs::directory_iterator(dir + "/cam" + std::to_string(cam))) {
      auto it = truth.find({e.path().stem().string(), cam});
      const std::map<int, Eigen::Vector2d> none;
      stats.Add(testing::Match(targets, it == truth.end() ? none : it->second,
                               detector.Detect(cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE))));
    }
  }
  std::cout << "[ rendered ] stereo_checkerboard: " << stats.ToString() << "\n";
  EXPECT_GE(stats.Recall(), 0.995);
  EXPECT_EQ(stats.wrong, 0);
  EXPECT_LE(stats.Rms(), 0.05);
}

// Synthetic views at every roll: ids of an odd rows + cols board always
// match the truth (never reversed); accuracy of both OpenCV front ends with
// and without rigcal's refinement.
TEST(CheckerboardDetector, SyntheticIdsAndAccuracy) {
  const TargetSet targets = Checkerboard(9, 6);
  const Board& board = targets.board(0);
  for (auto method : {CheckerboardMethod::kAuto, CheckerboardMethod::kClassic}) {
    for (bool refine : {true, false}) {
      CheckerboardDetectorOptions o;
      o.method = method;
      o.refine_corners = refine;
      CheckerboardDetector detector(targets, o);
      Random rng(5);
      testing::MatchStats stats;
      for (int i = 0; i < 8; ++i) {
        testing::SyntheticView v;
        v.blur_sigma_px = 0.6;
        v.noise_sigma = 2.0;
        v.seed = 100 + i;
        // Rolls off the pixel axes: an axis-aligned edge would carry the
        // renderer's own supersampling quantisation (up to 1/(2*6) px) into the truth.
        v.supersampling = 6;
        testing::LookAtBoard(board, rng.Uniform(0.4, 0.7), rng.Uniform(0, 45), rng.Uniform(0, 360),
                             i * 45.0 + 13.0, &v);
        const testing::SyntheticImage img = testing::RenderBoard(board, v);
        stats.Add(testing::Match(targets, img.corners, detector.Detect(img.gray)));
      }
      std::cout << "[ synthetic ] " << (method == CheckerboardMethod::kAuto ? "auto" : "classic")
                << (refine ? " + rigcal fit" : " + cornerSubPix only") << ": " << stats.ToString() << "\n";
      EXPECT_EQ(stats.wrong, 0);
      EXPECT_GE(stats.Recall(), 0.995);
      EXPECT_LE(stats.Rms(), refine ? 0.03 : 0.1);
    }
  }
}

// 8x6: looks the same rotated by 180°. Two cameras of a rig see it with about
// the same roll; at rolls near 90° their single-image choices can differ, and
// ResolveCheckerboardOrientations must make them agree (with the truth up to
// one common 180° turn per frame).
TEST(CheckerboardDetector, AmbiguousBoardResolvedAcrossCameras) {
  const TargetSet targets = Checkerboard(8, 6);
  const Board& board = targets.board(0);
  EXPECT_TRUE(CheckerboardOrientationAmbiguous(board));
  EXPECT_FALSE(CheckerboardOrientationAmbiguous(Checkerboard(9, 6).board(0)));
  CheckerboardDetector detector(targets, CheckerboardDetectorOptions());
  std::vector<CameraObservations> cams(2);
  std::vector<std::vector<std::map<int, Eigen::Vector2d>>> truth(2);
  const double rolls[] = {0, 20, 85, 95, 88, 92, 170, -80, 10};
  for (int f = 0; f < 9; ++f) {
    for (int c = 0; c < 2; ++c) {
      testing::SyntheticView v;
      v.blur_sigma_px = 0.6;
      v.noise_sigma = 2.0;
      v.supersampling = 3;
      // The two cameras differ by a few degrees of roll (rig mounting).
      testing::LookAtBoard(board, 0.55, 25, 30.0 * f, rolls[f] + (c == 0 ? -4.0 : 4.0), &v);
      const testing::SyntheticImage img = testing::RenderBoard(board, v);
      FrameObservations fo;
      fo.frame_id = std::to_string(f);
      fo.result = detector.Detect(img.gray);
      ASSERT_EQ(fo.result.status, DetectionStatus::kOk) << f << " " << c;
      EXPECT_TRUE(fo.result.boards[0].orientation_ambiguous);
      EXPECT_FALSE(fo.result.warnings.empty());
      cams[c].frames.push_back(fo);
      truth[c].push_back(img.corners);
    }
  }
  ResolveCheckerboardOrientations(targets, &cams);
  for (int f = 0; f < 9; ++f) {
    SCOPED_TRACE(f);
    ASSERT_EQ(cams[0].frames[f].result.boards.size(), 1u);
    ASSERT_EQ(cams[1].frames[f].result.boards.size(), 1u);
    // Either both cameras match the truth or both are turned by 180°.
    int agree[2] = {0, 0};
    for (int c = 0; c < 2; ++c) {
      const auto px = Corners(cams[c].frames[f].result);
      agree[c] = (px.at(0) - truth[c][f].at(0)).norm() < 2.0 ? 1 : 0;
    }
    EXPECT_EQ(agree[0], agree[1]);
  }
}

TEST(CheckerboardDetector, NoBoardInBlankImage) {
  CheckerboardDetector detector(Checkerboard(9, 6), CheckerboardDetectorOptions());
  EXPECT_EQ(detector.Detect(cv::Mat(360, 640, CV_8UC1, cv::Scalar(90))).status, DetectionStatus::kNoBoard);
}

}  // namespace
}  // namespace rigcal
