// Helpers of the robustness tests: run a subcommand as the binary runs it,
// make damaged copies of the shipped datasets in the build tree (never in
// test_images/), and compare output folders.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcal/cli/command.h"

namespace rigcal::testing {

struct Outcome {
  int status = -1;
  std::string out, err;
  // The one "rigcal <cmd>: error: ..." line of stderr, or "" (also "" when
  // there are several: a command reports exactly one error line).
  std::string ErrorLine() const;
};

// RunGuarded(name, fn, {name, args...}) with stdout and stderr captured.
Outcome RunCommand(const std::string& name, const cli::CommandFn& fn,
                   std::vector<std::string> args);
// `rigcal calibrate args...`.
Outcome RunCalibrate(std::vector<std::string> args);

// test_images/<set>.
std::string TestImages(const std::string& set);
// A fresh copy of test_images/<set>'s camera folders and target.yaml in
// MakeTempDir(name)/data; returns that folder.
std::string CopyDataset(const std::string& set, const std::string& name);

// Every regular file of `dir` (not recursive): name -> content. Empty when
// `dir` does not exist.
std::map<std::string, std::string> Snapshot(const std::string& dir);
// True when `dir` does not exist or is an empty folder.
bool AbsentOrEmpty(const std::string& dir);

nlohmann::json ReadJson(const std::string& path);

}  // namespace rigcal::testing
