// `rigcal simulate`: the paper's Monte Carlo (Fig. 4) with the Cramer-Rao bounds and Table I
// predictions beside the measured errors (engine: rigcal/simulation/monte_carlo.h).
//
//   rigcal simulate [--config FILE] --out DIR [--trials N] [--thetas DEG,DEG,...]
//                   [--axes random|perpendicular] [--threads N] [--seed S]
//                   [--init truth|closed-form] [--opencv]
//
// Every parameter of the paper's setup can be set in the config file (YAML, every key
// optional, unknown keys are errors; flags override the file):
//   trials: 1000            # trials per theta
//   poses: 100              # poses (Models A, B) / motions (Model C) per trajectory
//   thetas_deg: [5, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 160,
//                170, 180]   # rotation magnitudes swept, degrees, in [0, 180]
//   axes: random            # or perpendicular (rotation axes perpendicular to xi)
//   t_norm_m: 10.0          # |t_a|, m
//   xi_norm_m: 1.0          # |xi|, m
//   eta_norm_m: 1.0         # |eta|, m (Model B)
//   sigma_rot_rad: 0.001    # rotation noise per axis, rad
//   sigma_trans_m: 0.01     # translation noise per axis, m
//   models: [A, B, C]
//   init: truth             # or closed-form
//   seed: 1
//   threads: 0              # 0: all cores
//   max_iterations: 50      # per solve
//   opencv: false           # also run OpenCV's hand-eye solvers on the same trials
// Writes atomically into DIR (created if missing): simulation.csv (SimulationCsv),
// simulation.png (RMSE of |xi| vs theta, full range on a log axis and the 40-140 degree
// close-up, with sqrt(CRB) and Table I beside the measured curves) and
// simulation_config.yaml (the resolved parameters, a valid --config file).
#pragma once

#include <string>

#include "rigcal/simulation/monte_carlo.h"

namespace rigcal::cli {

int RunSimulate(int argc, char** argv);

struct SimulateConfig {
  SimulationOptions options;
  bool opencv = false;
};

// Reads a config file (keys above) over `base`. Throws InputError naming the file and the key
// for an unknown key, a value of the wrong type or out of range, or unreadable YAML.
SimulateConfig ReadSimulateConfig(const std::string& path, const SimulateConfig& base = {});

// The config as YAML (the keys above), readable by ReadSimulateConfig.
std::string SimulateConfigYaml(const SimulateConfig& config);

// The PNG of simulation.png.
std::string SimulationPlotPng(const SimulationResult& result);

}  // namespace rigcal::cli
