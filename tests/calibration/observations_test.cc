// Issue 20, "bring your own detector": `rigcal calibrate --observations DIR` without a target
// file takes the boards from the CSV files' board coordinates. On the rendered 3-camera
// line_mixed rig (detected by `rigcal detect`, so the CSVs are what another detector would
// write) the calibration is the one made with the target file, and a corner whose
// coordinates change between rows is a one-line error naming the file, frame and corner.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "rigcal/cli/command.h"
#include "rigcal/cli/detect_command.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

std::string Detect(const std::string& set, const std::string& name) {
  const std::string obs = testing::MakeTempDir(name);
  std::vector<std::string> args = {"detect", set, "--out", obs, "--threads", "2"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int status =
      cli::RunGuarded("detect", cli::RunDetect, static_cast<int>(argv.size()), argv.data());
  ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 0) << err;
  return obs;
}

TEST(Observations, CalibrateWithoutTargetFileFromTheCsvBoardCoordinates) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "detecting 120 images takes minutes under ASan";
#endif
  const std::string set = Rendered("line_mixed");
  const std::string obs = Detect(set, "observations_line_mixed_obs");
  const std::string base = testing::MakeTempDir("observations_line_mixed");
  const std::vector<std::string> models = {"--models", "pinhole-radtan", "pinhole-equi",
                                           "pinhole-radtan"};
  std::vector<std::string> args = {"--observations", obs, "--out", base + "/without"};
  args.insert(args.end(), models.begin(), models.end());
  const Outcome without = Calibrate(args);
  ASSERT_EQ(without.status, 0) << without.err;
  args = {"--observations", obs, "--target", set + "/target.yaml", "--out", base + "/with"};
  args.insert(args.end(), models.begin(), models.end());
  const Outcome with = Calibrate(args);
  ASSERT_EQ(with.status, 0) << with.err;
  const Json j = ReadJson(base + "/without/results.json");
  EXPECT_TRUE(j["target"].is_null());
  EXPECT_FALSE(j["provenance"]["options"].contains("target"));
  // The same calibration as with the target file: the boards' corner coordinates are the
  // same numbers, from the CSVs instead of target.yaml.
  EXPECT_EQ(ReadFileToString(base + "/without/camchain.yaml"),
            ReadFileToString(base + "/with/camchain.yaml"));
  // And it is right: each camera within 3 sigma of the render's truth (the floors as in
  // multicam_test's MixedPinholeAndFisheyeLineRig).
  const std::vector<Rigid3> truth = TrueRig(set);
  ASSERT_EQ(j["rig"]["cameras"].size(), 3u);
  for (int k = 1; k < 3; ++k) {
    const PoseCheck c = CheckCamera(j["rig"]["cameras"][k], truth[k]);
    std::printf("line_mixed without target file: cam%d error %.4f mm (sigma %.4f), %.5f deg "
                "(sigma %.5f)\n", k, c.trans_mm, c.sigma_trans_mm, c.rot_deg, c.sigma_rot_deg);
    EXPECT_LT(c.trans_mm, std::max(0.05, 3 * c.sigma_trans_mm)) << "cam" << k;
    EXPECT_LT(c.rot_deg, std::max(0.005, 3 * c.sigma_rot_deg)) << "cam" << k;
  }
}

// The case: a rendered 3-camera rig before a symmetric circle grid (which looks the
// same after a half turn), detected and exported to CSV, calibrated from the CSVs alone.
TEST(Observations, ThreeCameraCircleGridRigFromCsvWithoutTargetFile) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "detecting 90 images takes minutes under ASan";
#endif
  const std::string set = Rendered("trinocular_circles");
  const std::string obs = Detect(set, "observations_trinocular_obs");
  const std::string out = testing::MakeTempDir("observations_trinocular");
  const Outcome r = Calibrate({"--observations", obs, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  EXPECT_TRUE(j["target"].is_null());
  const std::vector<Rigid3> truth = TrueRig(set);
  ASSERT_EQ(j["rig"]["cameras"].size(), 3u);
  for (int k = 1; k < 3; ++k) {
    const PoseCheck c = CheckCamera(j["rig"]["cameras"][k], truth[k]);
    std::printf("trinocular circle grid from CSV: cam%d error %.4f mm (sigma %.4f), %.5f deg "
                "(sigma %.5f)\n", k, c.trans_mm, c.sigma_trans_mm, c.rot_deg, c.sigma_rot_deg);
    EXPECT_LT(c.trans_mm, 0.05) << "cam" << k;  // measured 0.01x mm
    EXPECT_LT(c.rot_deg, 0.005) << "cam" << k;
    EXPECT_LT(c.trans_mm, 3 * c.sigma_trans_mm + 0.005) << "cam" << k;
    EXPECT_LT(c.rot_deg, 3 * c.sigma_rot_deg + 0.0005) << "cam" << k;
  }
}

TEST(Observations, ACornerThatMovesBetweenRowsIsAnError) {
  const std::string obs = testing::MakeTempDir("observations_moved_corner");
  const std::string header = "# image_size: 752 480\nframe,board,corner_id,u,v,x,y,z,sigma_px\n";
  testing::WriteTextFile(obs + "/cam0.csv", header +
                                                "1,0,0,100,100,0,0,0,0.1\n"
                                                "1,0,1,200,100,0.1,0,0,0.1\n"
                                                "2,0,0,110,100,0,0,0,0.1\n"
                                                "2,0,1,210,100,0.1,0,0,0.1\n");
  testing::WriteTextFile(obs + "/cam1.csv", header +
                                                "1,0,0,100,100,0,0,0,0.1\n"
                                                "1,0,1,200,100,0.12,0,0,0.1\n");
  const Outcome r = Calibrate({"--observations", obs, "--out", obs + "/out"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(obs + "/cam1.csv: 'x,y,z': frame 1, board 0, corner 1 is at (0.12, 0, 0)"
                             " m but at (0.1, 0, 0) m in cam0.csv, frame 1"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(obs + "/out"));
}

}  // namespace
}  // namespace rigcal
