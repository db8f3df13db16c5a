// Boards people already own (issue 20): a rendered ChArUco stereo set and a rendered
// asymmetric-circle-grid stereo set (tests/calibration/scenes) calibrate, through
// `rigcal calibrate` with its own detectors, to within 0.05 mm and 0.005 deg of the truth.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

using namespace calibrate_test;

class OwnedBoardStereo : public ::testing::TestWithParam<std::string> {};

TEST_P(OwnedBoardStereo, ModelAWithinTheIssueTolerances) {
  const std::string set = GetParam();
  const std::string out = testing::MakeTempDir("owned_" + set);
  const Outcome r = Calibrate({Rendered(set), "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  const Json& A = j["pairs"][0]["models"]["A"];
  ASSERT_EQ(A["status"], "ok");
  EXPECT_EQ(j["pairs"][0]["recommended"], "A");
  const ModelError e = ErrorOf(A, GroundTruth(set));
  std::printf("%s Model A: translation error %.4f mm, rotation error %.5f deg, max %.2f sigma\n",
              set.c_str(), e.trans_mm, e.rot_deg, e.max_sigmas);
  // Measured: charuco 0.012 mm / 0.0012 deg (1.6 sigma), acircles 0.005 mm / 0.0012 deg
  // (3.4 sigma: its sigmas are a few micrometres, and a residual centre bias of under
  // 0.001 px shows at that level).
  EXPECT_LE(e.trans_mm, 0.05);
  EXPECT_LE(e.rot_deg, 0.005);
  EXPECT_LE(e.max_sigmas, set == "stereo_charuco" ? 3.0 : 4.0);
  for (const Json& camera : j["cameras"]) {
    EXPECT_LT(camera["reprojection_rms_px"].get<double>(), 0.03) << camera["name"];
  }
}

INSTANTIATE_TEST_SUITE_P(Renders, OwnedBoardStereo,
                         ::testing::Values("stereo_charuco", "stereo_acircles"));

// A target file that misdescribes a ChArUco board: exit 2 within the probe, naming the
// dictionary the images show.
TEST(OwnedBoards, WrongTargetForChArUcoImagesNamesTheDictionary) {
  const std::string dir = testing::MakeTempDir("owned_wrong_target");
  const std::string wrong_dictionary = dir + "/wrong_dictionary.yaml";
  testing::WriteTextFile(wrong_dictionary,
                         "target_type: 'charuco'\nsquaresX: 9\nsquaresY: 7\nsquareLength: 0.04\n"
                         "markerLength: 0.03\ndictionary: DICT_6X6_250\n");
  Outcome r = Calibrate({Rendered("stereo_charuco"), "--target", wrong_dictionary, "--out", dir + "/a"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'dictionary'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("set dictionary: DICT_4X4_50"), std::string::npos) << r.err;
  r = Calibrate({Rendered("stereo_charuco"), "--target", TestImages("stereo_aprilgrid") + "/target.yaml",
                 "--out", dir + "/b"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("target_type: 'charuco' with dictionary: DICT_4X4_50"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace rigcal
