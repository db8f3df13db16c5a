// Model A, AX=B: both cameras see one common board in the same frame (the paper's Sec. III-A).
//
//   A = P_w_a : camera a's pose in the board frame w (T_w_a),
//   X = T_a_b : the extrinsics, camera b's pose in camera a's frame,
//   B = P_w_b : camera b's pose in the same board frame w (T_w_b);
//   A X = B, i.e. P_w_a T_a_b = P_w_b  (Eq. 4).
//
// Estimation: closed form (SolveAxB: SE(3) mean of P_w_a^-1 P_w_b), then maximum likelihood
// with the true P_w_a of every frame as nuisance parameters, each measurement weighted by its
// full 6x6 covariance (AxBResidual). The covariance of X is ceres::Covariance's, marginal over
// the nuisance; see EstimationResult.
#pragma once

#include <vector>

#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"

namespace rigcal {

// Estimates T_a_b from pairs[i] = {T_w_a, T_w_b} (with covariances) of the same instants.
// Needs at least 1 pair. Returns kFailed (with message) for a covariance that is not
// symmetric positive definite; never throws for bad data. Throws CheckError if
// options.Check() fails.
EstimationResult EstimateModelA(const std::vector<PosePair>& pairs,
                                const EstimatorOptions& options = EstimatorOptions());

// Cramer-Rao bound of T_a_b (6x6, left-perturbation tangent [omega; v], rad and m): the
// inverse Fisher information at the truth, marginalised over the nuisance poses.
// pairs[i].a.pose is taken as the TRUE T_w_a; pairs[i].b.pose is ignored (the truth is
// T_w_a T_a_b); both covariances are used. +inf entries if the information is singular.
// Throws CheckError for a covariance that is not positive definite.
Matrix6d CramerRaoBoundModelA(const Rigid3& T_a_b, const std::vector<PosePair>& pairs);

}  // namespace rigcal
