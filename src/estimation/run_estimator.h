// Private: the estimation pipeline shared by Models A, B and C (closed form in, result out).
#pragma once

#include <vector>

#include "nuisance_problem.h"
#include "observability.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/estimation/measurements.h"

namespace rigcal::internal {

struct EstimatorSetup {
  ModelKind kind = ModelKind::kC;
  NuisanceModel model;
  std::vector<Rigid3> camera_a;  // measured poses/motions of camera a (theta statistics)
  int min_measurements = 1;
  const char* measurement_name = "pose pairs";
};

// Per-measurement covariances (the joint's diagonal blocks when given) into `model`.
void FillCovariances(const std::vector<PoseWithCovariance>& a,
                     const std::vector<PoseWithCovariance>& b, const MotionJointCovariance& joint,
                     NuisanceModel* model);

// Observability at the closed form, ML with outlier rejection, covariance, statistics and
// the final diagnosis. `closed_form` holds the closed-form unknowns and the initial nuisance;
// `closed_form_ok` false means the closed-form solver returned no solution.
EstimationResult RunEstimator(const EstimatorSetup& setup, const NuisanceState& closed_form,
                              bool closed_form_ok, const EstimatorOptions& options);

// Inverse of the marginal Fisher information at `truth` (all measurements); +inf entries when
// it is singular.
Eigen::MatrixXd CramerRaoBound(const NuisanceModel& model, const NuisanceState& truth);

}  // namespace rigcal::internal
