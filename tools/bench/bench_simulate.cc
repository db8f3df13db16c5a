// Benchmark (not a test): the time of `rigcal simulate`'s default sweep (19 theta values x 1000
// trials x Models A, B, C on the paper's Section V setup), and of the same trials through
// OpenCV's hand-eye solvers (cv::calibrateHandEye's five methods for Model C,
// cv::calibrateRobotWorldHandEye's two for Model B; opencv_hand_eye.h), side by side.
//
// OpenCV's solvers are run on the first --opencv-trials trials of every theta (trial seeds
// depend only on (seed, theta index, trial), so these are exactly the sweep's first trials), with
// rigcal's ML on the same trials for the per-problem ratio; their full-sweep time is that
// per-problem time times the sweep's problems (printed as "extrapolated").
//
// Usage: bench_simulate [--trials N] [--threads N] [--seed S] [--axes random|perpendicular]
//                       [--opencv-trials N] [--init truth|closed-form]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "rigcal/simulation/monte_carlo.h"
#include "rigcal/simulation/opencv_hand_eye.h"

namespace {

using namespace rigcal;

struct Args {
  int trials = 1000;
  int threads = 2;
  uint64_t seed = 1;
  RotationAxes axes = RotationAxes::kRandom;
  SimulationInit init = SimulationInit::kTruth;
  int opencv_trials = 20;
};

[[noreturn]] void Usage() {
  std::fprintf(stderr,
               "usage: bench_simulate [--trials N] [--threads N] [--seed S] "
               "[--axes random|perpendicular] [--opencv-trials N] [--init truth|closed-form]\n");
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) Usage();
    const std::string v = argv[++i];
    if (k == "--trials") {
      a.trials = std::atoi(v.c_str());
    } else if (k == "--threads") {
      a.threads = std::atoi(v.c_str());
    } else if (k == "--seed") {
      a.seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (k == "--axes" && (v == "random" || v == "perpendicular")) {
      a.axes = v == "random" ? RotationAxes::kRandom : RotationAxes::kPerpendicular;
    } else if (k == "--init" && (v == "truth" || v == "closed-form")) {
      a.init = v == "truth" ? SimulationInit::kTruth : SimulationInit::kClosedForm;
    } else if (k == "--opencv-trials") {
      a.opencv_trials = std::atoi(v.c_str());
    } else {
      Usage();
    }
  }
  if (a.trials < 1 || a.threads < 1 || a.opencv_trials < 0) Usage();
  return a;
}

std::map<std::string, double> PerProblemMs(const SimulationResult& r) {
  std::map<std::string, double> out;
  const double problems = static_cast<double>(r.options.thetas.size()) * r.options.trials;
  for (const auto& [name, secs] : r.solve_seconds) out[name] = 1e3 * secs / problems;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  SimulationOptions o;
  o.trials = args.trials;
  o.threads = args.threads;
  o.seed = args.seed;
  o.scenario.axes = args.axes;
  o.init = args.init;
  std::printf(
      "bench_simulate: %zu theta x %d trials x 3 models, %d poses, %s axes, init %s, "
      "%d threads; OpenCV %s\n",
      o.thetas.size(), o.trials, o.scenario.count, RotationAxesName(o.scenario.axes),
      SimulationInitName(o.init), o.threads, OpenCvVersion().c_str());

  const SimulationResult sweep = RunSimulation(o);
  const double problems = static_cast<double>(o.thetas.size()) * o.trials;
  std::printf(
      "\nFull sweep: %.2f s wall on %d threads (%.2f ms of CPU per trial for all three "
      "models incl. data, CRB and Table I)\n",
      sweep.wall_seconds, sweep.threads_used, 1e3 * sweep.trial_seconds / problems);
  for (const auto& [name, ms] : PerProblemMs(sweep)) {
    std::printf("  %-14s %8.3f ms per solve\n", name.c_str(), ms);
  }
  std::printf("\nRMSE of |xi| (mm) / sqrt(CRB) (mm):\n%6s", "theta");
  for (MlModel m : o.models)
    std::printf("   %-19s", (std::string("Model ") + MlModelName(m)).c_str());
  std::printf("\n");
  for (size_t ti = 0; ti < o.thetas.size(); ++ti) {
    std::printf("%6.0f", o.thetas[ti] * 180.0 / M_PI);
    for (MlModel m : o.models) {
      const SimulationRow& r = sweep.Row(static_cast<int>(ti), m);
      std::printf("   %8.3f / %8.3f", 1e3 * r.rmse_xi_norm, 1e3 * r.sqrt_crb_xi_norm);
    }
    std::printf("\n");
  }
  if (args.opencv_trials == 0) return 0;

  SimulationOptions oc = o;
  oc.trials = std::min(args.opencv_trials, o.trials);
  oc.models = {MlModel::kB, MlModel::kC};
  const SimulationResult cv = RunSimulation(oc, OpenCvHandEyePeers());
  const auto ms = PerProblemMs(cv);
  std::printf(
      "\nSame trials through OpenCV (first %d trials of each theta, %d threads, %.1f s "
      "wall):\n",
      oc.trials, cv.threads_used, cv.wall_seconds);
  std::printf("%-18s %12s %10s %22s\n", "method", "ms/problem", "x rigcal",
              "extrapolated sweep (s)");
  const auto row = [&](const std::string& name, const std::string& ref) {
    const double m = ms.at(name);
    std::printf("%-18s %12.3f %10.1f %22.1f\n", name.c_str(), m, m / ms.at(ref),
                m * problems / 1e3 / cv.threads_used);
  };
  row("rigcal_ml B", "rigcal_ml B");
  row("opencv_shah", "rigcal_ml B");
  row("opencv_li", "rigcal_ml B");
  row("rigcal_ml C", "rigcal_ml C");
  for (const char* n :
       {"opencv_tsai", "opencv_park", "opencv_horaud", "opencv_andreff", "opencv_daniilidis"}) {
    row(n, "rigcal_ml C");
  }
  double cv_total = 0.0;
  for (const auto& [name, m] : ms) {
    if (name.rfind("opencv_", 0) == 0) cv_total += m;
  }
  const double cv_sweep = cv_total * problems / 1e3 / cv.threads_used;
  std::printf(
      "\nAll 7 OpenCV methods over the full sweep (extrapolated): %.0f s on %d threads, "
      "%.0fx rigcal's whole sweep (%.2f s, all 3 models incl. CRB and Table I)\n",
      cv_sweep, cv.threads_used, cv_sweep / sweep.wall_seconds, sweep.wall_seconds);
  std::printf(
      "\nRMSE of |xi| (mm) on these %d trials: rigcal ML vs OpenCV\n%6s %9s %9s %9s | %9s "
      "%9s %9s %9s %9s %9s\n",
      oc.trials, "theta", "ML B", "Shah", "Li", "ML C", "Tsai", "Park", "Horaud", "Andreff",
      "Daniil.");
  for (size_t ti = 0; ti < oc.thetas.size(); ++ti) {
    const int i = static_cast<int>(ti);
    std::printf("%6.0f %9.3f %9.3f %9.3f | %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f\n",
                oc.thetas[ti] * 180.0 / M_PI, 1e3 * cv.Row(i, MlModel::kB).rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kB, "opencv_shah").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kB, "opencv_li").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC).rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC, "opencv_tsai").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC, "opencv_park").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC, "opencv_horaud").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC, "opencv_andreff").rmse_xi_norm,
                1e3 * cv.Row(i, MlModel::kC, "opencv_daniilidis").rmse_xi_norm);
  }
  return 0;
}
