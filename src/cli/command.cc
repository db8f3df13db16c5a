#include "rigcal/cli/command.h"

#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "rigcal/util/closest_name.h"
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

std::vector<std::string> LongFlags(const CLI::App& app) {
  std::vector<std::string> flags;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) flags.push_back("--" + name);
  }
  return flags;
}

void AddTagBorderOption(CLI::App& app, int* bits) {
  app.add_option("--tag-border", *bits,
                 "AprilGrid tag border in bits: 0 = from target.yaml (tagBorderBits, default 2 = "
                 "Kalibr), 1 = stock AprilTag, 2 = Kalibr");
}

void CheckTagBorder(int bits) {
  if (bits < 0 || bits > 2) {
    throw InputError("", "--tag-border", "is " + std::to_string(bits) + "; must be 0, 1 or 2");
  }
}

void ParseArgs(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    // An unknown flag: name it, and the flag it is most likely a typo of.
    for (const std::string& arg : app.remaining()) {
      if (arg.rfind("--", 0) != 0) continue;
      const std::string flag = arg.substr(0, arg.find('='));
      throw InputError("", flag,
                       "is not an option of '" + app.get_name() + "'" +
                           DidYouMean(flag, LongFlags(app)) + " (run '" + app.get_name() +
                           " --help' for the list)");
    }
    throw;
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
