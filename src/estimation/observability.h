// Private: observability diagnosis from the marginal Fisher information of the unknowns.
#pragma once

#include <Eigen/Core>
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

// Normalises `fisher` (6U x 6U) as documented in ObservabilityDiagnosis, eigen-decomposes it,
// names the weak and unobservable directions and gives advice.
ObservabilityDiagnosis Diagnose(ModelKind kind, const Eigen::MatrixXd& fisher,
                                const NuisanceModel& model, const std::vector<int>& active,
                                const std::vector<Eigen::Vector3d>& rotations,
                                const EstimatorOptions& options);

}  // namespace rigcal::internal
