#include "rigcal/cli/detect_command.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "detection_test_util.h"
#include "rigcal/cli/command.h"
#include "rigcal/io/observation_io.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;

int RunDetectArgs(std::vector<std::string> args) {
  args.insert(args.begin(), "detect");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cli::RunGuarded("detect", cli::RunDetect, static_cast<int>(argv.size()), argv.data());
}

// A copy of the rendered stereo set with three bad images: every good image
// is detected, the bad ones are skipped and counted, the CSVs read back.
TEST(DetectCommand, RenderedStereoSetWithBadImages) {
  const std::string src = testing::TestImagesDir("stereo_aprilgrid");
  if (src.empty()) GTEST_SKIP() << "test_images/stereo_aprilgrid is missing";
  const std::string dir = testing::MakeTempDir("detect_command_dataset");
  fs::copy(src + "/target.yaml", dir + "/target.yaml");
  int good = 0;
  for (const char* cam : {"cam0", "cam1"}) {
    fs::create_directories(dir + "/" + cam);
    for (const auto& e : fs::directory_iterator(src + "/" + cam)) {
      fs::copy(e.path(), dir + "/" + cam + "/" + e.path().filename().string());
      ++good;
    }
  }
  testing::WriteTextFile(dir + "/cam0/1403709399000000000.png", "");
  testing::WriteTextFile(dir + "/cam1/1403709399000000000.png", "not an image");
  {
    std::ifstream in(src + "/cam0/1403709385000000000.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    testing::WriteTextFile(dir + "/cam0/1403709399500000000.png", bytes.substr(0, bytes.size() / 3));
  }
  const std::string out = dir + "/obs";
  ::testing::internal::CaptureStderr();
  ASSERT_EQ(RunDetectArgs({dir, "--out", out, "--threads", "2", "--draw"}), 0);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("1403709399000000000.png: file is empty"), std::string::npos) << err;
  EXPECT_NE(err.find("not a decodable image"), std::string::npos) << err;
  EXPECT_NE(err.find("truncated PNG"), std::string::npos) << err;
  const auto cams = ReadObservationsFolder(out);
  ASSERT_EQ(cams.size(), 2u);
  int frames = 0;
  for (const auto& c : cams) {
    EXPECT_EQ(c.width, 752);
    EXPECT_EQ(c.height, 480);
    for (const auto& f : c.frames) {
      EXPECT_GT(f.result.NumCorners(), 100) << f.frame_id;
      ++frames;
    }
  }
  EXPECT_EQ(frames, good);
  EXPECT_TRUE(fs::exists(out + "/draw/cam0/1403709385000000000.png"));
}

TEST(DetectCommand, BadUsage) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunDetectArgs({"/nonexistent/rigcal/dataset", "--out", "/tmp/x"}), 2);
  EXPECT_EQ(RunDetectArgs({}), 2);  // DATASET and --out required
  ::testing::internal::GetCapturedStderr();
}

}  // namespace
}  // namespace rigcal
