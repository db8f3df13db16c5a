// report.html: a self-contained page (plots embedded as base64 PNG data
// URIs, no external files) with, per camera, the intrinsics, the
// reprojection residual scatter and the corner-coverage heat map, and per
// pair the three models side by side: estimates, sigmas, Table I's
// prediction beside the estimator's sigma (a bar plot), the theta histogram
// of the motions, the observability diagnosis and the recommendation.
#pragma once

#include <string>

#include "rigcal/calibration/calibration_report.h"

namespace rigcal {

std::string HtmlReportString(const CalibrationReport& report);

// Base64 (RFC 4648) of arbitrary bytes, for data URIs.
std::string Base64Encode(const std::string& bytes);

}  // namespace rigcal
