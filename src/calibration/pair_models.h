// Per camera pair: which models the data allows, their estimates and
// predictions, and the recommendation (private to the calibration module).
#pragma once

#include "rigcal/calibration/calibrate.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/report/calibration_report.h"

namespace rigcal::internal {

// What the pair's estimators need of one camera.
struct PairCamera {
  int index = 0;                          // in the report's cameras
  const Camera* camera = nullptr;         // intrinsics used for the poses
  const CameraObservations* observations = nullptr;
  const CameraBoardPoses* poses = nullptr;
  // Covariance of calibrated intrinsics; empty when they were given (exact).
  // Model C's motion covariances then include the intrinsics error that all
  // frames of a camera share; Models A and B refine the intrinsics at pixel level.
  Eigen::MatrixXd intrinsics_cov;
  bool intrinsics_given = false;
};

// Models A, B and C for cameras a and b.
PairReport CalibratePair(const TargetSet& targets, const PairCamera& a, const PairCamera& b,
                         const CalibrateOptions& options);

// Chooses the recommended model of `pair` (fills recommended, recommendation, notes).
void Recommend(const CalibrateOptions& options, PairReport* pair);

}  // namespace rigcal::internal
