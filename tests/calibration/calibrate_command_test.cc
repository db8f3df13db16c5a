// `rigcal calibrate` end to end, called as the binary calls it, on the
// shipped rendered datasets (with ground truth) and on the real data in
// ../shared/data.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate_test_util.h"
#include "pose_test_util.h"
#include "rigcal/cli/calibrate_command.h"
#include "rigcal/cli/command.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

class CalibrateStereo : public ::testing::TestWithParam<std::string> {};

TEST_P(CalibrateStereo, ModelAWithinThreeSigmaAndTolerances) {
  const std::string set = GetParam();
  const std::string out = testing::MakeTempDir("calibrate_" + set);
  const Outcome r = Calibrate({Rendered(set), "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  const Json& A = j["pairs"][0]["models"]["A"];
  ASSERT_EQ(A["status"], "ok");
  EXPECT_EQ(j["pairs"][0]["recommended"], "A");
  const ModelError e = ErrorOf(A, GroundTruth(set));
  RecordProperty("trans_error_mm", std::to_string(e.trans_mm));
  RecordProperty("rot_error_deg", std::to_string(e.rot_deg));
  std::printf("%s Model A: translation error %.4f mm, rotation error %.5f deg, max %.2f sigma\n",
              set.c_str(), e.trans_mm, e.rot_deg, e.max_sigmas);
  EXPECT_LE(e.trans_mm, 0.3);
  EXPECT_LE(e.rot_deg, 0.02);
  EXPECT_LE(e.max_sigmas, 3.0);
  for (const char* f : {"camchain.yaml", "report.html", "stereo_cam0_cam1.yaml"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  // The written camchain carries the recommended extrinsics.
  const Camchain written = ReadCamchainYaml(out + "/camchain.yaml");
  EXPECT_LT(TranslationDistance(*written.cameras[1].T_cn_cnm1, JsonTransform(A["T"])), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(TestImages, CalibrateStereo,
                         ::testing::Values("stereo_aprilgrid", "stereo_checkerboard"));

TEST(Calibrate, NonOverlappingSetUsesModelsBAndC) {
  const std::string out = testing::MakeTempDir("calibrate_nonoverlap");
  const Outcome r = Calibrate({Rendered("nonoverlap_aprilgrid"), "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json models = ReadJson(out + "/results.json")["pairs"][0]["models"];
  EXPECT_EQ(models["A"]["status"], "not_applicable");
  const Rigid3 truth = GroundTruth("nonoverlap_aprilgrid");
  for (const char* m : {"B", "C"}) {
    ASSERT_EQ(models[m]["status"], "ok") << m;
    const ModelError e = ErrorOf(models[m], truth);
    std::printf("nonoverlap Model %s: translation error %.4f mm, rotation error %.5f deg, max %.2f sigma\n",
                m, e.trans_mm, e.rot_deg, e.max_sigmas);
    EXPECT_LE(e.max_sigmas, 3.0) << m;
  }
}

TEST(Calibrate, ShippedStereoSetCalibratesAsInTheQuickStart) {
  const std::string out = testing::MakeTempDir("calibrate_shipped");
  const Outcome r = Calibrate({TestImages("stereo_aprilgrid"), "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("recommended: Model A"), std::string::npos) << r.out;
  const Json j = ReadJson(out + "/results.json");
  const Rigid3 truth =
      *ReadCamchainYaml(TestImages("stereo_aprilgrid") + "/groundtruth/camchain.yaml")
           .cameras.at(1)
           .T_cn_cnm1;
  const ModelError e = ErrorOf(j["pairs"][0]["models"]["A"], truth);
  EXPECT_LE(e.trans_mm, 0.3);
  EXPECT_LE(e.rot_deg, 0.02);
}

TEST(Calibrate, PureTranslationIsExit3WithDiagnosisOnly) {
  const std::string out = testing::MakeTempDir("calibrate_degenerate");
  // An earlier successful run's outputs must not survive next to the diagnosis;
  // files that are not rigcal's stay.
  for (const char* f : {"camchain.yaml", "report.html", "stereo_cam0_cam1.yaml", "notes.txt"}) {
    testing::WriteTextFile(out + "/" + f, "earlier run\n");
  }
  const Outcome r = Calibrate({TestImages("degenerate_translation"), "--out", out});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "stereo_cam0_cam1.yaml"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "notes.txt"));
  EXPECT_NE(r.err.find("removed the earlier run's camchain.yaml, stereo_cam0_cam1.yaml"),
            std::string::npos)
      << r.err;
  // Without rotation each camera sees its board under one orientation: the intrinsics are
  // the first thing the data cannot determine.
  EXPECT_NE(r.err.find("intrinsics are unobservable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Tilt the board"), std::string::npos) << r.err;
  const Json j = ReadJson(out + "/results.json");
  EXPECT_TRUE(j["pairs"][0]["recommended"].is_null());
  EXPECT_FALSE(j["calibration_written"].get<bool>());
  EXPECT_EQ(j["cameras"][0]["intrinsics_status"], "unobservable");
  EXPECT_EQ(j["pairs"][0]["models"]["C"]["status"], "unobservable");
  EXPECT_FALSE(fs::exists(fs::path(out) / "camchain.yaml"));
  // report.html is the diagnosis page, with its banner, not the earlier run's.
  const std::string html = ReadFileToString(out + "/report.html");
  EXPECT_NE(html.find("No calibration was written"), std::string::npos);

  // With the true intrinsics the motion is what is missing: no rotation for B and C.
  const std::string out2 = testing::MakeTempDir("calibrate_degenerate_given");
  const Outcome r2 =
      Calibrate({TestImages("degenerate_translation"), "--intrinsics",
                 TestImages("degenerate_translation") + "/groundtruth/camchain.yaml", "--out", out2});
  EXPECT_EQ(r2.status, 3) << r2.err;
  EXPECT_NE(r2.err.find("no rotation"), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("Rotate the rig"), std::string::npos) << r2.err;
}

TEST(Calibrate, SameInputGivesByteIdenticalResults) {
  // Two separate runs of the binary with the same arguments (robustness/round_two_test
  // varies --threads and OUTDIR too).
  const std::string a = testing::MakeTempDir("calibrate_det_a");
  const std::string b = testing::MakeTempDir("calibrate_det_b");
  for (const std::string& out : {a, b}) {
    const Outcome r =
        CalibrateBinary({TestImages("stereo_aprilgrid"), "--threads", "2", "--out", out}, out + "_log");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (const char* f : {"results.json", "camchain.yaml", "stereo_cam0_cam1.yaml", "config.yaml"}) {
    std::string x = ReadFileToString(a + "/" + f), y = ReadFileToString(b + "/" + f);
    EXPECT_FALSE(x.empty()) << f;
    // All but the command line, which names OUTDIR.
    if (std::string(f) == "results.json") x = testing::WithoutRunRecord(x), y = testing::WithoutRunRecord(y);
    EXPECT_TRUE(x == y) << f << " differs between runs";
  }
}

TEST(Calibrate, UnwritableOutputIsExit2AndWritesNothing) {
  const std::string dir = testing::MakeTempDir("calibrate_unwritable");
  testing::WriteTextFile(dir + "/file", "x");
  const Outcome r = Calibrate({TestImages("stereo_aprilgrid"), "--out", dir + "/file/out"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(Calibrate, BadTargetIsExit2AndWritesNothing) {
  const std::string dir = testing::MakeTempDir("calibrate_bad_target");
  testing::WriteTextFile(dir + "/target.yaml", "target_type: 'aprilgrid'\ntagCols: 6\n");
  const Outcome r = Calibrate({TestImages("stereo_aprilgrid"), "--target", dir + "/target.yaml",
                               "--out", dir + "/out"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("tagRows"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(Calibrate, RealWebcamStereoWithLeftRightNames) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data not present";
  const std::string dir = testing::MakeTempDir("calibrate_sourishg");
  testing::WriteTextFile(dir + "/target.yaml",
                         "target_type: 'checkerboard'\ntargetCols: 9\ntargetRows: 6\n"
                         "rowSpacingMeters: 0.02423\ncolSpacingMeters: 0.02423\n");
  const Outcome r = Calibrate({data + "/sourishg_stereo_9x6", "--target", dir + "/target.yaml",
                           "--out", dir + "/out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(dir + "/out/results.json");
  EXPECT_EQ(j["cameras"][0]["name"], "left");
  EXPECT_EQ(j["cameras"][1]["name"], "right");
  const Json& A = j["pairs"][0]["models"]["A"];
  ASSERT_EQ(A["status"], "ok");
  const double baseline = JsonTransform(A["T"]).translation.norm();
  std::printf("webcam baseline %.5f m (OpenCV stereoCalibrate: about 0.094 m)\n", baseline);
  EXPECT_NEAR(baseline, 0.094, 0.002);
}

TEST(Calibrate, EurocRealDetectionsWithReferenceIntrinsics) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data not present";
  const std::string dir = testing::MakeTempDir("calibrate_euroc");
  // The shared detections (yac's per-frame CSVs) in rigcal's observation format.
  fs::create_directories(dir + "/obs");
  for (int c = 0; c < 2; ++c) {
    const std::string cam = "cam" + std::to_string(c);
    CameraObservations obs = testing::ReadEurocAprilCsvFolder(
        data + "/euroc_cam_april/" + cam, cam, 752, 480);
    WriteObservationsCsv(dir + "/obs/" + cam + ".csv", obs);
  }
  // Kalibr's reference intrinsics (shared/data/README.md).
  testing::WriteTextFile(dir + "/intrinsics.yaml",
                         "cam0:\n  camera_model: pinhole\n"
                         "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
                         "  distortion_model: radtan\n"
                         "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
                         "  resolution: [752, 480]\n"
                         "cam1:\n  camera_model: pinhole\n"
                         "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"
                         "  distortion_model: radtan\n"
                         "  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.555e-05]\n"
                         "  resolution: [752, 480]\n");
  const Outcome r = Calibrate({"--observations", dir + "/obs", "--target",
                           data + "/euroc_cam_april/target.yaml", "--intrinsics",
                           dir + "/intrinsics.yaml", "--out", dir + "/out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(dir + "/out/results.json");
  const Json& A = j["pairs"][0]["models"]["A"];
  ASSERT_EQ(A["status"], "ok");
  // Kalibr: T_cam0_cam1; results.json holds T_cam1_cam0.
  Eigen::Matrix3d R;
  R << 0.999997256478, -0.002317135723, -0.000343393121, 0.002312067192, 0.999898048507,
      -0.014090668453, 0.000376008102, 0.014089835847, 0.999900662638;
  const Rigid3 kalibr_T_cam0_cam1(R, Eigen::Vector3d(0.110074137800, -0.000156612054, 0.000889382785));
  const Rigid3 T_cam0_cam1 = JsonTransform(A["T"]).Inverse();
  const double baseline_error_mm = 1e3 * std::abs(T_cam0_cam1.translation.norm() - 0.11008);
  const double rot_error_deg = RotationDistance(T_cam0_cam1, kalibr_T_cam0_cam1) * 180.0 / M_PI;
  std::printf("EuRoC Model A: baseline %.5f m (Kalibr 0.11008), rotation off Kalibr's by %.4f deg\n",
              T_cam0_cam1.translation.norm(), rot_error_deg);
  // Measured: 1.6 mm and 0.17 deg from Kalibr's figures (its calibration used the whole
  // EuRoC calibration sequence; these are 30 frames). The corner outlier test moves the
  // baseline by 1.3 mm on these detections (Huber alone: 0.10976 m, 0.083 deg), and
  // cv::stereoCalibrate on the same corners gives 0.11103 m: the 30 frames do not pin the
  // baseline to 1 mm. Asserted at the measured level so that a regression shows.
  EXPECT_LE(baseline_error_mm, 2.0);
  EXPECT_LE(rot_error_deg, 0.2);
}

}  // namespace
}  // namespace rigcal
