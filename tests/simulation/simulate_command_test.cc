// `rigcal simulate`: config parsing (strict), flags, outputs.
#include "rigcal/cli/simulate_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rigcal/cli/command.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "testing/test_util.h"

namespace rigcal::cli {
namespace {

int RunCommand(std::vector<std::string> args) {
  args.insert(args.begin(), "simulate");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return RunGuarded("simulate", RunSimulate, static_cast<int>(argv.size()), argv.data());
}

std::string WriteConfig(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/sim.yaml";
  rigcal::testing::WriteTextFile(path, text);
  return path;
}

void ExpectInputError(const std::string& path, const std::string& key) {
  try {
    ReadSimulateConfig(path);
    FAIL() << "no error for key " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos);
  }
}

TEST(SimulateConfig, ReadsEveryKey) {
  const std::string dir = rigcal::testing::MakeTempDir("simulate_config_keys");
  const std::string path = WriteConfig(dir,
                                       "trials: 7\nposes: 12\nthetas_deg: [10, 90]\n"
                                       "axes: perpendicular\nt_norm_m: 5\nxi_norm_m: 0.3\n"
                                       "eta_norm_m: 2\nsigma_rot_rad: 0.002\nsigma_trans_m: 0.005\n"
                                       "models: [C, A]\ninit: closed-form\nseed: 42\nthreads: 3\n"
                                       "max_iterations: 20\nopencv: true\n");
  const SimulateConfig c = ReadSimulateConfig(path);
  const SimulationOptions& o = c.options;
  EXPECT_EQ(o.trials, 7);
  EXPECT_EQ(o.scenario.count, 12);
  ASSERT_EQ(o.thetas.size(), 2u);
  EXPECT_NEAR(o.thetas[1], M_PI / 2, 1e-15);
  EXPECT_EQ(o.scenario.axes, RotationAxes::kPerpendicular);
  EXPECT_EQ(o.scenario.t_norm, 5.0);
  EXPECT_EQ(o.scenario.xi_norm, 0.3);
  EXPECT_EQ(o.scenario.eta_norm, 2.0);
  EXPECT_EQ(o.scenario.sigma_rot, 0.002);
  EXPECT_EQ(o.scenario.sigma_trans, 0.005);
  EXPECT_EQ(o.models, (std::vector<MlModel>{MlModel::kC, MlModel::kA}));
  EXPECT_EQ(o.init, SimulationInit::kClosedForm);
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.threads, 3);
  EXPECT_EQ(o.solver.max_iterations, 20);
  EXPECT_TRUE(c.opencv);
  // The written config reads back to the same options.
  const std::string again = WriteConfig(dir, SimulateConfigYaml(c));
  const SimulateConfig d = ReadSimulateConfig(again);
  EXPECT_EQ(SimulateConfigYaml(d), SimulateConfigYaml(c));
}

TEST(SimulateConfig, ErrorsNameFileAndKey) {
  const std::string dir = rigcal::testing::MakeTempDir("simulate_config_errors");
  ExpectInputError(WriteConfig(dir, "trials: 10\nsigma_t: 0.01\n"), "sigma_t");
  ExpectInputError(WriteConfig(dir, "trials: ten\n"), "trials");
  ExpectInputError(WriteConfig(dir, "trials: 0\n"), "trials");
  ExpectInputError(WriteConfig(dir, "thetas_deg: [10, 200]\n"), "thetas_deg");
  ExpectInputError(WriteConfig(dir, "thetas_deg: 10\n"), "thetas_deg");
  ExpectInputError(WriteConfig(dir, "axes: diagonal\n"), "axes");
  ExpectInputError(WriteConfig(dir, "models: [A, D]\n"), "models");
  ExpectInputError(WriteConfig(dir, "models: [A, A]\n"), "models");
  ExpectInputError(WriteConfig(dir, "sigma_rot_rad: -1\n"), "sigma_rot_rad");
  ExpectInputError(WriteConfig(dir, "init: zero\n"), "init");
  ExpectInputError(WriteConfig(dir, "opencv: maybe\n"), "opencv");
  ExpectInputError(WriteConfig(dir, "trials: 3\ntrials: 4\n"), "trials");
  ExpectInputError(WriteConfig(dir, "- 1\n- 2\n"), "(top level)");
  ExpectInputError(WriteConfig(dir, "trials: [1\n"), "");
}

TEST(SimulateCommand, WritesCsvPlotAndConfigDeterministically) {
  const std::string dir = rigcal::testing::MakeTempDir("simulate_command");
  const std::string config = WriteConfig(dir, "poses: 20\nmodels: [A, B, C]\n");
  ASSERT_EQ(RunCommand({"--config", config, "--out", dir + "/one", "--trials", "6", "--thetas",
                        "10,90,180", "--threads", "1", "--seed", "5"}),
            0);
  ASSERT_EQ(RunCommand({"--config", config, "--out", dir + "/two", "--trials", "6", "--thetas",
                        "10,90,180", "--threads", "2", "--seed", "5"}),
            0);
  const std::string csv = ReadFileToString(dir + "/one/simulation.csv");
  EXPECT_EQ(csv, ReadFileToString(dir + "/two/simulation.csv"));
  EXPECT_EQ(csv.rfind("theta_deg,theta_rad,model,method,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 3);
  const std::string png = ReadFileToString(dir + "/one/simulation.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.compare(1, 3, "PNG"), 0);
  const SimulateConfig written = ReadSimulateConfig(dir + "/one/simulation_config.yaml");
  EXPECT_EQ(written.options.trials, 6);
  EXPECT_EQ(written.options.scenario.count, 20);
  EXPECT_EQ(written.options.seed, 5u);
}

TEST(SimulateCommand, OpenCvPeersGetRows) {
  const std::string dir = rigcal::testing::MakeTempDir("simulate_opencv");
  ASSERT_EQ(RunCommand({"--out", dir, "--trials", "2", "--thetas", "40", "--opencv", "--threads",
                        "2", "--axes", "perpendicular", "--init", "closed-form"}),
            0);
  const std::string csv = ReadFileToString(dir + "/simulation.csv");
  for (const char* m : {"opencv_tsai", "opencv_park", "opencv_horaud", "opencv_andreff",
                        "opencv_daniilidis", "opencv_shah", "opencv_li"}) {
    EXPECT_NE(csv.find(m), std::string::npos) << m;
  }
}

TEST(SimulateCommand, BadUsageExits2AndWritesNothing) {
  const std::string dir = rigcal::testing::MakeTempDir("simulate_bad");
  EXPECT_EQ(RunCommand({"--out", dir + "/x", "--trials", "0"}), 2);
  EXPECT_EQ(RunCommand({"--out", dir + "/x", "--thetas", "10,190"}), 2);
  EXPECT_EQ(RunCommand({"--out", dir + "/x", "--axes", "sideways"}), 2);
  EXPECT_EQ(RunCommand({"--trials", "3"}), 2);  // --out is required
  const std::string config = WriteConfig(dir, "trails: 3\n");
  EXPECT_EQ(RunCommand({"--config", config, "--out", dir + "/x"}), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x/simulation.csv"));
}

}  // namespace
}  // namespace rigcal::cli
