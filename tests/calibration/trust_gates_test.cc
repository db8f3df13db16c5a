// Trust gates end to end: on renders of the classic ways a calibration goes wrong
// (tests/calibration/scenes/trust_*.yaml, rendered at test time), `rigcal calibrate` must
// refuse or label every number it cannot back, and name the cause; on well-posed data the
// gates must stay quiet.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "rigcal/cli/command.h"
#include "rigcal/cli/detect_command.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/atomic_file.h"
#include "trust_gates.h"

namespace rigcal::calibrate_test {
namespace {

namespace fs = std::filesystem;

std::string OutDir(const std::string& name) {
  const std::string dir = std::string(RIGCAL_BINARY_DIR) + "/test_out/trust_gates/" + name;
  fs::remove_all(dir);
  return dir;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Everything a refused run must leave behind: results.json saying why, report.html with
// the banner, and no calibration file.
void ExpectRefused(const std::string& out, const Outcome& r) {
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_FALSE(fs::exists(out + "/camchain.yaml"));
  EXPECT_FALSE(fs::exists(out + "/stereo_cam0_cam1.yaml"));
  const Json j = ReadJson(out + "/results.json");
  EXPECT_FALSE(j["calibration_written"].get<bool>());
  EXPECT_FALSE(j["refusals"].empty());
  const std::string html = ReadFileToString(out + "/report.html");
  EXPECT_TRUE(Contains(html, "id=\"refused\"")) << "report.html has no refusal banner";
  EXPECT_TRUE(Contains(html, "No calibration was written"));
  EXPECT_TRUE(Contains(r.err, "no calibration written")) << r.err;
}

TEST(ChiSquareQuantile, MatchesTablesAtTheGatesLevel) {
  // chi2 quantiles at 1 - 0.001 (exact values from tables).
  EXPECT_NEAR(internal::ChiSquareQuantile(6, 1e-3), 22.458, 0.3);
  EXPECT_NEAR(internal::ChiSquareQuantile(30, 1e-3), 59.703, 0.3);
  EXPECT_NEAR(internal::ChiSquareQuantile(120, 1e-3), 173.617, 0.3);
  EXPECT_NEAR(internal::ChiSquareQuantile(1000, 1e-3), 1143.917, 0.5);
  EXPECT_NEAR(internal::ChiSquareQuantile(30, 0.05), 43.773, 0.1);
}

// A rig that only translates: each camera sees its board under one orientation.
TEST(TrustGates, TranslationOnlyIntrinsicsAreUnobservable) {
  const std::string out = OutDir("translation_only");
  const Outcome r = Calibrate({Rendered("trust_translation_only"), "--out", out});
  ExpectRefused(out, r);
  const Json j = ReadJson(out + "/results.json");
  for (const Json& cam : j["cameras"]) {
    EXPECT_EQ(cam["intrinsics_status"], "unobservable") << cam.dump();
    const Json& q = cam["intrinsics_assessment"];
    EXPECT_LT(q["tilt_range_deg"][0].get<double>(), 1.0);
    EXPECT_LT(q["tilt_range_deg"][1].get<double>(), 1.0);
    const auto weak = q["weak_parameters"].get<std::vector<std::string>>();
    EXPECT_NE(std::find(weak.begin(), weak.end(), "fx"), weak.end());
    EXPECT_TRUE(Contains(q["advice"].get<std::string>(), "Tilt the board"))
        << q["advice"];
  }
  EXPECT_TRUE(Contains(r.out, "calibrated, unobservable")) << r.out;
  EXPECT_TRUE(Contains(r.err, "one orientation only")) << r.err;
}

// The same data with the true intrinsics: a common board is well posed for Model A.
TEST(TrustGates, TranslationOnlyWithTrueIntrinsicsModelAIsOk) {
  const std::string set = Rendered("trust_translation_only");
  const std::string out = OutDir("translation_only_given");
  const Outcome r =
      Calibrate({set, "--intrinsics", set + "/groundtruth/camchain.yaml", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  const Json& models = j["pairs"][0]["models"];
  EXPECT_EQ(models["A"]["status"], "ok");
  EXPECT_EQ(models["C"]["status"], "unobservable");
  EXPECT_EQ(j["pairs"][0]["recommended"], "A");
  const ModelError e = ErrorOf(models["A"], GroundTruth("trust_translation_only"));
  EXPECT_LT(e.trans_mm, 0.1);
  EXPECT_LT(e.rot_deg, 0.005);
  EXPECT_TRUE(models["A"]["consistency"]["passed"].get<bool>());
}

// Two prints of one AprilGrid (same tag ids), one before each camera of a back-to-back rig.
TEST(TrustGates, SameIdBoardCopiesAreSolvedAsTwoBoards) {
  const std::string set = Rendered("trust_board_copies");
  const std::string out = OutDir("board_copies");
  const Outcome r = Calibrate({set, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  const Json& pair = j["pairs"][0];
  EXPECT_EQ(pair["models"]["A"]["status"], "inconsistent");
  ASSERT_FALSE(pair["models"]["A"]["diagnosis"].empty());
  EXPECT_TRUE(Contains(pair["models"]["A"]["diagnosis"][0].get<std::string>(),
                       "two boards with the same ids"));
  EXPECT_TRUE(Contains(pair["board_copies"].get<std::string>(), "detected"));
  const Rigid3 truth = GroundTruth("trust_board_copies");
  for (const char* m : {"B", "C"}) {
    ASSERT_EQ(pair["models"][m]["status"], "ok") << m;
    const ModelError e = ErrorOf(pair["models"][m], truth);
    EXPECT_LT(e.max_sigmas, 3.0) << "Model " << m << ": " << e.trans_mm << " mm";
  }
  EXPECT_NE(pair["recommended"], "A");
  EXPECT_TRUE(Contains(r.out, "board copies detected")) << r.out;
  // The written calibration is the recommended model's.
  const Camchain chain = ReadCamchainYaml(out + "/camchain.yaml");
  EXPECT_LT((chain.cameras.at(1).T_cn_cnm1->translation - truth.translation).norm(), 1e-3);
}

TEST(TrustGates, BoardCopiesCanBeDeclared) {
  const std::string set = Rendered("trust_board_copies");
  const std::string out = OutDir("board_copies_declared");
  const Outcome r = Calibrate({set, "--board-copies", "per-camera", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json pair = ReadJson(out + "/results.json")["pairs"][0];
  EXPECT_EQ(pair["models"]["A"]["status"], "not_applicable");
  EXPECT_EQ(pair["models"]["B"]["status"], "ok");
  EXPECT_TRUE(Contains(pair["board_copies"].get<std::string>(), "declared"));

  // "shared" forbids the split: A stays inconsistent, B has no data, C carries the pair.
  const std::string out2 = OutDir("board_copies_shared");
  const Outcome r2 = Calibrate({set, "--board-copies", "shared", "--out", out2});
  ASSERT_EQ(r2.status, 0) << r2.err;
  const Json pair2 = ReadJson(out2 + "/results.json")["pairs"][0];
  EXPECT_EQ(pair2["models"]["A"]["status"], "inconsistent");
  EXPECT_EQ(pair2["models"]["B"]["status"], "not_applicable");
  EXPECT_EQ(pair2["recommended"], "C");

  const Outcome bad = Calibrate({set, "--board-copies", "twice", "--out", OutDir("bad_flag")});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(Contains(bad.err, "--board-copies")) << bad.err;
}

// A moving stereo rig whose cam1 images are one frame late.
TEST(TrustGates, UnsynchronisedCamerasAreNamed) {
  const std::string src = Rendered("trust_smooth_stereo");
  const std::string set = OutDir("smooth_stereo_shifted_data");
  fs::create_directories(set);
  fs::copy(src + "/target.yaml", set + "/target.yaml");
  fs::copy(src + "/cam0", set + "/cam0", fs::copy_options::recursive);
  fs::create_directories(set + "/cam1");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(src + "/cam1")) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  for (size_t k = 0; k + 1 < names.size(); ++k) {  // cam1's frame k shows frame k + 1
    fs::copy(src + "/cam1/" + names[k + 1], set + "/cam1/" + names[k]);
  }
  const std::string out = OutDir("smooth_stereo_shifted");
  const Outcome r = Calibrate({set, "--out", out});
  ExpectRefused(out, r);
  const Json pair = ReadJson(out + "/results.json")["pairs"][0];
  EXPECT_EQ(pair["models"]["A"]["status"], "inconsistent");
  const std::string first = pair["models"]["A"]["diagnosis"][0].get<std::string>();
  EXPECT_TRUE(Contains(first, "unsynchronised cameras")) << first;
  EXPECT_TRUE(Contains(first, "offset by -1 frame")) << first;
  EXPECT_NE(pair["models"]["C"]["status"], "ok");
  EXPECT_TRUE(Contains(r.out, "inconsistent")) << r.out;
  const std::string html = ReadFileToString(out + "/report.html");
  EXPECT_TRUE(Contains(html, "class=\"bad\">inconsistent")) << "status not shown in red";

  // The same data unshifted passes every gate.
  const std::string out_ok = OutDir("smooth_stereo");
  const Outcome ok = Calibrate({src, "--out", out_ok});
  ASSERT_EQ(ok.status, 0) << ok.err;
  const Json pj = ReadJson(out_ok + "/results.json")["pairs"][0];
  EXPECT_EQ(pj["models"]["A"]["status"], "ok");
  EXPECT_EQ(pj["models"]["C"]["status"], "ok");
}

// Board 1 knocked 4 cm and 3 degrees at frame 15 of 30.
TEST(TrustGates, MovedBoardIsNeverAWrongOk) {
  const std::string set = Rendered("trust_moved_board");
  const std::string out = OutDir("moved_board");
  const Outcome r = Calibrate({set, "--out", out});
  const Json pair = ReadJson(out + "/results.json")["pairs"][0];
  const Json& b = pair["models"]["B"];
  EXPECT_EQ(b["status"], "inconsistent");
  const std::string first = b["diagnosis"][0].get<std::string>();
  EXPECT_TRUE(Contains(first, "a board that moved")) << first;
  // Frame 14 -> 15 is where it moved: 1500000002800000000 -> 1500000003000000000.
  EXPECT_TRUE(Contains(first, "1500000002800000000 and 1500000003000000000")) << first;
  // Model C rejects the one motion across the move and stays right.
  const Json& c = pair["models"]["C"];
  ASSERT_EQ(c["status"], "ok");
  EXPECT_LT(ErrorOf(c, GroundTruth("trust_moved_board")).max_sigmas, 3.0);
  const auto rejected = c["rejected_frames"].get<std::vector<std::string>>();
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_TRUE(Contains(rejected[0], "1500000002800000000->1500000003000000000"));
  EXPECT_EQ(r.status, 0) << r.err;
}

// Intrinsics given with cam1's focal length 5% too long.
TEST(TrustGates, WrongGivenIntrinsicsAreNamed) {
  const std::string set = Rendered("stereo_aprilgrid");
  Camchain chain = ReadCamchainYaml(set + "/groundtruth/camchain.yaml");
  chain.cameras.at(1).intrinsics.intrinsics[0] *= 1.05;
  chain.cameras.at(1).intrinsics.intrinsics[1] *= 1.05;
  const std::string out = OutDir("wrong_focal");
  fs::create_directories(out);
  const std::string camchain = out + "/../wrong_focal_camchain.yaml";
  WriteCamchainYaml(camchain, chain);
  const Outcome r = Calibrate({set, "--intrinsics", camchain, "--out", out});
  ExpectRefused(out, r);
  const Json pair = ReadJson(out + "/results.json")["pairs"][0];
  EXPECT_EQ(pair["models"]["A"]["status"], "inconsistent");
  const Json& test = pair["models"]["A"]["consistency"];
  EXPECT_GT(test["chi2"].get<double>(), test["threshold"].get<double>());
  const std::string first = pair["models"]["A"]["diagnosis"][0].get<std::string>();
  EXPECT_TRUE(Contains(first, "wrong intrinsics")) << first;
  EXPECT_TRUE(Contains(first, "cam1")) << first;
}

// The board kept in the left third of the image: the intrinsics are usable but weak
// (distortion is extrapolated over the rest), and the run goes on.
TEST(TrustGates, LowCoverageIntrinsicsAreWeak) {
  const std::string obs = OutDir("low_coverage_obs");
  std::vector<std::string> args = {"detect", Rendered("stereo_aprilgrid"), "--out", obs};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  ASSERT_EQ(cli::RunGuarded("detect", cli::RunDetect, static_cast<int>(argv.size()), argv.data()),
            0);
  ::testing::internal::GetCapturedStderr();
  ::testing::internal::GetCapturedStdout();
  CameraObservations cam0 = ReadObservationsCsv(obs + "/cam0.csv");
  for (FrameObservations& f : cam0.frames) {
    for (BoardObservation& b : f.result.boards) {
      std::vector<CornerObservation> kept;
      for (const CornerObservation& c : b.corners) {
        if (c.pixel.x() < 0.3 * cam0.width) kept.push_back(c);
      }
      b.corners = kept;
    }
  }
  WriteObservationsCsv(obs + "/cam0.csv", cam0);
  const std::string out = OutDir("low_coverage");
  const Outcome r = Calibrate({"--observations", obs, "--target",
                               Rendered("stereo_aprilgrid") + "/target.yaml", "--out", out});
  const Json j = ReadJson(out + "/results.json");
  const Json& cam = j["cameras"][0];
  EXPECT_EQ(cam["intrinsics_status"], "weak") << cam["intrinsics_assessment"].dump();
  EXPECT_LT(cam["intrinsics_assessment"]["coverage"].get<double>(), 0.3);
  EXPECT_TRUE(Contains(cam["intrinsics_assessment"]["advice"].get<std::string>(),
                       "over the image corners"));
  const auto weak = cam["intrinsics_assessment"]["weak_parameters"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(weak.begin(), weak.end(), "distortion"), weak.end());
  EXPECT_EQ(j["cameras"][1]["intrinsics_status"], "ok");
  EXPECT_EQ(r.status, 0) << r.err;  // weak is a warning, not a refusal
  EXPECT_TRUE(Contains(r.out, "calibrated, weak")) << r.out;

  // cam0 with two frames only: its calibration fails, which is a refusal (exit 3 with the
  // diagnosis pages), not an internal error.
  cam0.frames.resize(2);
  WriteObservationsCsv(obs + "/cam0.csv", cam0);
  const std::string out2 = OutDir("two_frames");
  const Outcome r2 = Calibrate({"--observations", obs, "--target",
                                Rendered("stereo_aprilgrid") + "/target.yaml", "--out", out2});
  ExpectRefused(out2, r2);
  EXPECT_EQ(ReadJson(out2 + "/results.json")["cameras"][0]["intrinsics_status"], "failed");
  EXPECT_TRUE(Contains(r2.err, "cam0's intrinsics calibration failed: ")) << r2.err;
}

// Well-posed data: every gate passes, with room to spare.
TEST(TrustGates, WellPosedStereoPassesEveryGate) {
  const std::string out = OutDir("stereo_ok");
  const Outcome r = Calibrate({Rendered("stereo_aprilgrid"), "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json j = ReadJson(out + "/results.json");
  EXPECT_TRUE(j["calibration_written"].get<bool>());
  for (const Json& cam : j["cameras"]) {
    EXPECT_EQ(cam["intrinsics_status"], "ok") << cam["intrinsics_assessment"].dump();
    EXPECT_LT(cam["intrinsics_assessment"]["relative_sigma"]["fx"].get<double>(), 1e-3);
  }
  for (const char* m : {"A", "C"}) {
    const Json& t = j["pairs"][0]["models"][m]["consistency"];
    EXPECT_TRUE(t["passed"].get<bool>()) << m;
    EXPECT_LT(t["chi2"].get<double>(), 0.7 * t["threshold"].get<double>()) << m;
  }
  const std::string html = ReadFileToString(out + "/report.html");
  EXPECT_FALSE(Contains(html, "id=\"refused\""));
}

// A camera whose every view failed planar PnP (here: a closed-form start 11x too long for the
// image) has no board pose to measure tilts from. The gate says so, instead of blaming "one
// orientation" (what it said before: tilt ranges of 0.0 deg from no pose at all).
TEST(TrustGates, NoUsableBoardPoseIsNotCalledOneOrientation) {
  const Camera camera{CameraModelId::kPinholeRadtan, 640, 480,
                      {7245.2, 7244.0, 319.2, 240.8, 0.0, 0.0, 0.0, 0.0}};
  CameraObservations obs;
  obs.camera_name = "cam0";
  FrameObservations frame;
  frame.frame_id = "1700000000000000000";
  BoardObservation board;
  for (int i = 0; i < 8; ++i) {
    CornerObservation c;
    c.corner_id = i;
    c.pixel = Eigen::Vector2d(600.0 + i, 20.0 + 50.0 * i);
    c.point_in_board = Eigen::Vector3d(0.0, 0.03 * i, 0.0);
    board.corners.push_back(c);
  }
  frame.result.boards.push_back(board);
  obs.frames.push_back(frame);
  const IntrinsicsAssessment a =
      internal::AssessIntrinsics(camera, Eigen::MatrixXd(), obs, CameraBoardPoses());
  EXPECT_EQ(a.status, IntrinsicsStatus::kUnobservable);
  bool said = false;
  for (const std::string& reason : a.reasons) {
    EXPECT_FALSE(Contains(reason, "one orientation")) << reason;
    said |= Contains(reason, "no view gave a usable board pose") && Contains(reason, "7245.2");
  }
  EXPECT_TRUE(said);
  EXPECT_FALSE(a.advice.empty());
  // Nor does it report the coverage of no pose as a reason; the refusal names the cause.
  for (const std::string& reason : a.reasons) EXPECT_FALSE(Contains(reason, "cover")) << reason;
  CalibrationReport report;
  CameraReport cam;
  cam.name = "cam0";
  cam.intrinsics = a;
  report.cameras.push_back(cam);
  ASSERT_EQ(report.Refusals().size(), 1u);
  EXPECT_TRUE(Contains(report.Refusals()[0], "no view gave a usable board pose"))
      << report.Refusals()[0];
}

}  // namespace
}  // namespace rigcal::calibrate_test
