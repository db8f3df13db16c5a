// Trust gates (private to the calibration module): every number rigcal writes is either
// backed by data that determine it, or labelled as not.
//   - AssessIntrinsics: are a camera's calibrated intrinsics determined by its views
//     (covariance, board tilts, image coverage, plausibility, residuals vs the detector)?
//   - ApplyConsistencyGate: do a model's residuals fit the noise model (chi-square test)?
//   - The diagnoses of an inconsistent model: same-id board copies, unsynchronised
//     cameras, a board that moved, wrong intrinsics, each tested on the data where it can be.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/calibration/calibrate.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/calibration/calibration_report.h"

namespace rigcal::internal {

// The (1 - alpha) quantile of the chi-square distribution with `dof` degrees of freedom
// (Wilson-Hilferty; within 1% of the exact quantile for dof >= 3 at alpha = 0.001).
double ChiSquareQuantile(int dof, double alpha);

// The intrinsics gate for a camera calibrated from `observations` (`cov`: covariance of
// camera.params, empty when unavailable; `poses`: the board poses with these intrinsics).
IntrinsicsAssessment AssessIntrinsics(const Camera& camera, const Eigen::MatrixXd& cov,
                                      const CameraObservations& observations,
                                      const CameraBoardPoses& poses);

// Reprojection RMS of `poses` over the detector's expected RMS (sqrt(2) x the median corner
// sigma of the used corners); 0 when there is nothing to compare.
double RmsOverExpected(const CameraObservations& observations, const CameraBoardPoses& poses);

// Records the chi-square test of `m`'s (pose-level) estimate in m->consistency (see
// ConsistencyTest) and, for an `ok` model that fails the gate, sets status kInconsistent
// with the figures as reason.
void ApplyConsistencyGate(const CalibrateOptions& options, ModelReport* m);

}  // namespace rigcal::internal
