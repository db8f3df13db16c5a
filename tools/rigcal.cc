// rigcal command-line entry point: maps subcommand names to the Run*
// functions of the cli library, nothing else.
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "rigcal/cli/command.h"
#include "rigcal/cli/calibrate_command.h"
#include "rigcal/cli/commands.h"
#include "rigcal/cli/detect_command.h"
#include "rigcal/cli/render_command.h"
#include "rigcal/cli/simulate_command.h"
#include "rigcal/util/closest_name.h"
#include "rigcal/util/version.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  rigcal::cli::CommandFn fn;
};

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"inspect", "list a dataset's cameras, frames and target; report missing frames",
       rigcal::cli::RunInspect},
      {"board", "print a target.yaml's boards and their corner coordinates", rigcal::cli::RunBoard},
      {"calibrate", "calibrate a camera rig from a dataset folder (Models A, B, C compared)",
       rigcal::cli::RunCalibrate},
      {"detect", "detect AprilGrid / AprilTag / checkerboard corners in a dataset",
       rigcal::cli::RunDetect},
      {"render", "render a synthetic dataset with ground truth from a scene file",
       rigcal::cli::RunRender},
      {"simulate", "Monte Carlo of the paper's three models (its Fig. 4)",
       rigcal::cli::RunSimulate},
  };
  return commands;
}

void PrintUsage(std::ostream& out) {
  out << "rigcal: calibrate camera rigs (stereo and non-overlapping) from image folders\n\n"
         "Usage: rigcal <command> [options]     (rigcal <command> --help for details)\n\n"
         "Commands:\n";
  for (const auto& c : Commands()) {
    out << "  " << c.name << std::string(12 - std::strlen(c.name), ' ') << c.summary << "\n";
  }
  out << "\nExit status: 0 ok, 2 bad usage or unusable input, 3 extrinsics not determinable "
         "from the data, 1 internal error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres logs through glog; rigcal reports solver outcomes in its own
  // results, so keep glog's messages off the user's terminal.
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(argv[0]);
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << "rigcal " << rigcal::Version() << "\n";
    return 0;
  }
  for (const auto& c : Commands()) {
    if (name != c.name) continue;
    return rigcal::cli::RunGuarded(name, c.fn, argc - 1, argv + 1);
  }
  std::vector<std::string> names;
  for (const auto& c : Commands()) names.push_back(c.name);
  std::cerr << "rigcal: unknown command '" << name << "'" << rigcal::DidYouMean(name, names)
            << " (run 'rigcal --help' for the list)\n";
  return 2;
}
