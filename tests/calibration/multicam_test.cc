// N-camera rigs (issue 17): the camera graph, the joint adjustment, cameras attached through
// motions only, the cycle checks, one-camera datasets and a camera that cannot be connected.
// Renders: test_images/surround_aprilgrid (4 cameras 90 deg apart, consecutive folders share
// no board), line_mixed (pinhole / fisheye / pinhole in a line), rig_board_and_scene (a stereo
// pair with boards and a rear camera on visual odometry), made in full at test time.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "rigcal/cli/command.h"
#include "rigcal/cli/detect_command.h"
#include "rigcal/calibration/calibrate.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/pose/intrinsics_calibration.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/scene.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/parallel.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;
constexpr double kRadToDeg = 180.0 / M_PI;

// T_camk_cam0 of every camera from a set's groundtruth/camchain.yaml (chained T_cn_cnm1).
const Json* FindEdge(const Json& rig, const std::string& a, const std::string& b) {
  for (const Json& e : rig["graph"]["edges"]) {
    if (e["from"] == a && e["to"] == b) return &e;
  }
  return nullptr;
}

// Detections of the surround scene (render/observe.h) with pixel noise `sigma_px`.
CalibrationInput SurroundDetections(const Scene& scene, double sigma_px, uint64_t seed) {
  CalibrationInput input;
  input.dataset = "surround (detections)";
  input.targets = scene.targets;
  input.cameras = ObserveScene(scene, MakeTrajectory(scene), sigma_px, seed);
  return input;
}

TEST(MultiCamera, SurroundRigJointSolutionWithinToleranceOfTheTruth) {
  const std::string set = Rendered("surround_aprilgrid");
  const std::string out = testing::MakeTempDir("multicam_surround");
  const Outcome r = Calibrate({set, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("joint adjustment: cam0, cam1, cam2, cam3"), std::string::npos) << r.out;
  const Json rig = ReadJson(out + "/results.json")["rig"];
  EXPECT_TRUE(rig["joint_adjustment"]["run"].get<bool>());
  const std::vector<Rigid3> truth = TrueRig(set);
  for (int k = 1; k < 4; ++k) {
    const Json& cam = rig["cameras"][k];
    ASSERT_TRUE(cam["connected"].get<bool>()) << k;
    EXPECT_EQ(cam["via"], "joint adjustment");
    const PoseCheck c = CheckCamera(cam, truth[k]);
    EXPECT_LT(c.trans_mm, std::max(0.1, 3 * c.sigma_trans_mm)) << "cam" << k;
    EXPECT_LT(c.rot_deg, std::max(0.005, 3 * c.sigma_rot_deg)) << "cam" << k;
    // The sigmas are those of 40 frames of sub-0.05 px corners: tens of micrometres.
    EXPECT_LT(c.sigma_trans_mm, 0.1) << "cam" << k;
    EXPECT_GT(c.sigma_trans_mm, 0.005) << "cam" << k;
  }
  // The graph: all six pairs (four share a board, the two consecutive ones front/back and
  // left/right do not: Models B and C only), three independent cycles, none flagged.
  ASSERT_EQ(rig["graph"]["edges"].size(), 6u);
  for (const auto& [a, b, common] : std::vector<std::tuple<std::string, std::string, bool>>{
           {"cam0", "cam1", false}, {"cam0", "cam2", true}, {"cam0", "cam3", true},
           {"cam1", "cam2", true}, {"cam1", "cam3", true}, {"cam2", "cam3", false}}) {
    const Json* e = FindEdge(rig, a, b);
    ASSERT_NE(e, nullptr) << a << "-" << b;
    EXPECT_EQ((*e)["common_board_frames"].get<int>() > 0, common) << a << "-" << b;
    EXPECT_FALSE((*e)["model"].is_null()) << a << "-" << b;
  }
  ASSERT_EQ(rig["cycles"].size(), 3u);
  for (const Json& c : rig["cycles"]) {
    EXPECT_FALSE(c["flagged"].get<bool>()) << c.dump();
    EXPECT_LT(c["mahalanobis2"].get<double>(), c["threshold"].get<double>());
    EXPECT_GT(c["sigma_translation_m"].get<double>(), 0.0);
  }
  ASSERT_EQ(rig["joint_cov"].size(), 18u);
  // camchain.yaml: the chained form of the same rig, with Kalibr's cam_overlaps.
  const Camchain chain = ReadCamchainYaml(out + "/camchain.yaml");
  ASSERT_EQ(chain.cameras.size(), 4u);
  Rigid3 composed;
  for (int k = 1; k < 4; ++k) {
    composed = *chain.cameras[k].T_cn_cnm1 * composed;
    const Rigid3 T = JsonTransform(rig["cameras"][k]["T_cam_ref"]);
    EXPECT_LT((composed.translation - T.translation).norm(), 1e-9);
  }
  const std::string text = ReadFileToString(out + "/camchain.yaml");
  EXPECT_NE(text.find("cam0:\n"), std::string::npos);
  EXPECT_NE(text.find("  cam_overlaps: [2, 3]\n"), std::string::npos) << text;
  // Stereo files for the pairs that share a board only.
  EXPECT_TRUE(fs::exists(out + "/stereo_cam0_cam2.yaml"));
  EXPECT_TRUE(fs::exists(out + "/stereo_cam1_cam3.yaml"));
  EXPECT_FALSE(fs::exists(out + "/stereo_cam0_cam1.yaml"));
  EXPECT_FALSE(fs::exists(out + "/stereo_cam2_cam3.yaml"));
  const std::string html = ReadFileToString(out + "/report.html");
  EXPECT_NE(html.find("id=\"rig\""), std::string::npos);
  EXPECT_NE(html.find("Top view"), std::string::npos);
  EXPECT_NE(html.find("Cycle checks"), std::string::npos);
}

TEST(MultiCamera, MixedPinholeAndFisheyeLineRig) {
  const std::string set = Rendered("line_mixed");
  const std::string out = testing::MakeTempDir("multicam_line");
  const Outcome r = Calibrate(
      {set, "--models", "pinhole-radtan", "pinhole-equi", "pinhole-radtan", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json results = ReadJson(out + "/results.json");
  EXPECT_EQ(results["cameras"][1]["camera_model"], "pinhole-equi");
  const Json& rig = results["rig"];
  const std::vector<Rigid3> truth = TrueRig(set);
  // Within 3 sigma; the floor (0.05 mm, 0.005 deg) is for the renders' corners, whose
  // 0.015 px scatter makes sigma so small (about 0.013 mm) that the detector's systematic
  // sub-0.02 px biases on the fisheye show (cam1 lands at 2.8 sigma).
  for (int k = 1; k < 3; ++k) {
    const PoseCheck c = CheckCamera(rig["cameras"][k], truth[k]);
    EXPECT_LT(c.trans_mm, std::max(0.05, 3 * c.sigma_trans_mm)) << "cam" << k;
    EXPECT_LT(c.rot_deg, std::max(0.005, 3 * c.sigma_rot_deg)) << "cam" << k;
  }
  // Every pair shares a board (cam0 and cam2 the one ahead, at the edges of their views):
  // three edges, one cycle, consistent.
  EXPECT_EQ(rig["graph"]["edges"].size(), 3u);
  ASSERT_EQ(rig["cycles"].size(), 1u);
  EXPECT_FALSE(rig["cycles"][0]["flagged"].get<bool>()) << rig["cycles"][0].dump();
}

// The line rig's outer cameras catch a few tags of the far boards at their image edges;
// the closed-form intrinsics start (cv::initCameraMatrix2D over every view) failed on such
// glimpses and left the camera uncalibrated. It now retries on the full views.
TEST(MultiCamera, GlimpsesOfOtherBoardsDoNotBreakTheIntrinsicsStart) {
  const Scene scene = ReadSceneYaml(TestImages("line_mixed") + "/scene.yaml");
  const std::vector<CameraObservations> obs =
      ObserveScene(scene, MakeTrajectory(scene), 0.1, 11);
  for (int k : {0, 2}) {
    const IntrinsicsCalibrationResult r =
        CalibrateIntrinsics(CameraModelId::kPinholeRadtan, obs[k]);
    ASSERT_TRUE(r.success) << "cam" << k << ": " << r.message;
    EXPECT_NEAR(r.camera.fx(), scene.cameras[k].fx(), 0.5) << "cam" << k;
    EXPECT_NEAR(r.camera.cx(), scene.cameras[k].cx(), 0.5) << "cam" << k;
  }
}

TEST(MultiCamera, RearCameraOnVisualOdometryAttachesThroughModelC) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "120 frames of visual odometry take minutes under ASan; the visual-odometry "
                  "path is sanitized by calibration/visual_odometry_calibrate_test and the rig "
                  "graph by the other tests here";
#endif
  const std::string set = Rendered("rig_board_and_scene");
  const std::string out = testing::MakeTempDir("multicam_vo");
  const Outcome r =
      Calibrate({set, "--intrinsics", set + "/groundtruth/camchain.yaml", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json rig = ReadJson(out + "/results.json")["rig"];
  const std::vector<Rigid3> truth = TrueRig(set);
  EXPECT_EQ(rig["cameras"][2]["via"], "cam1 -> cam2 (Model C)");
  for (int k = 1; k < 3; ++k) {
    const PoseCheck c = CheckCamera(rig["cameras"][k], truth[k]);
    EXPECT_LT(c.trans_mm, std::max(0.1, 3 * c.sigma_trans_mm)) << "cam" << k;
    EXPECT_LT(c.rot_deg, std::max(0.005, 3 * c.sigma_rot_deg)) << "cam" << k;
  }
  // The rear camera's sigma includes its pair's Model C (metres of VO scale): larger than
  // the stereo pair's.
  EXPECT_GT(CheckCamera(rig["cameras"][2], truth[2]).sigma_trans_mm,
            CheckCamera(rig["cameras"][1], truth[1]).sigma_trans_mm);
}

TEST(MultiCamera, OneCameraIsAnIntrinsicsCalibration) {
  for (const std::string& set : {std::string("fisheye_aprilgrid"), std::string("stereo_aprilgrid")}) {
    SCOPED_TRACE(set);
    // stereo_aprilgrid's cam0 alone, in a folder of its own.
    std::string data = TestImages(set);
    if (set == "stereo_aprilgrid") {
      data = testing::MakeTempDir("multicam_one_camera_data");
      fs::create_directory_symlink(TestImages(set) + "/cam0", data + "/cam0");
      fs::copy_file(TestImages(set) + "/target.yaml", data + "/target.yaml");
    }
    const std::string out = testing::MakeTempDir("multicam_one_camera_" + set);
    std::vector<std::string> args = {data, "--out", out};
    if (set == "fisheye_aprilgrid") args.insert(args.end(), {"--models", "pinhole-equi"});
    const Outcome r = Calibrate(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const Json results = ReadJson(out + "/results.json");
    ASSERT_EQ(results["cameras"].size(), 1u);
    EXPECT_EQ(results["pairs"].size(), 0u);
    EXPECT_TRUE(results["calibration_written"].get<bool>());
    const Camchain chain = ReadCamchainYaml(out + "/camchain.yaml");
    ASSERT_EQ(chain.cameras.size(), 1u);
    const Camchain gt = ReadCamchainYaml(TestImages(set) + "/groundtruth/camchain.yaml");
    const Json& cam = results["cameras"][0];
    for (int i = 0; i < 4; ++i) {
      const double sigma = cam["params_sigma"][i].get<double>();
      EXPECT_NEAR(chain.cameras[0].intrinsics.intrinsics[i], gt.cameras[0].intrinsics.intrinsics[i],
                  std::max(0.5, 4 * sigma))
          << "parameter " << i;
      EXPECT_GT(sigma, 0.0);
    }
    EXPECT_LT(cam["reprojection_rms_px"].get<double>(), 0.1);
    const std::string html = ReadFileToString(out + "/report.html");
    EXPECT_NE(html.find("intrinsics calibration, no extrinsics"), std::string::npos);
  }
}

// Detections of the surround scene (render/observe.h) with a camera whose frames share no
// instant with the others: it cannot be connected; the report says why and refuses.
TEST(MultiCamera, CameraWithoutCommonFramesIsDiagnosedNotGuessed) {
  const Scene scene = ReadSceneYaml(TestImages("surround_aprilgrid") + "/scene.yaml");
  CalibrationInput input = SurroundDetections(scene, 0.1, 5);
  for (FrameObservations& f : input.cameras[3].frames) f.frame_id += "1";  // other instants
  CalibrateOptions options;
  options.intrinsics = scene.camchain;
  const CalibrationReport report = Calibrate(input, options);
  ASSERT_EQ(report.rig.cameras.size(), 4u);
  EXPECT_TRUE(report.rig.cameras[1].connected);
  EXPECT_TRUE(report.rig.cameras[2].connected);
  EXPECT_FALSE(report.rig.cameras[3].connected);
  const std::vector<std::string> refusals = report.Refusals();
  ASSERT_EQ(refusals.size(), 1u);
  EXPECT_NE(refusals[0].find("cam3 is not connected to the reference cam0"), std::string::npos)
      << refusals[0];
  EXPECT_NE(refusals[0].find("see the same board"), std::string::npos) << refusals[0];
}

// The same through `rigcal calibrate --observations`: exit 3, the refusal on stderr, no
// camchain.yaml.
TEST(MultiCamera, UnconnectedCameraExitsThreeWithItsDiagnosis) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "detecting 160 images takes minutes under ASan; the same diagnosis is "
                  "sanitized by CameraWithoutCommonFramesIsDiagnosedNotGuessed";
#endif
  const std::string set = Rendered("surround_aprilgrid");
  const std::string obs = testing::MakeTempDir("multicam_unconnected_obs");
  {
    std::vector<std::string> args = {"detect", set, "--out", obs};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const int status = cli::RunGuarded("detect", cli::RunDetect, static_cast<int>(argv.size()),
                                       argv.data());
    ::testing::internal::GetCapturedStderr();
    ::testing::internal::GetCapturedStdout();
    ASSERT_EQ(status, 0);
  }
  // cam3's frames at other instants than everyone else's.
  std::string text = ReadFileToString(obs + "/cam3.csv"), shifted;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    shifted += (line.empty() || line[0] == '#' || line.rfind("frame", 0) == 0)
                   ? line + "\n"
                   : line.substr(0, line.find(',')) + "1" + line.substr(line.find(',')) + "\n";
  }
  WriteFileAtomically(obs + "/cam3.csv", shifted);
  const std::string out = testing::MakeTempDir("multicam_unconnected");
  const Outcome r = Calibrate({"--observations", obs, "--target", set + "/target.yaml",
                               "--intrinsics", set + "/groundtruth/camchain.yaml", "--out", out});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("cam3 is not connected to the reference cam0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/camchain.yaml"));
  const Json results = ReadJson(out + "/results.json");
  EXPECT_FALSE(results["calibration_written"].get<bool>());
  EXPECT_FALSE(results["rig"]["cameras"][3]["connected"].get<bool>());
  EXPECT_TRUE(results["rig"]["cameras"][2]["connected"].get<bool>());
}

// NEES of the joint covariance over independent draws of the surround scene's detections
// (pixel noise 0.15 px; intrinsics calibrated): chi-square with 18 dof per draw when the
// covariance is right.
TEST(MultiCamera, JointCovarianceNeesIsInItsChiSquareBand) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "statistical (four full calibrations); the same code runs in the normal suite";
#endif
  const Scene scene = ReadSceneYaml(TestImages("surround_aprilgrid") + "/scene.yaml");
  const Trajectory trajectory = MakeTrajectory(scene);
  double nees = 0;
  int dof = 0;
  for (int s = 0; s < 4; ++s) {
    CalibrationInput input;
    input.dataset = "surround (detections)";
    input.targets = scene.targets;
    input.cameras = ObserveScene(scene, trajectory, 0.15, 1701 + 7919 * s);
    CalibrateOptions options;
    options.num_threads = 2;
    const CalibrationReport report = Calibrate(input, options);
    ASSERT_TRUE(report.rig.AllConnected());
    ASSERT_EQ(report.rig.cov.rows(), 18);
    Eigen::VectorXd e(18);
    for (int k = 1; k < 4; ++k) {
      e.segment<6>(6 * (k - 1)) = LogSE3(report.rig.cameras[k].T_cam_ref * scene.T_cam_rig[k].Inverse());
    }
    nees += e.dot(report.rig.cov.ldlt().solve(e));
    dof += 18;
    for (const RigCycleReport& c : report.rig.cycles) EXPECT_FALSE(c.flagged) << "seed " << s;
  }
  // 99% band of chi2(72) / 72: [0.64, 1.44].
  EXPECT_GT(nees / dof, 0.64) << nees;
  EXPECT_LT(nees / dof, 1.44) << nees;
}

// The report keeps the options it was made with, resolved: the thread count actually used,
// and the model, odometry and board-copies choices as given.
TEST(MultiCamera, ReportKeepsItsResolvedOptions) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a full 4-camera calibration; CameraWithoutCommonFramesIsDiagnosedNotGuessed "
                  "runs the same path under the sanitizers";
#endif
  const Scene scene = ReadSceneYaml(TestImages("surround_aprilgrid") + "/scene.yaml");
  const CalibrationInput input = SurroundDetections(scene, 0.15, 1701);
  CalibrateOptions options;
  options.num_threads = 0;  // all cores
  options.model = ExtrinsicModel::kA;
  options.odometry = OdometrySource::kBoard;
  options.board_copies = BoardCopies::kShared;
  const CalibrationReport report = Calibrate(input, options);
  EXPECT_EQ(report.options.num_threads, ResolveThreads(0));
  EXPECT_GE(report.options.num_threads, 1);
  ASSERT_TRUE(report.options.model.has_value());
  EXPECT_EQ(*report.options.model, ExtrinsicModel::kA);
  EXPECT_EQ(report.options.odometry, OdometrySource::kBoard);
  EXPECT_EQ(report.options.board_copies, BoardCopies::kShared);
  // The requested model is the recommended one wherever it is usable, and nothing else is.
  ASSERT_FALSE(report.pairs.empty());
  int with_a = 0;
  for (const PairReport& p : report.pairs) {
    const ModelReport* a = p.Model(ExtrinsicModel::kA);
    const bool usable = a != nullptr && a->status == ModelStatus::kOk;
    with_a += usable ? 1 : 0;
    EXPECT_EQ(p.recommended.has_value(), usable) << p.recommendation;
    if (usable) {
      EXPECT_EQ(*p.recommended, ExtrinsicModel::kA) << p.recommendation;
    }
  }
  EXPECT_GE(with_a, 3);  // the surround's neighbours share boards
}

}  // namespace
}  // namespace rigcal
