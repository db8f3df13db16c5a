// bench_gates: the trust gates' false-alarm rate on well-posed data. Renders a stereo scene
// (default test_images/stereo_aprilgrid/scene.yaml) N times with seeds 1..N (each seed
// draws its own trajectory, image noise and background), detects, calibrates through
// Calibrate() as `rigcal calibrate` does, and counts every gate that fires: intrinsics not
// `ok`, a model `inconsistent`, a refused calibration. Beside each model's chi2 the
// expected rate of its test (alpha) is printed, and the NEES of the written calibration
// against the truth (mean of e^T Cov^-1 e, 6 for an honest covariance).
//
//   build/bench_gates [--runs 200] [--frames 30] [--scene FILE] [--work DIR] [--threads N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "rigcal/calibration/calibrate.h"
#include "rigcal/detection/dataset_detection.h"
#include "rigcal/geometry/covariance_propagation.h"
#include "rigcal/io/camchain_yaml.h"
#include "rigcal/io/dataset.h"
#include "rigcal/io/target_yaml.h"
#include "rigcal/render/render_dataset.h"
#include "rigcal/render/scene.h"
#include "rigcal/report/results_writer.h"

namespace {

using namespace rigcal;
namespace fs = std::filesystem;

struct Args {
  int runs = 200;
  int frames = 30;
  int threads = 0;
  std::string scene = std::string(RIGCAL_TEST_IMAGES_DIR) + "/stereo_aprilgrid/scene.yaml";
  std::string work = std::string(RIGCAL_BINARY_DIR) + "/bench_gates_work";
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--runs") a.runs = std::atoi(v.c_str());
    else if (k == "--frames") a.frames = std::atoi(v.c_str());
    else if (k == "--threads") a.threads = std::atoi(v.c_str());
    else if (k == "--scene") a.scene = v;
    else if (k == "--work") a.work = v;
    else {
      std::fprintf(stderr, "bench_gates: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

// One-sided 95% upper bound of a rate with `k` events in `n` trials (Clopper-Pearson for
// k = 0: 1 - 0.05^(1/n); Wilson score otherwise).
double UpperBound95(int k, int n) {
  if (n == 0) return 1.0;
  if (k == 0) return 1.0 - std::pow(0.05, 1.0 / n);
  const double z = 1.645, p = static_cast<double>(k) / n;
  const double c = p + z * z / (2 * n), d = 1 + z * z / n;
  return (c + z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n))) / d;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  const Scene base = ReadSceneYaml(args.scene);
  const Rigid3 truth = *base.camchain.cameras.at(1).T_cn_cnm1;
  int intrinsics_flagged = 0, refused = 0, runs = 0;
  int inconsistent[3] = {0, 0, 0}, evaluated[3] = {0, 0, 0};
  double nees_sum = 0.0, chi2_ratio_max[3] = {0, 0, 0};
  int nees_n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int run = 0; run < args.runs; ++run) {
    Scene scene = base;
    scene.seed = static_cast<uint64_t>(run + 1);
    const std::string dir = args.work + "/run";
    RenderOptions ro;
    ro.num_threads = args.threads;
    ro.max_frames = args.frames;
    ro.overwrite = true;
    ro.png_compression = 1;
    try {
      RenderDataset(scene, ro, dir);
    } catch (const std::exception& e) {
      std::printf("seed %d: render failed (%s); skipped\n", run + 1, e.what());
      continue;
    }
    const Dataset dataset = DiscoverDataset(dir);
    CalibrationInput input;
    input.dataset = dir;
    input.targets = ReadTargetYaml(dir + "/target.yaml");
    DatasetDetectionOptions dopt;
    dopt.show_progress = false;
    dopt.num_threads = args.threads;
    DatasetDetection det = DetectDataset(dataset, input.targets, dopt);
    input.cameras = std::move(det.cameras);
    const CalibrationReport report = Calibrate(input, CalibrateOptions());
    ++runs;
    bool flagged = false;
    for (const CameraReport& c : report.cameras) {
      flagged |= c.intrinsics.status != IntrinsicsStatus::kOk;
    }
    intrinsics_flagged += flagged;
    refused += !report.Refusals().empty();
    const PairReport& p = report.pairs.at(0);
    std::string line;
    for (int m = 0; m < 3; ++m) {
      const ModelReport& mr = p.models[m];
      if (!mr.consistency.evaluated) continue;
      ++evaluated[m];
      inconsistent[m] += mr.status == ModelStatus::kInconsistent;
      const double ratio = mr.consistency.chi2 / mr.consistency.threshold;
      chi2_ratio_max[m] = std::max(chi2_ratio_max[m], ratio);
      char buf[64];
      std::snprintf(buf, sizeof(buf), " %s chi2/threshold %.2f", ExtrinsicModelName(mr.model), ratio);
      line += buf;
    }
    if (const ModelReport* rec = p.Recommended()) {
      const Rigid3 T = ToCnCnm1(rec->estimate);
      const Matrix6d cov = ToCnCnm1Covariance(rec->estimate);
      const Vector6d e = LogSE3(T * truth.Inverse());
      nees_sum += e.dot(cov.ldlt().solve(e));
      ++nees_n;
    }
    std::printf("seed %3d:%s%s%s\n", run + 1, line.c_str(), flagged ? "  INTRINSICS FLAGGED" : "",
                report.Refusals().empty() ? "" : "  REFUSED");
    std::fflush(stdout);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nbench_gates: %d well-posed runs of %s, %d frames each, %.0f s\n", runs,
              args.scene.c_str(), args.frames, seconds);
  std::printf("%-34s %8s %8s %14s\n", "gate", "fired", "rate", "95% upper");
  auto row = [&](const char* name, int k, int n) {
    std::printf("%-34s %4d/%-4d %7.2f%% %13.2f%%\n", name, k, n, n ? 100.0 * k / n : 0.0,
                100.0 * UpperBound95(k, n));
  };
  row("intrinsics not ok (either camera)", intrinsics_flagged, runs);
  const char* names[3] = {"Model A inconsistent", "Model B inconsistent", "Model C inconsistent"};
  for (int m = 0; m < 3; ++m) {
    if (evaluated[m] > 0) row(names[m], inconsistent[m], evaluated[m]);
  }
  row("calibration refused (exit 3)", refused, runs);
  std::printf("chi-square test level alpha = %g per model; largest chi2/threshold: A %.2f, C %.2f\n",
              CalibrateOptions().consistency_alpha, chi2_ratio_max[0], chi2_ratio_max[2]);
  if (nees_n > 0) {
    std::printf("NEES of the written calibration vs the truth: %.2f over %d runs (6 expected)\n",
                nees_sum / nees_n, nees_n);
  }
  return 0;
}
