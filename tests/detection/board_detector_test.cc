#include "rigcal/detection/board_detector.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "detection_test_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Unreadable images are a status with a reason, never an exception.
TEST(BoardDetector, UnreadableImagesAreReported) {
  const std::string src = testing::SharedDataDir("euroc_cam_april/images");
  if (src.empty()) GTEST_SKIP() << "../shared/data/euroc_cam_april is missing";
  const std::string dir = testing::MakeTempDir("board_detector_bad_images");
  const std::string png = Bytes(src + "/aprilgrid.png");
  testing::WriteTextFile(dir + "/empty.png", "");
  testing::WriteTextFile(dir + "/truncated.png", png.substr(0, png.size() / 2));
  testing::WriteTextFile(dir + "/text.png", "this is not an image\n");
  cv::Mat small(100, 120, CV_8UC1, cv::Scalar(50));
  cv::imwrite(dir + "/small.png", small);
  std::vector<uchar> jpg;
  cv::imencode(".jpg", cv::imread(src + "/aprilgrid.png"), jpg);
  testing::WriteTextFile(dir + "/truncated.jpg", std::string(jpg.begin(), jpg.begin() + jpg.size() / 2));

  AprilGridParams p;
  BoardDetector detector(TargetSet({MakeAprilGrid(p)}), DetectorOptions());
  const std::pair<const char*, const char*> cases[] = {{"empty.png", "empty"},
                                                       {"truncated.png", "truncated PNG"},
                                                       {"text.png", "not a decodable image"},
                                                       {"truncated.jpg", "truncated JPEG"},
                                                       {"missing.png", "cannot be opened"}};
  for (const auto& [name, why] : cases) {
    const DetectionResult r = detector.DetectFile(dir + "/" + name);
    EXPECT_EQ(r.status, DetectionStatus::kImageUnreadable) << name;
    ASSERT_EQ(r.warnings.size(), 1u) << name;
    EXPECT_NE(r.warnings[0].find(why), std::string::npos) << name << ": " << r.warnings[0];
  }
  const DetectionResult wrong_size = detector.DetectFile(dir + "/small.png", 752, 480);
  EXPECT_EQ(wrong_size.status, DetectionStatus::kImageUnreadable);
  EXPECT_NE(wrong_size.warnings[0].find("wrong size 120x100"), std::string::npos);
  EXPECT_EQ(detector.DetectFile(dir + "/small.png").status, DetectionStatus::kNoBoard);
  const DetectionResult good = detector.DetectFile(src + "/aprilgrid.png", 752, 480);
  EXPECT_EQ(good.status, DetectionStatus::kOk);
  EXPECT_EQ(good.NumCorners(), 144);
}

// A colour JPEG of the webcam set goes through the checkerboard path.
TEST(BoardDetector, ColourImagesAndMixedTargets) {
  const std::string src = testing::SharedDataDir("sourishg_stereo_9x6");
  if (src.empty()) GTEST_SKIP() << "../shared/data/sourishg_stereo_9x6 is missing";
  CheckerboardParams c;
  c.cols = 9;
  c.rows = 6;
  AprilGridParams a;
  BoardDetector detector(TargetSet({MakeCheckerboard(c, 0), MakeAprilGrid(a, 1)}), DetectorOptions());
  const DetectionResult r = detector.Detect(cv::imread(src + "/left1.jpg", cv::IMREAD_COLOR));
  EXPECT_EQ(r.status, DetectionStatus::kOk);
  ASSERT_EQ(r.boards.size(), 1u);
  EXPECT_EQ(r.boards[0].board_id, 0);
  EXPECT_EQ(r.NumCorners(), 54);
}

}  // namespace
}  // namespace rigcal
