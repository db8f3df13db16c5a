#include "rigcal/cli/command.h"

#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"

namespace rigcal::cli {
namespace {

// The command-line flag of every option the library names in its messages
// (rigcal/util/option_names.h): flag names live here and nowhere else.
std::map<std::string, std::string> FlagNames() {
  return {
      {"BoardOdometryOptions::max_frames", "--model-c-max-frames"},
      {"CalibrateOptions::board_copies", "--board-copies"},
      {"CalibrateOptions::camera_models", "--models"},
      {"CalibrateOptions::intrinsics", "--intrinsics"},
      {"CalibrateOptions::model", "--model"},
      {"CalibrateOptions::odometry", "--odometry"},
      {"CalibrationInput (observations only)", "--observations"},
      {"DatasetDetectionOptions::num_threads", "--threads"},
      {"DetectorOptions::max_image_pixels", "--max-image-pixels"},
      {"RenderDataset::out_dir", "--out"},
      {"RenderDataset::overwrite", "--force"},
      {"RenderOptions::max_frames", "--frames"},
      {"RenderOptions::num_threads", "--threads"},
      {"WriteFilesAtomically::dir", "--out"},
  };
}

}  // namespace

void ParseArgs(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    throw;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    throw;
  }
}

int RunGuarded(const std::string& command_name, const CommandFn& fn, int argc, char** argv) {
  const std::string prefix = "rigcal " + command_name + ": ";
  SetOptionNames(FlagNames());
  try {
    return fn(argc, argv);
  } catch (const CLI::Success&) {
    return static_cast<int>(ExitCode::kOk);
  } catch (const CLI::Error& e) {
    std::cerr << prefix << "error: " << e.what() << " (run 'rigcal " << command_name
              << " --help')\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const InputError& e) {
    std::cerr << prefix << "error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kInternalError);
  }
}

}  // namespace rigcal::cli
