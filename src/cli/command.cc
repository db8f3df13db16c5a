#include "rigcal/cli/command.h"

#include <iostream>

#include <CLI/CLI.hpp>

#include "rigcal/util/error.h"

namespace rigcal::cli {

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
