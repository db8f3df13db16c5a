#include "rigcal/cli/simulate_command.h"

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rigcal/cli/command.h"
#include "rigcal/io/yaml_reader.h"
#include "rigcal/report/plots.h"
#include "rigcal/simulation/opencv_hand_eye.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {
namespace {

constexpr double kDeg = M_PI / 180.0;

const std::vector<std::string>& ConfigKeys() {
  static const std::vector<std::string> keys = {
      "trials",    "poses",      "thetas_deg",    "axes",           "t_norm_m",
      "xi_norm_m", "eta_norm_m", "sigma_rot_rad", "sigma_trans_m",  "models",
      "init",      "seed",       "threads",       "max_iterations", "opencv"};
  return keys;
}

using yaml::LineOf;

double Number(const std::string& file, const std::string& key, const YAML::Node& node) {
  return yaml::ReadDouble(node, file, key, "a finite number");
}

long long Integer(const std::string& file, const std::string& key, const YAML::Node& node) {
  return yaml::ReadInt64(node, file, key, "an integer");
}

std::string Text(const std::string& file, const std::string& key, const YAML::Node& node) {
  return yaml::ReadString(node, file, key, "a text value");
}

RotationAxes ParseAxes(const std::string& file, const std::string& key, const std::string& v) {
  if (v == "random") return RotationAxes::kRandom;
  if (v == "perpendicular") return RotationAxes::kPerpendicular;
  throw InputError(file, key, "is '" + v + "'; expected 'random' or 'perpendicular'");
}

SimulationInit ParseInit(const std::string& file, const std::string& key, const std::string& v) {
  if (v == "truth") return SimulationInit::kTruth;
  if (v == "closed-form") return SimulationInit::kClosedForm;
  throw InputError(file, key, "is '" + v + "'; expected 'truth' or 'closed-form'");
}

MlModel ParseModel(const std::string& file, const std::string& key, const std::string& v) {
  if (v == "A") return MlModel::kA;
  if (v == "B") return MlModel::kB;
  if (v == "C") return MlModel::kC;
  throw InputError(file, key, "is '" + v + "'; expected A, B or C");
}

std::vector<double> ThetasFromDegrees(const std::string& file, const std::string& key,
                                      const std::vector<double>& deg) {
  if (deg.empty()) throw InputError(file, key, "expected at least one value");
  std::vector<double> out;
  for (double d : deg) {
    if (!(d >= 0.0 && d <= 180.0)) {
      throw InputError(file, key, std::to_string(d) + " is outside [0, 180] degrees");
    }
    out.push_back(d * kDeg);
  }
  return out;
}

// Range checks shared by the config file and the flags; `file` empty for flags.
void Validate(const std::string& file, const SimulateConfig& c) {
  const SimulationOptions& o = c.options;
  const auto need = [&](bool ok, const std::string& key, const std::string& problem) {
    if (!ok) throw InputError(file, key, problem);
  };
  need(o.trials >= 1, file.empty() ? "--trials" : "trials", "must be >= 1");
  need(o.scenario.count >= 3, "poses", "must be >= 3");
  need(o.threads >= 0, file.empty() ? "--threads" : "threads", "must be >= 0");
  need(o.scenario.t_norm >= 0.0, "t_norm_m", "must be >= 0");
  need(o.scenario.xi_norm > 0.0, "xi_norm_m", "must be > 0");
  need(o.scenario.eta_norm >= 0.0, "eta_norm_m", "must be >= 0");
  need(o.scenario.sigma_rot > 0.0, "sigma_rot_rad", "must be > 0");
  need(o.scenario.sigma_trans > 0.0, "sigma_trans_m", "must be > 0");
  need(o.solver.max_iterations >= 1, "max_iterations", "must be >= 1");
  need(!o.models.empty(), "models", "expected at least one of A, B, C");
}

std::string Mm(double metres) {
  char buf[32];
  if (!std::isfinite(metres)) return std::isnan(metres) ? "nan" : "inf";
  std::snprintf(buf, sizeof(buf), "%.3f", 1e3 * metres);
  return buf;
}

void PrintSummary(const SimulationResult& r, std::ostream& out) {
  const SimulationOptions& o = r.options;
  char buf[256];
  for (MlModel m : o.models) {
    out << "\nModel " << MlModelName(m)
        << ": RMSE of |xi| (mm), rigcal ML vs sqrt(CRB) and Table I\n";
    std::snprintf(buf, sizeof(buf), "%7s %10s %10s %8s %10s %10s %7s %7s\n", "theta", "RMSE",
                  "sqrt(CRB)", "ratio", "Table I", "(1/S sum)", "failed", "weak");
    out << buf;
    for (const SimulationRow& row : r.rows) {
      if (row.model != m || row.is_peer) continue;
      std::snprintf(buf, sizeof(buf), "%6.1f° %10s %10s %8.3f %10s %10s %6.1f%% %6.1f%%\n",
                    row.theta / kDeg, Mm(row.rmse_xi_norm).c_str(),
                    Mm(row.sqrt_crb_xi_norm).c_str(), row.rmse_xi_norm / row.sqrt_crb_xi_norm,
                    Mm(row.table1_mean_sigma_xi_norm).c_str(), Mm(row.table1_sigma_xi_norm).c_str(),
                    100.0 * row.failed / row.trials, 100.0 * row.weak / row.trials);
      out << buf;
    }
  }
  std::snprintf(buf, sizeof(buf),
                "\n%zu theta x %d trials x %zu models in %.2f s on %d threads (%s axes, init "
                "%s)\n",
                o.thetas.size(), o.trials, o.models.size(), r.wall_seconds, r.threads_used,
                RotationAxesName(o.scenario.axes), SimulationInitName(o.init));
  out << buf;
  for (const auto& [name, secs] : r.solve_seconds) {
    std::snprintf(buf, sizeof(buf), "  %-18s %9.3f ms per problem\n", name.c_str(),
                  1e3 * secs / (o.thetas.size() * o.trials));
    out << buf;
  }
}

}  // namespace

SimulateConfig ReadSimulateConfig(const std::string& path, const SimulateConfig& base) {
  const YAML::Node root = yaml::LoadYamlFile(path, /*allow_empty=*/true);
  SimulateConfig c = base;
  if (root.IsNull()) return c;
  const std::string expected = "a mapping of keys";
  if (!root.IsMap()) yaml::ReadMapping(root, path, "(top level)", expected);  // throws
  for (const yaml::MapEntry& entry : yaml::ReadMapping(root, path, "", expected)) {
    const std::string& key = entry.key;
    const YAML::Node& v = entry.value;
    const auto& keys = ConfigKeys();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw InputError(path, key,
                       "unknown key" + LineOf(entry.key_node) + "; accepted keys: " +
                           yaml::JoinKeys(keys));
    }
    SimulationOptions& o = c.options;
    if (key == "trials") {
      o.trials = static_cast<int>(Integer(path, key, v));
    } else if (key == "poses") {
      o.scenario.count = static_cast<int>(Integer(path, key, v));
    } else if (key == "thetas_deg") {
      if (!v.IsSequence()) throw InputError(path, key, "expected a list of degrees" + LineOf(v));
      std::vector<double> deg;
      for (const auto& x : v) deg.push_back(Number(path, key, x));
      o.thetas = ThetasFromDegrees(path, key, deg);
    } else if (key == "axes") {
      o.scenario.axes = ParseAxes(path, key, Text(path, key, v));
    } else if (key == "t_norm_m") {
      o.scenario.t_norm = Number(path, key, v);
    } else if (key == "xi_norm_m") {
      o.scenario.xi_norm = Number(path, key, v);
    } else if (key == "eta_norm_m") {
      o.scenario.eta_norm = Number(path, key, v);
    } else if (key == "sigma_rot_rad") {
      o.scenario.sigma_rot = Number(path, key, v);
    } else if (key == "sigma_trans_m") {
      o.scenario.sigma_trans = Number(path, key, v);
    } else if (key == "models") {
      if (!v.IsSequence()) throw InputError(path, key, "expected a list such as [A, B, C]");
      o.models.clear();
      for (const auto& x : v) {
        const MlModel m = ParseModel(path, key, Text(path, key, x));
        if (std::find(o.models.begin(), o.models.end(), m) != o.models.end()) {
          throw InputError(path, key, std::string("model ") + MlModelName(m) + " given twice");
        }
        o.models.push_back(m);
      }
    } else if (key == "init") {
      o.init = ParseInit(path, key, Text(path, key, v));
    } else if (key == "seed") {
      const long long s = Integer(path, key, v);
      if (s < 0) throw InputError(path, key, "must be >= 0");
      o.seed = static_cast<uint64_t>(s);
    } else if (key == "threads") {
      o.threads = static_cast<int>(Integer(path, key, v));
    } else if (key == "max_iterations") {
      o.solver.max_iterations = static_cast<int>(Integer(path, key, v));
    } else if (key == "opencv") {
      c.opencv = yaml::ReadBool(v, path, key);
    }
  }
  Validate(path, c);
  return c;
}

std::string SimulateConfigYaml(const SimulateConfig& c) {
  const SimulationOptions& o = c.options;
  std::ostringstream s;
  s.precision(17);
  s << "# rigcal simulate: resolved parameters (a valid --config file)\n";
  s << "trials: " << o.trials << "\n";
  s << "poses: " << o.scenario.count << "\n";
  s << "thetas_deg: [";
  for (size_t i = 0; i < o.thetas.size(); ++i) s << (i ? ", " : "") << o.thetas[i] / kDeg;
  s << "]\n";
  s << "axes: " << RotationAxesName(o.scenario.axes) << "\n";
  s << "t_norm_m: " << o.scenario.t_norm << "\n";
  s << "xi_norm_m: " << o.scenario.xi_norm << "\n";
  s << "eta_norm_m: " << o.scenario.eta_norm << "\n";
  s << "sigma_rot_rad: " << o.scenario.sigma_rot << "\n";
  s << "sigma_trans_m: " << o.scenario.sigma_trans << "\n";
  s << "models: [";
  for (size_t i = 0; i < o.models.size(); ++i) s << (i ? ", " : "") << MlModelName(o.models[i]);
  s << "]\n";
  s << "init: " << SimulationInitName(o.init) << "\n";
  s << "seed: " << o.seed << "\n";
  s << "threads: " << o.threads << "\n";
  s << "max_iterations: " << o.solver.max_iterations << "\n";
  s << "opencv: " << (c.opencv ? "true" : "false") << "\n";
  return s.str();
}

std::string SimulationPlotPng(const SimulationResult& result) {
  std::vector<LineSeries> series;
  int colour = 0;
  for (MlModel m : result.options.models) {
    LineSeries rmse, crb, table1;
    const std::string name = MlModelName(m);
    rmse.name = name + " RMSE (ML)";
    crb.name = name + " sqrt(CRB)";
    table1.name = name + " Table I";  // the mean reading (monte_carlo.h)
    for (const SimulationRow& row : result.rows) {
      if (row.model != m || row.is_peer) continue;
      const double deg = row.theta / kDeg;
      rmse.x.push_back(deg);
      rmse.y.push_back(1e3 * row.rmse_xi_norm);
      crb.x.push_back(deg);
      crb.y.push_back(1e3 * row.sqrt_crb_xi_norm);
      table1.x.push_back(deg);
      table1.y.push_back(1e3 * row.table1_mean_sigma_xi_norm);
    }
    rmse.colour = crb.colour = table1.colour = colour++;
    rmse.line_style = 1;
    crb.line_style = 3;
    crb.markers = false;
    table1.line_style = 2;
    table1.markers = false;
    series.push_back(rmse);
    series.push_back(crb);
    series.push_back(table1);
  }
  LinePanel full;
  full.series = series;
  full.title = "full range";
  full.x_label = "rotation magnitude theta (deg)";
  full.y_label = "RMSE of |xi| (mm)";
  full.log_y = true;
  full.x_min = 0.0;
  full.x_max = 180.0;
  LinePanel close = full;
  close.title = "close-up 40-140 deg";
  close.log_y = false;
  close.x_min = 40.0;
  close.x_max = 140.0;
  close.legend = false;  // one legend for both panels (the first's)
  // The close-up's y range: the measured RMSE inside 40-140 deg (the predictions may leave it).
  double hi = 0.0;
  for (const auto& s : series) {
    if (s.name.find("RMSE") == std::string::npos) continue;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (s.x[i] >= 40.0 && s.x[i] <= 140.0 && std::isfinite(s.y[i])) hi = std::max(hi, s.y[i]);
    }
  }
  if (hi > 0.0) {
    close.y_min = 0.0;
    close.y_max = 1.3 * hi;
  }
  PlotStyle style;
  style.width_px = 1200;
  style.height_px = 520;
  style.title = std::string("Monte Carlo of Models A, B, C (") +
                RotationAxesName(result.options.scenario.axes) + " rotation axes, " +
                std::to_string(result.options.trials) + " trials per theta)";
  return LinePlotPng({full, close}, style);
}

int RunSimulate(int argc, char** argv) {
  CLI::App app(
      "Monte Carlo of the paper's three models (its Section V and Fig. 4): RMSE of |xi| and of\n"
      "the full extrinsics vs the rotation magnitude theta, beside the Cramer-Rao bound and the\n"
      "paper's Table I. Config keys and outputs: include/rigcal/cli/simulate_command.h.",
      "rigcal simulate");
  std::string config_path, out_dir, axes, init;
  int trials = -1, threads = -1;
  uint64_t seed = 0;
  std::vector<double> thetas_deg;
  bool opencv = false;
  app.add_option("--config", config_path, "YAML file overriding the paper's setup")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder (created if missing)")->required();
  auto* trials_opt = app.add_option("--trials", trials, "trials per theta (default 1000)");
  auto* thetas_opt =
      app.add_option("--thetas", thetas_deg, "rotation magnitudes, degrees")->delimiter(',');
  auto* axes_opt = app.add_option("--axes", axes, "rotation axes: random or perpendicular (to xi)")
                       ->check(CLI::IsMember({"random", "perpendicular"}));
  auto* threads_opt = app.add_option("--threads", threads, "worker threads (0: all cores)");
  auto* seed_opt = app.add_option("--seed", seed, "random seed");
  auto* init_opt = app.add_option("--init", init, "solver start: truth (paper) or closed-form")
                       ->check(CLI::IsMember({"truth", "closed-form"}));
  app.add_flag("--opencv", opencv, "also run OpenCV's hand-eye solvers on the same trials");
  ParseArgs(app, argc, argv);

  SimulateConfig config;
  if (!config_path.empty()) config = ReadSimulateConfig(config_path, config);
  SimulationOptions& o = config.options;
  if (trials_opt->count() > 0) o.trials = trials;
  if (threads_opt->count() > 0) o.threads = threads;
  if (seed_opt->count() > 0) o.seed = seed;
  if (thetas_opt->count() > 0) o.thetas = ThetasFromDegrees("", "--thetas", thetas_deg);
  if (axes_opt->count() > 0) o.scenario.axes = ParseAxes("", "--axes", axes);
  if (init_opt->count() > 0) o.init = ParseInit("", "--init", init);
  if (opencv) config.opencv = true;
  Validate("", config);

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec || !std::filesystem::is_directory(out_dir)) {
    throw InputError(out_dir, "", "cannot create the output folder");
  }
  const std::vector<PeerSolver> peers =
      config.opencv ? OpenCvHandEyePeers() : std::vector<PeerSolver>();
  const SimulationResult result = RunSimulation(o, peers);
  const std::filesystem::path dir(out_dir);
  WriteFileAtomically((dir / "simulation.csv").string(), SimulationCsv(result));
  WriteFileAtomically((dir / "simulation.png").string(), SimulationPlotPng(result));
  WriteFileAtomically((dir / "simulation_config.yaml").string(), SimulateConfigYaml(config));
  PrintSummary(result, std::cout);
  std::cout << "rigcal simulate: wrote simulation.csv, simulation.png, simulation_config.yaml -> "
            << out_dir << "\n";
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace rigcal::cli
