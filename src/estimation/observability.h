// Private: observability diagnosis from the marginal Fisher information of the unknowns.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "nuisance_problem.h"
#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"

namespace rigcal::internal {

enum class ModelKind { kA, kB, kC };

// "A", "B" or "C".
const char* ModelName(ModelKind kind);

// Rotation vectors (rad, camera a's frame) summarising the data's rotations: Model C the
// LogSO3 of each motion of camera a; Models A and B LogSO3(R_i^T R_j) of the relative
// rotations between camera a's poses (all pairs up to 200 poses, else consecutive pairs).
std::vector<Eigen::Vector3d> DataRotations(ModelKind kind, const std::vector<Rigid3>& camera_a);

// A scalar unknown after the 6U tangent entries of `fisher` (Model C with scale: ln s).
struct ScalarUnknown {
  std::string name;  // e.g. "the scale of camera b's odometry"
  // Its tangent entry times `length` (m) is normalised like a translation, i.e. by the RMS
  // translation sigma: S = sigma_trans / length (> 0).
  double length = 1.0;
  // Said after the name when a direction made mostly of this scalar is unobservable or weak
  // (": its motions contain no translation ..."), and the advice that fixes it.
  std::string reason;
  std::string advice;
};

// Normalises `fisher` (6U x 6U, plus one row/column per entry of `scalars`) as documented in
// ObservabilityDiagnosis, eigen-decomposes it, names the weak and unobservable directions and
// gives advice.
ObservabilityDiagnosis Diagnose(ModelKind kind, const Eigen::MatrixXd& fisher,
                                const NuisanceModel& model, const std::vector<int>& active,
                                const std::vector<Eigen::Vector3d>& rotations,
                                const EstimatorOptions& options,
                                const std::vector<ScalarUnknown>& scalars = {});

}  // namespace rigcal::internal
