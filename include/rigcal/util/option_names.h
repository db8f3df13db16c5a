// How messages name an option. Library code refers to an option by a key, the
// option's struct and member ("CalibrateOptions::intrinsics"), and never by a
// command-line flag. A front end maps the keys it exposes to its own spelling
// once, before any work starts (the rigcal CLI: "--intrinsics"), so that
// errors and diagnoses name what its user typed. A key without a mapping is
// written as the key itself, which is what a program calling the library sees.
#pragma once

#include <map>
#include <string>

namespace rigcal {

// The caller's name for the option `key`, or `key`.
std::string OptionName(const std::string& key);

// Replaces the key -> name mapping. Not thread-safe: call it before starting work.
void SetOptionNames(std::map<std::string, std::string> names);

}  // namespace rigcal
