#include "rigcal/detection/aprilgrid_detector.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "detection_test_util.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/util/error.h"
#include "rigcal/util/random.h"
#include "synthetic_board.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

TargetSet KalibrGrid(int border_bits = 2) {
  AprilGridParams p;  // 6x6, 0.088 m, spacing 0.3
  p.tag_border_bits = border_bits;
  return TargetSet({MakeAprilGrid(p)});
}

std::map<int, Eigen::Vector2d> Corners(const DetectionResult& r) {
  std::map<int, Eigen::Vector2d> out;
  for (const auto& b : r.boards)
    for (const auto& c : b.corners) out[c.corner_id] = c.pixel;
  return out;
}

// The three real EuRoC images: every one of the 36 tags is fully visible
// (counted by eye), so all 144 corners must be found, with corners in
// board-front order and ids laid out as on the board.
TEST(AprilGridDetector, RealEurocImagesAllTagsFound) {
  const std::string dir = testing::SharedDataDir("euroc_cam_april/images");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/euroc_cam_april is missing";
  const TargetSet targets = KalibrGrid();
  const Board& board = targets.board(0);
  AprilGridDetector detector(targets, AprilGridDetectorOptions());
  for (const char* name : {"aprilgrid.png", "cam0_1403709395937837056.png", "cam1_1403709395937837056.png"}) {
    SCOPED_TRACE(name);
    const cv::Mat gray = cv::imread(dir + "/" + name, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty());
    const DetectionResult r = detector.Detect(gray);
    EXPECT_EQ(r.status, DetectionStatus::kOk);
    EXPECT_EQ(r.num_tags, 36);
    EXPECT_EQ(r.num_tags_rejected, 0);
    const auto px = Corners(r);
    ASSERT_EQ(px.size(), 144u);
    for (const auto& c : r.boards[0].corners) {
      EXPECT_LE(c.sigma_px, 0.2) << c.corner_id;
      EXPECT_EQ(c.point_in_board, board.CornerPoint(c.corner_id));
    }
    // Corner 0 -> 1 of a tag points towards the next column's tag, 0 -> 3
    // towards the next row's (as in the EuRoC reference detections).
    for (int tag = 0; tag < 36; ++tag) {
      const Eigen::Vector2d c0 = px.at(4 * tag), c1 = px.at(4 * tag + 1), c3 = px.at(4 * tag + 3);
      if (tag % 6 < 5) {
        EXPECT_GT((c1 - c0).dot(px.at(4 * (tag + 1)) - c0), 0) << tag;
      }
      if (tag < 30) {
        EXPECT_GT((c3 - c0).dot(px.at(4 * (tag + 6)) - c0), 0) << tag;
      }
      // Board-front winding: negative shoelace area in image coordinates.
      double area = 0;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d a = px.at(4 * tag + k), b = px.at(4 * tag + (k + 1) % 4);
        area += a.x() * b.y() - b.x() * a.y();
      }
      EXPECT_LT(area, 0) << tag;
    }
  }
}

// The reference detections of the EuRoC sequence use the same corner
// convention: check it on their own data (corner 0 -> 1 along the next tag).
TEST(AprilGridDetector, EurocReferenceDetectionsShareTheConvention) {
  const std::string dir = testing::SharedDataDir("euroc_cam_april/cam0");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/euroc_cam_april is missing";
  const std::string csv = dir + "/1403709385487836928.csv";
  std::ifstream in(csv);
  std::string line;
  std::map<int, Eigen::Vector2d> px;
  while (std::getline(in, line)) {
    if (line[0] == '#') continue;
    std::stringstream s(line);
    std::vector<std::string> f;
    std::string cell;
    while (std::getline(s, cell, ',')) f.push_back(cell);
    px[4 * std::stoi(f[10]) + std::stoi(f[11])] = Eigen::Vector2d(std::stod(f[5]), std::stod(f[6]));
  }
  ASSERT_TRUE(px.count(24) && px.count(25) && px.count(28));
  EXPECT_GT((px[25] - px[24]).dot(px[28] - px[24]), 0);  // tag 6 corner 0->1 towards tag 7
}

// A rendered dataset: its full render made by the test fixtures
// (build/rendered/, see CMakeLists.txt) when present, else the frames
// test_images ships. "" when neither exists.
std::string RenderedSet(const std::string& name, const std::string& rendered_name, std::string* which) {
  const std::string full = std::string(RIGCAL_BINARY_DIR) + "/rendered/" + rendered_name;
  if (fs::exists(full + "/target.yaml") && fs::exists(full + "/groundtruth/corners.csv")) {
    *which = "full render";
    return full;
  }
  *which = "shipped frames";
  return testing::TestImagesDir(name);
}

// Every image of a rendered set through `detector`, against its truth.
testing::MatchStats RunRenderedSet(const std::string& dir, const TargetSet& targets,
                                   const AprilGridDetectorOptions& options) {
  const testing::CornerTruth truth = testing::ReadCornerTruth(dir + "/groundtruth/corners.csv");
  AprilGridDetector detector(targets, options);
  testing::MatchStats stats;
  for (int cam = 0; fs::exists(dir + "/cam" + std::to_string(cam)); ++cam) {
    for (const auto& e : fs::directory_iterator(dir + "/cam" + std::to_string(cam))) {
      const cv::Mat gray = cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE);
      EXPECT_FALSE(gray.empty()) << e.path();
      if (gray.empty()) continue;
      auto it = truth.find({e.path().stem().string(), cam});
      const std::map<int, Eigen::Vector2d> none;
      stats.Add(testing::Match(targets, it == truth.end() ? none : it->second, detector.Detect(gray)));
    }
  }
  return stats;
}

// Rendered datasets (render module, EuRoC-like and fisheye cameras, noise
// sigma 2-2.5, blur 0.5-0.7), all 30 frames when the fixtures made them:
// >= 99.5% of the corners of fully visible tags in every set, no wrong ids,
// RMS well under 0.07 px. The fisheye set sweeps the board out to the
// strongly distorted periphery (before the local homography checks: 97.2%
// of its 4272 corners).
TEST(AprilGridDetector, RenderedDatasets) {
  testing::MatchStats total;
  int sets = 0;
  for (const char* name : {"stereo_aprilgrid", "nonoverlap_aprilgrid", "degenerate_translation",
                           "fisheye_aprilgrid"}) {
    std::string which;
    const std::string rendered = std::string(name) == "stereo_aprilgrid" || std::string(name) == "nonoverlap_aprilgrid"
                                     ? name
                                     : std::string("detection_") + name;
    const std::string dir = RenderedSet(name, rendered, &which);
    if (dir.empty()) continue;
    ++sets;
    const TargetSet targets = ReadTargetYaml(dir + "/target.yaml");
    const testing::MatchStats set_stats = RunRenderedSet(dir, targets, AprilGridDetectorOptions());
    std::cout << "[ rendered ] " << name << " (" << which << "): " << set_stats.ToString() << "\n";
    EXPECT_EQ(set_stats.wrong, 0) << name;
    EXPECT_GE(set_stats.Recall(), 0.995) << name;
    EXPECT_LE(set_stats.Rms(), 0.03) << name;
    total.Add(set_stats);
  }
  if (sets == 0) GTEST_SKIP() << "no rendered AprilGrid sets under test_images/";
  std::cout << "[ rendered ] all: " << total.ToString() << "\n";
  EXPECT_GE(total.Recall(), 0.995);
  EXPECT_EQ(total.wrong, 0);
}

// Grids of stock 1-bit-border tags rendered by the fixtures (scenes/,
// EuRoC-like radtan stereo, 8 frames): clean and with noise 2 / blur 0.6.
// The corners are L-corners; the tags' sides fitted as edges put them within
// 0.0025 px (clean) and 0.034 px (noisy) RMS of the truth, the L-corner fit
// alone 0.075 and 0.058 px.
TEST(AprilGridDetector, OneBitBorderRenderedSets) {
  int sets = 0;
  for (const char* name : {"aprilgrid_1bit_clean", "aprilgrid_1bit_noisy"}) {
    const std::string dir = std::string(RIGCAL_BINARY_DIR) + "/rendered/detection_" + name;
    if (!fs::exists(dir + "/groundtruth/corners.csv")) continue;
    ++sets;
    const TargetSet targets = ReadTargetYaml(dir + "/target.yaml");
    ASSERT_EQ(targets.board(0).aprilgrid().tag_border_bits, 1);
    AprilGridDetectorOptions lcorner;
    lcorner.edge_refinement = false;
    const testing::MatchStats edges = RunRenderedSet(dir, targets, AprilGridDetectorOptions());
    const testing::MatchStats corners_only = RunRenderedSet(dir, targets, lcorner);
    std::cout << "[ rendered 1-bit ] " << name << ": " << edges.ToString() << "\n"
              << "[ rendered 1-bit ] " << name << ", L-corner fit only: " << corners_only.ToString() << "\n";
    const bool clean = std::string(name).find("clean") != std::string::npos;
    EXPECT_GE(edges.Recall(), 0.995) << name;
    EXPECT_EQ(edges.wrong, 0) << name;
    EXPECT_LE(edges.Rms(), clean ? 0.015 : 0.05) << name;
    EXPECT_LT(edges.Rms(), 0.7 * corners_only.Rms()) << name;
  }
  if (sets == 0) GTEST_SKIP() << "the 1-bit renders are missing (run through ctest, whose fixtures make them)";
}

testing::MatchStats RunSynthetic(const TargetSet& targets, int views, double blur, double noise,
                                 const AprilGridDetectorOptions& options, uint64_t seed) {
  const Board& board = targets.board(0);
  AprilGridDetector detector(targets, options);
  Random rng(seed);
  testing::MatchStats stats;
  for (int i = 0; i < views; ++i) {
    testing::SyntheticView v;
    v.blur_sigma_px = blur;
    v.noise_sigma = noise;
    v.seed = static_cast<unsigned>(seed + i);
    v.supersampling = 4;
    v.border_bits = board.aprilgrid().tag_border_bits;
    testing::LookAtBoard(board, rng.Uniform(0.8, 1.8), rng.Uniform(0, 50), rng.Uniform(0, 360),
                         rng.Uniform(0, 360), &v);
    const testing::SyntheticImage img = testing::RenderBoard(board, v);
    // Truth: every corner on the image (a tag is fully visible when its four are).
    std::map<int, Eigen::Vector2d> truth;
    for (const auto& [id, p] : img.corners) {
      if (p.x() >= 0 && p.y() >= 0 && p.x() <= v.width - 1 && p.y() <= v.height - 1) truth[id] = p;
    }
    stats.Add(testing::Match(targets, truth, detector.Detect(img.gray)));
  }
  return stats;
}

TEST(AprilGridDetector, SyntheticCleanAndNoisy) {
  const TargetSet targets = KalibrGrid();
  const testing::MatchStats clean = RunSynthetic(targets, 8, 0.0, 0.0, AprilGridDetectorOptions(), 11);
  const testing::MatchStats noisy = RunSynthetic(targets, 8, 0.6, 2.0, AprilGridDetectorOptions(), 12);
  std::cout << "[ synthetic ] clean: " << clean.ToString() << "\n[ synthetic ] noisy: " << noisy.ToString()
            << "\n";
  EXPECT_GE(clean.Recall(), 0.995);
  EXPECT_GE(noisy.Recall(), 0.995);
  EXPECT_EQ(clean.wrong + noisy.wrong, 0);
  EXPECT_LE(clean.Rms(), 0.05);
  EXPECT_LE(noisy.Rms(), 0.07);
}

// Both seed sources reach every tag once the grid predicts the rest; the
// corners agree with apriltag's own (widened family) to within a pixel,
// which pins the corner order to apriltag's.
TEST(AprilGridDetector, ApriltagSeedsAgree) {
  const TargetSet targets = KalibrGrid();
  AprilGridDetectorOptions o;
  o.seeds = SeedSource::kApriltag;
  const testing::MatchStats s = RunSynthetic(targets, 4, 0.6, 2.0, o, 21);
  EXPECT_GE(s.Recall(), 0.995);
  EXPECT_EQ(s.wrong, 0);
  const std::string dir = testing::SharedDataDir("euroc_cam_april/images");
  if (dir.empty()) return;
  const cv::Mat gray = cv::imread(dir + "/aprilgrid.png", cv::IMREAD_GRAYSCALE);
  o.grid_prediction = false;
  o.refine_corners = false;
  AprilGridDetector raw(targets, o);
  AprilGridDetector ours(targets, AprilGridDetectorOptions());
  const auto a = Corners(raw.Detect(gray)), b = Corners(ours.Detect(gray));
  ASSERT_GE(a.size(), 40u);
  for (const auto& [id, p] : a) {
    ASSERT_TRUE(b.count(id)) << id;
    EXPECT_LT((p - b.at(id)).norm(), 1.5) << id;
  }
}

// The test renderer's 4x4 supersampling quantises edges near the pixel
// axes (up to 1/8 px), which the edge fits of the 1-bit grid see (the
// X-junction's symmetry cancels it): 0.052 px RMS here, 0.036 px for the
// same views supersampled 12x12; looser than the rendered sets above.
TEST(AprilGridDetector, OneBitBorderGridThroughApriltag) {
  const TargetSet targets = KalibrGrid(1);
  const testing::MatchStats s = RunSynthetic(targets, 6, 0.6, 2.0, AprilGridDetectorOptions(), 31);
  std::cout << "[ synthetic 1-bit ] " << s.ToString() << "\n";
  EXPECT_GE(s.Recall(), 0.995);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_LE(s.Rms(), 0.07);
}

TEST(AprilGridDetector, TagsOfOtherBoardsAreRejected) {
  const std::string dir = testing::SharedDataDir("euroc_cam_april/images");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/euroc_cam_april is missing";
  AprilGridParams p;
  p.tag_id_offset = 100;  // the printed board has tags 0..35
  const TargetSet targets({MakeAprilGrid(p)});
  AprilGridDetector detector(targets, AprilGridDetectorOptions());
  const DetectionResult r = detector.Detect(cv::imread(dir + "/aprilgrid.png", cv::IMREAD_GRAYSCALE));
  EXPECT_EQ(r.status, DetectionStatus::kNoBoard);
  EXPECT_TRUE(r.boards.empty());
  EXPECT_EQ(r.num_tags_rejected, 36);
  EXPECT_FALSE(r.warnings.empty());
}

TEST(AprilGridDetector, BlankAndNoiseImagesGiveNothing) {
  AprilGridDetector detector(KalibrGrid(), AprilGridDetectorOptions());
  cv::Mat blank(480, 752, CV_8UC1, cv::Scalar(128));
  EXPECT_EQ(detector.Detect(blank).status, DetectionStatus::kNoBoard);
  cv::Mat noise(480, 752, CV_8UC1);
  cv::randu(noise, 0, 255);
  EXPECT_EQ(detector.Detect(noise).status, DetectionStatus::kNoBoard);
  cv::Mat tiny(3, 3, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(detector.Detect(tiny).status, DetectionStatus::kNoBoard);
}

TEST(AprilGridDetectorOptions, CheckNamesTheField) {
  AprilGridDetectorOptions o;
  o.border_bits = 3;
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "aprilgrid.border_bits");
  }
}

}  // namespace
}  // namespace rigcal
