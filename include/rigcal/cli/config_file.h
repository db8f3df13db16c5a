// `--config FILE`: a command's options from a YAML mapping whose keys are its
// flags without the dashes (`motion-pairs: large-rotation`, `threads: 2`,
// `models: [pinhole-radtan, pinhole-equi]`; the positional DATASET is
// `dataset`). A flag given on the command line wins over the file. Unknown
// keys, nested mappings and empty values are InputErrors naming the file, the
// key (with its line) and the closest valid key. Relative paths in the file
// are read as given, i.e. relative to the working directory, as on the
// command line.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rigcal/calibration/calibration_report.h"
#include "rigcal/util/error.h"

namespace rigcal::cli {

// What a config file set, for error messages about its values.
struct ConfigKeys {
  std::string file;            // the --config file, empty when none was given
  std::set<std::string> keys;  // the keys it set, e.g. "motion-pairs"
};

// Adds --config to `app`; `*read` is filled while the app parses (and must outlive it).
void AddConfigOption(CLI::App& app, ConfigKeys* read);

// The YAML text of `options` (after a comment `header`), which --config reads back to the
// same values.
std::string ConfigYaml(const std::vector<RunProvenance::Option>& options,
                       const std::string& header);

// Call inside a catch of `e`: when `e` names a flag ("--motion-pairs") whose value came
// from the config file, not from the command line `argv`, throws it again as an error of
// that file and key; otherwise rethrows `e` unchanged.
[[noreturn]] void RethrowNamingConfigFile(const InputError& e, const ConfigKeys& read, int argc,
                                          char** argv);

}  // namespace rigcal::cli
