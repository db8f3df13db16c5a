// Private: the estimation pipeline shared by Models A, B and C (closed form in, result out).
#pragma once

#include <functional>
#include <vector>

#include "nuisance_problem.h"
#include "observability.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"

namespace rigcal::internal {

// Observability diagnosis of the final state from the marginal Fisher information over the
// active measurements.
using DiagnoseFunction = std::function<ObservabilityDiagnosis(
    const Eigen::MatrixXd& fisher, const NuisanceState& state, const std::vector<int>& active)>;

struct EstimatorSetup {
  ModelKind kind = ModelKind::kC;
  NuisanceModel model;
  std::vector<Rigid3> camera_a;  // measured poses/motions of camera a (theta statistics)
  int min_measurements = 1;
  const char* measurement_name = "pose pairs";
  // Replaces the default Diagnose(kind, ...) when set (models with scalar unknowns).
  DiagnoseFunction diagnose;
};

// What RunEstimator leaves beyond EstimationResult (for models with scalar unknowns).
struct RunDetails {
  NuisanceState state;  // the final unknowns, scalars and nuisance
  // Joint tangent covariance of [X; Y; scalars] (tangent_size() square); NaN unless the
  // result is kOk with compute_covariance.
  Eigen::MatrixXd cov;
};

// Per-measurement covariances (the joint's diagonal blocks when given) into `model`.
void FillCovariances(const std::vector<PoseWithCovariance>& a,
                     const std::vector<PoseWithCovariance>& b, const MotionJointCovariance& joint,
                     NuisanceModel* model);

// Observability at the closed form, ML with outlier rejection, covariance, statistics and
// the final diagnosis. `closed_form` holds the closed-form unknowns and the initial nuisance;
// `closed_form_ok` false means the closed-form solver returned no solution.
// `details`, if not null, receives the final state and the joint covariance.
EstimationResult RunEstimator(const EstimatorSetup& setup, const NuisanceState& closed_form,
                              bool closed_form_ok, const EstimatorOptions& options,
                              RunDetails* details = nullptr);

// Inverse of the marginal Fisher information at `truth` (all measurements); +inf entries when
// it is singular.
Eigen::MatrixXd CramerRaoBound(const NuisanceModel& model, const NuisanceState& truth);

}  // namespace rigcal::internal
