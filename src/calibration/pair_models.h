// Per camera pair: which models the data allows, their estimates and
// predictions, and the recommendation (private to the calibration module).
#pragma once

#include "rigcal/calibration/calibrate.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/report/calibration_report.h"

namespace rigcal::internal {

// Models A, B and C for cameras a and b (indices into the report's cameras).
PairReport CalibratePair(const TargetSet& targets, const CameraBoardPoses& a,
                         const CameraBoardPoses& b, int index_a, int index_b,
                         const CalibrateOptions& options);

// Chooses the recommended model of `pair` (fills recommended, recommendation, notes).
void Recommend(const CalibrateOptions& options, PairReport* pair);

}  // namespace rigcal::internal
