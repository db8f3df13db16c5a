// `rigcal calibrate` on a rig whose second camera sees no board (issue 9):
// Model C from cam0's board odometry and cam1's monocular visual odometry,
// with the VO's scale estimated; and the diagnoses when that cannot work.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "calibrate_test_util.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/dataset.h"
#include "rigcal/odometry/visual_odometry.h"
#include "rigcal/render/trajectory.h"
#include "rigcal/util/atomic_file.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using namespace calibrate_test;

const char kSet[] = "nonoverlap_board_and_scene";

std::string TrueIntrinsics(const std::string& set_dir) {
  return set_dir + "/groundtruth/camchain.yaml";
}

// cam1's centre in the world at `frame_id` (a timestamp), from the ground truth.
Eigen::Vector3d TrueCam1Centre(const std::string& set_dir, const std::string& frame_id) {
  const Trajectory rig = ReadPosesCsv(set_dir + "/groundtruth/rig_poses.csv");
  const Rigid3 T_cam1_cam0 = *ReadCamchainYaml(TrueIntrinsics(set_dir)).cameras.at(1).T_cn_cnm1;
  for (int k = 0; k < rig.NumFrames(); ++k) {
    if (std::to_string(rig.timestamps_ns[k]) == frame_id) {
      return (rig.T_world_rig[k] * T_cam1_cam0.Inverse()).translation;
    }
  }
  ADD_FAILURE() << "frame " << frame_id << " not in the ground truth";
  return Eigen::Vector3d::Zero();
}

// The rigcal binary's `calibrate` of the full board+scene render into
// MakeTempDir(name), run once per name and test binary (about 20 s each).
struct VoRun {
  std::string out;
  Outcome outcome;
};
const VoRun& CalibrateBoardAndScene(const std::string& name) {
  static std::map<std::string, VoRun> runs;
  auto it = runs.find(name);
  if (it == runs.end()) {
    const std::string set = Rendered(kSet);
    VoRun run;
    run.out = testing::MakeTempDir(name);
    run.outcome = CalibrateBinary({set, "--intrinsics", TrueIntrinsics(set), "--out", run.out},
                                  run.out + "_log");
    it = runs.emplace(name, run).first;
  }
  return it->second;
}

TEST(CalibrateVisualOdometry, BoardAndSceneSetRecoversExtrinsicsAndScale) {
  const std::string set = Rendered(kSet);
  const VoRun& run = CalibrateBoardAndScene("calibrate_vo_a");
  const std::string& out = run.out;
  const Outcome& r = run.outcome;
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("visual odometry ok"), std::string::npos) << r.out;
  const Json j = ReadJson(out + "/results.json");
  EXPECT_EQ(j["cameras"][0]["odometry"], "board");
  ASSERT_EQ(j["cameras"][1]["odometry"], "visual");
  const Json& vo = j["cameras"][1]["visual_odometry"];
  EXPECT_EQ(vo["status"], "ok") << vo["message"];
  EXPECT_EQ(vo["frames_localised"], 120);
  const Json& models = j["pairs"][0]["models"];
  EXPECT_EQ(models["A"]["status"], "not_applicable");
  EXPECT_EQ(models["B"]["status"], "not_applicable");
  const Json& C = models["C"];
  ASSERT_EQ(C["status"], "ok") << C.dump();
  EXPECT_EQ(j["pairs"][0]["recommended"], "C");

  const ModelError e = ErrorOf(C, GroundTruth(kSet));
  // Scale: one VO unit is the distance between cam1's centres at the two
  // initialisation frames (odometry/visual_odometry.h).
  const Json& init = vo["init_frames"];
  const double true_scale = (TrueCam1Centre(set, init[1].get<std::string>()) -
                             TrueCam1Centre(set, init[0].get<std::string>()))
                                .norm();
  const double scale = C["vo_scale_m_per_unit"].get<double>();
  const double sigma_scale = C["sigma_vo_scale"].get<double>();
  const double scale_error = scale / true_scale - 1.0;
  std::printf("board+scene Model C with VO: translation error %.3f mm, rotation error %.4f deg, "
              "max %.2f sigma; scale %.6f vs %.6f (%.3f%%, %.2f sigma)\n",
              e.trans_mm, e.rot_deg, e.max_sigmas, scale, true_scale, 100 * scale_error,
              std::abs(scale - true_scale) / sigma_scale);
  // Issue 9 asks for 10 mm, 0.2 deg and a 1% scale; measured 0.074 mm, 0.001 deg, 0.016%.
  EXPECT_LE(e.trans_mm, 1.0);
  EXPECT_LE(e.rot_deg, 0.02);
  EXPECT_LE(e.max_sigmas, 3.0);
  EXPECT_LE(std::abs(scale_error), 0.002);
  EXPECT_LE(std::abs(scale - true_scale), 3.0 * sigma_scale);
  // The camchain carries cam1 with the given intrinsics and Model C's extrinsics.
  const Camchain written = ReadCamchainYaml(out + "/camchain.yaml");
  EXPECT_LT(TranslationDistance(*written.cameras[1].T_cn_cnm1, JsonTransform(C["T"])), 1e-12);
}

// Issue 10's determinism on the VO path (KLT, RANSAC, bundle adjustments,
// Model C with scale): a second run of the binary gives a byte-identical
// results.json and camchain.yaml (same folder-name length, so the paths in
// them agree).
TEST(CalibrateVisualOdometry, SecondRunIsByteIdentical) {
  const VoRun& a = CalibrateBoardAndScene("calibrate_vo_a");
  const VoRun& b = CalibrateBoardAndScene("calibrate_vo_b");
  ASSERT_EQ(a.outcome.status, 0) << a.outcome.err;
  ASSERT_EQ(b.outcome.status, 0) << b.outcome.err;
  for (const char* f : {"results.json", "camchain.yaml"}) {
    std::string x = ReadFileToString(a.out + "/" + f), y = ReadFileToString(b.out + "/" + f);
    EXPECT_FALSE(x.empty()) << f;
    // All but the command line, which names OUTDIR.
    if (std::string(f) == "results.json") x = testing::WithoutRunRecord(x), y = testing::WithoutRunRecord(y);
    EXPECT_TRUE(x == y) << f << " differs between two runs on the same input";
  }
}

// The odometry alone on cam1 of the rendered set: the rotation of every
// motion (consecutive frames and frames 10, 15, 20 apart) against the truth.
TEST(CalibrateVisualOdometry, OdometryAloneRotationErrorPerMotion) {
  const std::string set = Rendered(kSet);
  const Dataset dataset = DiscoverDataset(set);
  std::vector<std::string> ids, paths;
  for (const DatasetFrame& f : dataset.frames) {
    ids.push_back(f.id);
    paths.push_back(f.image_paths.at(1));
  }
  const Camchain truth = ReadCamchainYaml(TrueIntrinsics(set));
  const Camera camera = ToCamera(truth.cameras.at(1).intrinsics, "camchain");
  const VisualOdometryResult vo = RunMonocularOdometry(camera, ids, paths);
  ASSERT_EQ(vo.status, VoStatus::kOk) << vo.message;
  const Trajectory rig = ReadPosesCsv(set + "/groundtruth/rig_poses.csv");
  ASSERT_EQ(rig.NumFrames(), static_cast<int>(ids.size()));
  const Rigid3 T_cam0_cam1 = truth.cameras.at(1).T_cn_cnm1->Inverse();
  for (int step : {1, 10, 15, 20}) {
    std::vector<double> errors_deg;
    for (size_t k = 0; k + step < ids.size(); ++k) {
      const Rigid3 M_true = (rig.T_world_rig[k] * T_cam0_cam1).Inverse() *
                            (rig.T_world_rig[k + step] * T_cam0_cam1);
      const Rigid3 M_vo = vo.T_world_cam[k].Inverse() * vo.T_world_cam[k + step];
      errors_deg.push_back(RotationDistance(M_vo, M_true) * 180.0 / M_PI);
    }
    std::sort(errors_deg.begin(), errors_deg.end());
    const double median = errors_deg[errors_deg.size() / 2];
    std::printf("VO on the rendered corridor, motions %d frames apart: rotation error median "
                "%.4f deg, max %.4f deg (%zu motions)\n",
                step, median, errors_deg.back(), errors_deg.size());
    // Issue 9 asks for <= 0.1 deg; measured 0.0006-0.0017 deg.
    EXPECT_LE(median, 0.02) << step;
  }
}

TEST(CalibrateVisualOdometry, SceneCameraNeedsGivenIntrinsics) {
  const std::string out = testing::MakeTempDir("calibrate_vo_no_intrinsics");
  const Outcome r = Calibrate({TestImages(kSet), "--out", out});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cam1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--intrinsics"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "results.json"));
}

TEST(CalibrateVisualOdometry, BoardOdometryOnlyRejectsASceneCamera) {
  const std::string set = TestImages(kSet);
  const std::string out = testing::MakeTempDir("calibrate_vo_board_only");
  const Outcome r = Calibrate(
      {set, "--intrinsics", TrueIntrinsics(set), "--odometry", "board", "--out", out});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no board was detected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--odometry auto"), std::string::npos) << r.err;
}

TEST(CalibrateVisualOdometry, ObservationsCannotFeedVisualOdometry) {
  const std::string set = TestImages(kSet);
  const std::string dir = testing::MakeTempDir("calibrate_vo_observations");
  const std::string rigcal = std::string(RIGCAL_BINARY_DIR) + "/rigcal";
  ASSERT_EQ(std::system((rigcal + " detect " + set + " --out " + dir + "/obs > /dev/null 2>&1").c_str()), 0);
  const Outcome r = Calibrate({"--observations", dir + "/obs", "--target", set + "/target.yaml",
                               "--intrinsics", TrueIntrinsics(set), "--out", dir + "/out"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("instead of --observations"), std::string::npos) << r.err;
}

// The same rig and trajectory without the corridor: cam1 sees only the
// background at infinity, which moves with rotation alone. Visual odometry
// cannot initialise (no parallax), so Model C is a diagnosis, never a number.
TEST(CalibrateVisualOdometry, SceneWithoutDepthIsExit3WithDiagnosis) {
  const std::string dir = testing::MakeTempDir("calibrate_vo_no_parallax");
  YAML::Node scene = YAML::LoadFile(TestImages(kSet) + "/scene.yaml");
  scene.remove("planes");
  scene["trajectory"]["num_frames"] = 24;
  {
    std::ofstream f(dir + "/scene.yaml");
    f << scene;
  }
  const std::string rigcal = std::string(RIGCAL_BINARY_DIR) + "/rigcal";
  ASSERT_EQ(std::system((rigcal + " render " + dir + "/scene.yaml --out " + dir +
                         "/set > /dev/null 2>&1").c_str()), 0);
  const Outcome r = Calibrate({dir + "/set", "--intrinsics", TrueIntrinsics(dir + "/set"),
                               "--out", dir + "/out"});
  EXPECT_EQ(r.status, 3) << r.err;
  const Json j = ReadJson(dir + "/out/results.json");
  EXPECT_EQ(j["cameras"][1]["visual_odometry"]["status"], "no_parallax");
  const Json& C = j["pairs"][0]["models"]["C"];
  EXPECT_EQ(C["status"], "unobservable");
  EXPECT_NE(C["reason"].get<std::string>().find("Translate the rig"), std::string::npos) << C;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "out" / "camchain.yaml"));
}

}  // namespace
}  // namespace rigcal
