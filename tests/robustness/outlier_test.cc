// Wrong detections among good ones (issue 10): a few frames of the full
// rendered stereo sets carry a mis-decoded tag, a mirrored board, corners
// shifted as by motion blur, or a checkerboard turned by 180 degrees. With the
// true intrinsics given (--intrinsics; the 3-sigma honesty with calibrated
// intrinsics is tested in tests/calibration), `rigcal calibrate --observations`
// must still land within 3 sigma of the ground truth and list the bad frames
// in results.json: the ones a single camera can tell (mis-decoded tag,
// mirrored board) under cameras[].rejected_frames, the ones only the pair
// shows (blur shift, 180-degree turn) under pairs[0].models.A.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rigcal/cli/detect_command.h"
#include "rigcal/io/observation_io.h"
#include "rigcal/geometry/rotation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/dataset.h"
#include "robustness_util.h"
#include "testing/test_util.h"

namespace rigcal {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string Rendered(const std::string& set) { return std::string(RIGCAL_RENDERED_DIR) + "/" + set; }

// `rigcal detect` of the full rendered set, once per set and test run.
std::string Observations(const std::string& set) {
  const std::string out = testing::MakeTempDir("outlier_detect_" + set);
  const testing::Outcome r = testing::RunCommand("detect", cli::RunDetect, {Rendered(set), "--out", out});
  EXPECT_EQ(r.status, 0) << r.err;
  return out;
}

BoardObservation& BoardOf(CameraObservations& cam, size_t frame) {
  EXPECT_LT(frame, cam.frames.size());
  EXPECT_FALSE(cam.frames[frame].result.boards.empty());
  return cam.frames[frame].result.boards[0];
}

struct CalibrationRun {
  Json results;
  std::set<std::string> pose_rejected;  // frame ids under cameras[].rejected_frames
  double trans_mm = 0, rot_deg = 0, max_sigmas = 0;

  // `frame_id` is listed as rejected: by a camera, or by Model A (the
  // pose-level estimator's measurement indices, or any entry of the model's
  // JSON that names the frame).
  bool Listed(const std::string& frame_id) const {
    if (pose_rejected.count(frame_id)) return true;
    const Json& A = results["pairs"][0]["models"]["A"];
    return model_rejected.count(frame_id) > 0 ||
           A.dump().find("\"" + frame_id) != std::string::npos;
  }
  std::set<std::string> model_rejected;
};

Rigid3 JsonTransform(const Json& t) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = t[r][c].get<double>();
  }
  return Rigid3::FromMatrix(m);
}

// Calibrates cam0.csv + `cam1` with the true intrinsics and compares Model A
// with the truth (errors per tangent axis in units of its own sigma).
CalibrationRun Calibrate(const std::string& set, const std::string& obs_dir, const CameraObservations& cam1,
              const std::string& name) {
  const std::string dir = testing::MakeTempDir("outlier_" + name);
  fs::copy_file(obs_dir + "/cam0.csv", dir + "/cam0.csv");
  WriteObservationsCsv(dir + "/cam1.csv", cam1);
  const std::string gt = Rendered(set) + "/groundtruth/camchain.yaml";
  const testing::Outcome r = testing::RunCalibrate({"--observations", dir, "--target",
                                                    Rendered(set) + "/target.yaml", "--intrinsics",
                                                    gt, "--out", dir + "/out"});
  EXPECT_EQ(r.status, 0) << r.err;
  CalibrationRun run;
  if (r.status != 0) return run;
  run.results = testing::ReadJson(dir + "/out/results.json");
  for (const auto& cam : run.results["cameras"]) {
    for (const auto& f : cam["rejected_frames"]) {
      const std::string s = f.get<std::string>();
      run.pose_rejected.insert(s.substr(0, s.find(':')));
    }
  }
  const Json& A = run.results["pairs"][0]["models"]["A"];
  EXPECT_EQ(A["status"], "ok");
  if (A["message"].get<std::string>().rfind("Model A:", 0) == 0) {
    // Pose-level estimate: `rejected` indexes the frames both cameras posed, in order.
    std::vector<std::string> common;
    for (const auto& f : ReadObservationsCsv(obs_dir + "/cam0.csv").frames) {
      if (run.pose_rejected.count(f.frame_id) == 0) common.push_back(f.frame_id);
    }
    for (const auto& k : A["rejected"]) run.model_rejected.insert(common.at(k.get<size_t>()));
  }
  const Rigid3 truth = *ReadCamchainYaml(gt).cameras.at(1).T_cn_cnm1;
  const Rigid3 T = JsonTransform(A["T"]);
  const Vector6d e = LogSE3(T * truth.Inverse());
  run.trans_mm = 1e3 * (T.translation - truth.translation).norm();
  run.rot_deg = RotationDistance(T, truth) * 180.0 / M_PI;
  for (int i = 0; i < 6; ++i) {
    run.max_sigmas = std::max(run.max_sigmas, std::abs(e(i)) / std::sqrt(A["cov"][i][i].get<double>()));
  }
  std::printf("%s: Model A translation error %.4f mm, rotation error %.5f deg, max %.2f sigma\n",
              name.c_str(), run.trans_mm, run.rot_deg, run.max_sigmas);
  return run;
}

// A calibration with damaged frames and which frames were damaged how.
struct OutlierCase {
  CalibrationRun run;
  std::set<std::string> pose_level_bad;  // wrong for one camera alone
  std::set<std::string> pair_level_bad;  // consistent for one camera, wrong for the pair
  std::set<std::string> AllBad() const {
    std::set<std::string> all = pose_level_bad;
    all.insert(pair_level_bad.begin(), pair_level_bad.end());
    return all;
  }
};

// stereo_aprilgrid, cam1: a mis-decoded tag pair, corners shifted by
// motion blur, and a mirrored board. Calibrated once per test run.
const OutlierCase& AprilGridCase() {
  static const OutlierCase result = [] {
    const std::string set = "stereo_aprilgrid";
    const std::string obs = Observations(set);
    CameraObservations cam1 = ReadObservationsCsv(obs + "/cam1.csv");
    EXPECT_GE(cam1.frames.size(), 25u);
    const double tag = 0.088, pitch = 1.3 * tag, width = 6 * pitch - 0.3 * tag;

    // Frame 5: two neighbouring tags decoded as each other (ids and board points swapped).
    BoardObservation& misdecoded = BoardOf(cam1, 5);
    std::map<int, int> corners_of_tag;
    for (const auto& c : misdecoded.corners) corners_of_tag[c.corner_id / 4]++;
    int swapped = -1;
    for (const auto& [t, n] : corners_of_tag) {
      if (n == 4 && t % 6 != 5 && corners_of_tag.count(t + 1) && corners_of_tag[t + 1] == 4) {
        swapped = t;
        break;
      }
    }
    EXPECT_GE(swapped, 0);
    for (auto& c : misdecoded.corners) {
      const int t = c.corner_id / 4;
      if (t != swapped && t != swapped + 1) continue;
      const int d = t == swapped ? 1 : -1;
      c.corner_id += 4 * d;
      c.point_in_board.x() += d * pitch;
    }
    std::sort(misdecoded.corners.begin(), misdecoded.corners.end(),
              [](const auto& a, const auto& b) { return a.corner_id < b.corner_id; });
    // Frame 12: motion blur, every corner 1.5 px to the right.
    for (auto& c : BoardOf(cam1, 12).corners) c.pixel.x() += 1.5;
    // Frame 20: the board read mirrored (x -> width - x).
    for (auto& c : BoardOf(cam1, 20).corners) c.point_in_board.x() = width - c.point_in_board.x();
    OutlierCase c;
    c.pose_level_bad = {cam1.frames[5].frame_id, cam1.frames[20].frame_id};
    c.pair_level_bad = {cam1.frames[12].frame_id};
    c.run = Calibrate(set, obs, cam1, "aprilgrid");
    return c;
  }();
  return result;
}

// stereo_checkerboard, cam1: one frame with the board's 180-degree ambiguity
// resolved wrongly, corner (r, c) reported as (rows-1-r, cols-1-c). The pose
// fits that camera's corners exactly; only the pair shows the error.
const OutlierCase& CheckerboardCase() {
  static const OutlierCase result = [] {
    const std::string set = "stereo_checkerboard";
    const std::string obs = Observations(set);
    CameraObservations cam1 = ReadObservationsCsv(obs + "/cam1.csv");
    EXPECT_GE(cam1.frames.size(), 25u);
    const int rows = 6, cols = 9;
    const double spacing = 0.04;
    BoardObservation& turned = BoardOf(cam1, 8);
    EXPECT_EQ(turned.NumCorners(), rows * cols);
    for (auto& c : turned.corners) {
      const int r = rows - 1 - c.corner_id / cols, k = cols - 1 - c.corner_id % cols;
      c.corner_id = r * cols + k;
      c.point_in_board = Eigen::Vector3d(k * spacing, r * spacing, 0.0);
    }
    std::sort(turned.corners.begin(), turned.corners.end(),
              [](const auto& a, const auto& b) { return a.corner_id < b.corner_id; });
    OutlierCase c;
    c.pair_level_bad = {cam1.frames[8].frame_id};
    c.run = Calibrate(set, obs, cam1, "checkerboard");
    return c;
  }();
  return result;
}

void ExpectWithinThreeSigma(const CalibrationRun& run) {
  EXPECT_LE(run.max_sigmas, 3.0);
  EXPECT_LE(run.trans_mm, 0.1);
  EXPECT_LE(run.rot_deg, 0.01);
}

TEST(Outliers, AprilGridWithBadFramesStaysWithinThreeSigma) {
  const OutlierCase& c = AprilGridCase();
  ExpectWithinThreeSigma(c.run);
  for (const std::string& f : c.pose_level_bad) EXPECT_EQ(c.run.pose_rejected.count(f), 1u) << f;
  for (const std::string& f : c.run.pose_rejected) {
    EXPECT_EQ(c.AllBad().count(f), 1u) << "good frame " << f << " rejected";
  }
}

TEST(Outliers, CheckerboardTurnedBy180DegreesStaysWithinThreeSigma) {
  const OutlierCase& c = CheckerboardCase();
  ExpectWithinThreeSigma(c.run);
  EXPECT_TRUE(c.run.pose_rejected.empty());
}

// Frames only the pair shows as wrong are rejected by the pixel-level
// adjustment (RigBundleAdjustmentResult::rejected_views) and listed under
// pairs[0].models.A.rejected_frames as "frame: camera b, board 0, reason".
TEST(Outliers, PairLevelOutliersAreListedInResultsJson) {
  for (const OutlierCase* c : {&AprilGridCase(), &CheckerboardCase()}) {
    for (const std::string& f : c->pair_level_bad) EXPECT_TRUE(c->run.Listed(f)) << f;
  }
}

}  // namespace
}  // namespace rigcal
