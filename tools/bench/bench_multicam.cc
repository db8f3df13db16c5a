// Benchmark (not a test): rigcal's joint N-camera calibration against composing two-camera
// calibrations along the folder order (what rigcal did before the camera graph, and what a
// user of a pairwise tool gets), on multi-camera scenes with their truth:
//   surround_aprilgrid  4 cameras 90 deg apart, consecutive folders share no board
//   line_mixed          3 cameras in a line, pinhole / fisheye / pinhole, partial overlap
//   line_stereo_down    3 cameras in a line, the middle one looking down at its own board
//                       (tools/bench/scenes/line_stereo_down.yaml)
// Each seed draws detections of the scene's trajectory (render/observe.h: the true corners
// plus N(0, sigma^2) pixel noise, as a detector returns them). Per seed and camera: the error
// of T_cam_ref (mm, deg) for the joint solution and for the chained pairs, and the joint
// covariance's NEES over all cameras (chi-square with 6 (N-1) dof when the covariance is
// right), and the joint covariance of the farthest camera: the Cramer-Rao bound, so chained
// error / bound is the most any estimator could gain over the chain; the cycle checks' mean
// d2 (6 for honest, independent edges) and how many were flagged. Then the time of 4
// cameras x 200 frames (minimum of the repeats).
//
// Usage: build/bench_multicam [--seeds 5] [--frames 40] [--sigma 0.15] [--time-frames 200]
//                             [--repeats 2] [--given]
//                             [--set surround_aprilgrid|line_mixed|line_stereo_down|SCENE.yaml]
// --given: the true intrinsics are given (not calibrated), isolating the extrinsics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "rigcal/calibration/calibrate.h"
#include "rigcal/render/observe.h"
#include "rigcal/render/scene.h"
#include "rigcal/report/results_writer.h"

namespace rigcal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct Error {
  double mm = NAN, deg = NAN;
  Vector6d delta = Vector6d::Constant(NAN);
};

Error ErrorOf(const Rigid3& estimate, const Rigid3& truth) {
  Error e;
  e.delta = LogSE3(estimate * truth.Inverse());
  e.deg = e.delta.head<3>().norm() * kRadToDeg;
  e.mm = 1e3 * (estimate * truth.Inverse()).translation.norm();
  return e;
}

// A set's scene file: SCENE.yaml as given, a benchmark scene (tools/bench/scenes/SET.yaml),
// or a shipped set's (test_images/SET/scene.yaml).
std::string ScenePath(const std::string& set) {
  if (set.size() > 5 && set.compare(set.size() - 5, 5, ".yaml") == 0) return set;
  const std::string bench = std::string(RIGCAL_SOURCE_DIR) + "/tools/bench/scenes/" + set + ".yaml";
  if (std::filesystem::exists(bench)) return bench;
  return std::string(RIGCAL_SOURCE_DIR) + "/test_images/" + set + "/scene.yaml";
}

Scene LoadScene(const std::string& set, int frames) {
  Scene scene = ReadSceneYaml(ScenePath(set));
  if (scene.trajectory_type == TrajectoryType::kSweep) scene.sweep.num_frames = frames;
  if (scene.trajectory_type == TrajectoryType::kSmooth) scene.smooth.num_frames = frames;
  return scene;
}

bool g_given = false;  // --given: the true intrinsics instead of calibrating them

CalibrateOptions OptionsFor(const Scene& scene, const std::vector<int>& cams) {
  CalibrateOptions o;
  if (g_given) {
    Camchain chain;
    for (int k : cams) chain.cameras.push_back(scene.camchain.cameras[k]);
    for (size_t i = 0; i < chain.cameras.size(); ++i) chain.cameras[i].T_cn_cnm1.reset();
    o.intrinsics = chain;
  }
  o.camera_models.clear();
  for (int k : cams) o.camera_models.push_back(scene.cameras[k].model_id);
  o.num_threads = 2;
  return o;
}

CalibrationReport Run(const Scene& scene, const std::vector<CameraObservations>& obs,
                      const std::vector<int>& cams) {
  CalibrationInput input;
  input.dataset = "bench_multicam";
  input.targets = scene.targets;
  for (int k : cams) input.cameras.push_back(obs[k]);
  return Calibrate(input, OptionsFor(scene, cams));
}

void Accuracy(const std::string& set, int seeds, int frames, double sigma) {
  const Scene scene = LoadScene(set, frames);
  const Trajectory trajectory = MakeTrajectory(scene);
  const int n = static_cast<int>(scene.cameras.size());
  std::printf("\n== %s: %d cameras, %d frames, sigma %.2f px, %d seeds ==\n", set.c_str(), n,
              frames, sigma, seeds);
  std::printf("%5s %-5s %12s %12s   %12s %12s\n", "seed", "cam", "joint mm", "joint deg",
              "chained mm", "chained deg");
  double joint_ss = 0, chain_ss = 0, joint_rot_ss = 0, chain_rot_ss = 0, nees_sum = 0;
  double bound_ss = 0, bound_rot_ss = 0;  // the joint covariance's trace: the Cramer-Rao bound
  int nees_count = 0, far_count = 0;
  double cycle_d2_sum = 0;  // the cycle checks' statistics: chi-square with 6 dof each when honest
  int cycle_count = 0, cycles_flagged = 0;
  double joint_s = INFINITY;  // the fastest of the seeds' joint calibrations
  for (int s = 0; s < seeds; ++s) {
    const std::vector<CameraObservations> obs =
        ObserveScene(scene, trajectory, sigma, 1701 + 7919 * s);
    std::vector<int> all(n);
    for (int k = 0; k < n; ++k) all[k] = k;
    const auto t0 = std::chrono::steady_clock::now();
    const CalibrationReport joint = Run(scene, obs, all);
    joint_s = std::min(
        joint_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (const RigCycleReport& cycle : joint.rig.cycles) {
      cycle_d2_sum += cycle.mahalanobis2;
      cycles_flagged += cycle.flagged;
      ++cycle_count;
    }
    // The chain: two-camera calibrations (k-1, k), composed from cam0.
    std::vector<Rigid3> chained(n);
    std::vector<bool> chain_ok(n, true);
    for (int k = 1; k < n; ++k) {
      const CalibrationReport pair = Run(scene, obs, {k - 1, k});
      const std::optional<Rigid3> T = RigTransform(pair, 1, 0);
      chain_ok[k] = chain_ok[k - 1] && T.has_value();
      if (chain_ok[k]) chained[k] = *T * chained[k - 1];
    }
    // A camera left out shows as nan below; say why.
    if (!joint.rig.AllConnected()) {
      for (const std::string& r : joint.Refusals()) std::printf("  refused: %s\n", r.c_str());
    }
    Eigen::VectorXd stacked(6 * (n - 1));
    bool all_connected = joint.rig.AllConnected();
    for (int k = 1; k < n; ++k) {
      const Rigid3& truth = scene.T_cam_rig[k];
      const RigCameraPose& c = joint.rig.cameras[k];
      const Error ej = c.connected ? ErrorOf(c.T_cam_ref, truth) : Error();
      const Error ec = chain_ok[k] ? ErrorOf(chained[k], truth) : Error();
      stacked.segment<6>(6 * (k - 1)) = ej.delta;
      std::printf("%5d %-5s %12.4f %12.5f   %12.4f %12.5f\n", s, ("cam" + std::to_string(k)).c_str(),
                  ej.mm, ej.deg, ec.mm, ec.deg);
      if (k == n - 1) {
        joint_ss += ej.mm * ej.mm;
        chain_ss += ec.mm * ec.mm;
        joint_rot_ss += ej.deg * ej.deg;
        chain_rot_ss += ec.deg * ec.deg;
        if (c.connected) {
          bound_rot_ss += c.cov.topLeftCorner<3, 3>().trace() * kRadToDeg * kRadToDeg;
          bound_ss += 1e6 * c.cov.bottomRightCorner<3, 3>().trace();
        }
        ++far_count;
      }
    }
    if (all_connected && joint.rig.cov.rows() == stacked.size()) {
      nees_sum += stacked.dot(joint.rig.cov.ldlt().solve(stacked));
      ++nees_count;
    }
  }
  const double jr = std::sqrt(joint_ss / far_count), cr = std::sqrt(chain_ss / far_count);
  const double jd = std::sqrt(joint_rot_ss / far_count), cd = std::sqrt(chain_rot_ss / far_count);
  std::printf("farthest camera (cam%d) RMS error: joint %.4f mm %.5f deg, chained pairs %.4f mm "
              "%.5f deg: chained/joint %.2fx (translation) %.2fx (rotation)\n",
              n - 1, jr, jd, cr, cd, cr / jr, cd / jd);
  // No unbiased estimator beats the Cramer-Rao bound on average; the joint adjustment is the
  // maximum-likelihood estimate of the whole rig, so its covariance is that bound, and chained
  // RMS / bound is the largest ratio any estimator could reach against the chain.
  const double br = std::sqrt(bound_ss / far_count), bd = std::sqrt(bound_rot_ss / far_count);
  std::printf("Cramer-Rao bound of cam%d (joint covariance): %.4f mm %.5f deg; chained / bound "
              "%.2fx (translation) %.2fx (rotation), the most any estimator could gain\n",
              n - 1, br, bd, cr / br, cd / bd);
  if (cycle_count > 0) {
    std::printf("cycle checks: mean d2 %.2f over %d cycles (6 when the edges' covariances are "
                "right), %d flagged (expected %.2f at p = 0.0027)\n",
                cycle_d2_sum / cycle_count, cycle_count, cycles_flagged, 0.0027 * cycle_count);
  }
  std::printf("joint calibration of %d cameras x %d frames: %.2f s (fastest seed)\n", n,
              frames, joint_s);
  const int dof = 6 * (n - 1) * nees_count;
  std::printf("joint NEES: %.1f over %d dof (mean %.2f per dof; 99%% band of the mean for this "
              "dof about [%.2f, %.2f])\n",
              nees_sum, dof, nees_sum / dof, 1 - 2.576 * std::sqrt(2.0 / dof),
              1 + 2.576 * std::sqrt(2.0 / dof));
}

void Timing(int frames, int repeats, double sigma) {
  const Scene scene = LoadScene("surround_aprilgrid", frames);
  const std::vector<CameraObservations> obs =
      ObserveScene(scene, MakeTrajectory(scene), sigma, 1801);
  std::vector<int> all(scene.cameras.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  double best = INFINITY, best_intr = 0, best_extr = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const CalibrationReport report = Run(scene, obs, all);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < best) {
      best = s;
      best_intr = report.times.intrinsics_s;
      best_extr = report.times.extrinsics_s;
    }
  }
  std::printf("\n== time: %zu cameras x %d frames from detections, intrinsics calibrated, 2 "
              "threads ==\nCalibrate %.2f s (intrinsics and poses %.2f s, extrinsics %.2f s), "
              "minimum of %d; target 20 s\n",
              all.size(), frames, best, best_intr, best_extr, repeats);
}

}  // namespace
}  // namespace rigcal

int main(int argc, char** argv) {
  int seeds = 5, frames = 40, time_frames = 200, repeats = 2;
  std::string only;
  double sigma = 0.15;
  for (int i = 1; i < argc; i += 2) {
    if (!std::strcmp(argv[i], "--given")) {
      rigcal::g_given = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_multicam: %s needs a value\n", argv[i]);
      return 2;
    }
    if (!std::strcmp(argv[i], "--set")) only = argv[i + 1];
    else if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--sigma")) sigma = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--time-frames")) time_frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "bench_multicam: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  const std::vector<std::string> sets =
      only.empty() ? std::vector<std::string>{"surround_aprilgrid", "line_mixed", "line_stereo_down"}
                   : std::vector<std::string>{only};
  for (const std::string& set : sets) {
    if (seeds > 0) rigcal::Accuracy(set, seeds, frames, sigma);
  }
  if (time_frames > 0) rigcal::Timing(time_frames, repeats, sigma);
  return 0;
}
