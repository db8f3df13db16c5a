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

// A camera whose board turns steadily (rolls in steps of `roll_step`
// degrees from `roll0`): single-image choices flip where the board's x axis
// passes the vertical; after ResolveCheckerboardOrientations every frame of
// every camera must carry the same ordering relative to the truth (no frame
// reversed against its neighbours), and no frame may be dropped. Returns the
// number of frames whose single-image choice differed from frame 0's
// relative to the truth (so that the test shows the flips were there).
int CheckTemporalConsistency(int cols, int rows, int num_cams, double roll0, double roll_step, int frames) {
  const TargetSet targets = Checkerboard(cols, rows);
  const Board& board = targets.board(0);
  CheckerboardDetector detector(targets, CheckerboardDetectorOptions());
  std::vector<CameraObservations> cams(num_cams);
  std::vector<std::vector<std::map<int, Eigen::Vector2d>>> truth(num_cams);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < num_cams; ++c) {
      testing::SyntheticView v;
      v.blur_sigma_px = 0.6;
      v.noise_sigma = 2.0;
      v.supersampling = 3;
      v.seed = static_cast<unsigned>(100 * f + c);
      // Cameras of the rig a few degrees apart in roll; tilt slowly varying.
      testing::LookAtBoard(board, 0.6, 20, 40.0 + 5.0 * f, roll0 + roll_step * f + 3.0 * c, &v);
      const testing::SyntheticImage img = testing::RenderBoard(board, v);
      FrameObservations fo;
      fo.frame_id = std::to_string(1000 + f);
      fo.result = detector.Detect(img.gray);
      EXPECT_EQ(fo.result.status, DetectionStatus::kOk) << f << " " << c;
      cams[c].frames.push_back(fo);
      truth[c].push_back(img.corners);
    }
  }
  // Which truth corner carries id 0 (as a quarter-turn index of the board's
  // symmetry): 0 = as the truth, else turned.
  auto turn_of = [&](const DetectionResult& r, const std::map<int, Eigen::Vector2d>& t) {
    const auto px = Corners(r);
    if (px.empty()) return -1;
    const std::vector<int> candidates = {0, cols - 1, rows * cols - 1, (rows - 1) * cols};
    for (int i = 0; i < 4; ++i)
      if ((px.at(0) - t.at(candidates[i])).norm() < 2.0) return i;
    return -2;
  };
  int flips_before = 0;
  const int first = turn_of(cams[0].frames[0].result, truth[0][0]);
  for (int f = 0; f < frames; ++f) flips_before += turn_of(cams[0].frames[f].result, truth[0][f]) != first;
  const std::vector<std::string> notes = ResolveCheckerboardOrientations(targets, &cams);
  EXPECT_FALSE(notes.empty()) << "no note for an ambiguous board";
  if (notes.empty()) return -1;
  std::cout << "[ orientation ] " << cols << "x" << rows << ", " << num_cams << " camera(s): " << notes[0] << "\n";
  EXPECT_EQ(notes[0].find("could not be linked"), std::string::npos) << notes[0];
  const int reference = turn_of(cams[0].frames[0].result, truth[0][0]);
  EXPECT_GE(reference, 0);
  for (int c = 0; c < num_cams; ++c) {
    for (int f = 0; f < frames; ++f) {
      SCOPED_TRACE(::testing::Message() << "camera " << c << " frame " << f);
      EXPECT_EQ(cams[c].frames[f].result.boards.size(), 1u);
      if (cams[c].frames[f].result.boards.size() != 1u) continue;
      EXPECT_EQ(cams[c].frames[f].result.boards[0].NumCorners(), rows * cols);
      EXPECT_EQ(turn_of(cams[c].frames[f].result, truth[c][f]), reference);
    }
  }
  return flips_before;
}

// 8x6 (180° symmetric), one camera rolling through 90° and 270°: the
// single-image choice flips twice; over time the ids must stay put.
TEST(CheckerboardDetector, AmbiguousBoardFollowedOverTimeMonocular) {
  EXPECT_GE(CheckTemporalConsistency(8, 6, 1, 20.0, 12.0, 24), 2);
}

// The same with a stereo rig whose cameras flip together (the cross-camera
// check alone cannot see it).
TEST(CheckerboardDetector, AmbiguousBoardFollowedOverTimeStereo) {
  EXPECT_GE(CheckTemporalConsistency(8, 6, 2, 40.0, 10.0, 12), 2);
}

// A square board (7x7, 90° symmetric): quarter turns.
TEST(CheckerboardDetector, SquareBoardFollowedOverTime) {
  EXPECT_GE(CheckTemporalConsistency(7, 7, 1, 10.0, 8.0, 24), 2);
}

TEST(CheckerboardDetector, NoBoardInBlankImage) {
  CheckerboardDetector detector(Checkerboard(9, 6), CheckerboardDetectorOptions());
  EXPECT_EQ(detector.Detect(cv::Mat(360, 640, CV_8UC1, cv::Scalar(90))).status, DetectionStatus::kNoBoard);
}

}  // namespace
}  // namespace rigcal
