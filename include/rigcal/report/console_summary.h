// The console summary of `rigcal calibrate`: per camera the intrinsics and
// reprojection RMS; per pair and model a row with translation (mm), rotation
// (deg), their sigmas, |xi| with the estimator's and Table I's sigma, chi2
// per dof, the number of measurements and the status; then the
// recommendation and any notes. Degrees and millimetres: this is for people.
// A status that is not ok comes with its reason; with `color` (a terminal),
// failed gates are red and weak ones yellow (ANSI escapes). When no
// calibration may be written, the summary ends with why (Refusals).
#pragma once

#include <string>

#include "rigcal/calibration/calibration_report.h"

namespace rigcal {

// `include_warnings`: end with the report's warnings (rigcal calibrate prints them to
// stderr instead, as every command does).
std::string ConsoleSummary(const CalibrationReport& report, bool color = false,
                           bool include_warnings = true);

}  // namespace rigcal
