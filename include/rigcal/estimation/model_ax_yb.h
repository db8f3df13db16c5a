// Model B, AX=YB: each camera sees its own board; the board-to-board transform is a second
// unknown (the paper's Sec. III-B).
//
//   A = P_w_a : camera a's pose in its board frame w (T_w_a),
//   X = T_a_b : the extrinsics, camera b's pose in camera a's frame,
//   Y = T_w_v : camera b's board frame v in camera a's board frame w,
//   B = P_v_b : camera b's pose in its board frame v (T_v_b);
//   A X = Y B, i.e. P_w_a T_a_b = T_w_v P_v_b  (Eq. 5).
//
// Estimation: closed form (SolveAxYbShah, Shah's Kronecker method; on data where Shah's null
// space is not unique, e.g. single-axis rotations, the start comes instead from Park-Martin on
// the motions relative to the first pose, whichever closes the poses better), then maximum
// likelihood with the true P_w_a of every frame as nuisance parameters and X, Y both estimated,
// each measurement weighted by its full 6x6 covariance (AxYbResidual). The covariances of X and Y
// are ceres::Covariance's, each marginal over the other and the nuisance.
#pragma once

#include <vector>

#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"

namespace rigcal {

// Estimates T_a_b and T_w_v from pairs[i] = {T_w_a, T_v_b} (with covariances) of the same
// instants. Needs at least 2 pairs whose camera-a rotations differ about two non-parallel
// axes (else kUnobservable, with the directions named). kFailed for a covariance that is not
// symmetric positive definite. Throws CheckError if options.Check() fails.
EstimationResult EstimateModelB(const std::vector<PosePair>& pairs,
                                const EstimatorOptions& options = EstimatorOptions());

// Cramer-Rao bound of T_a_b (6x6, left-perturbation tangent, rad and m) marginalised over
// T_w_v and the nuisance poses; if `crb_w_v` is not null it receives the bound of T_w_v.
// pairs[i].a.pose is taken as the TRUE T_w_a; pairs[i].b.pose is ignored (the truth is
// T_w_v^-1 T_w_a T_a_b); both covariances are used. +inf entries if the information is
// singular. Throws CheckError for a covariance that is not positive definite.
Matrix6d CramerRaoBoundModelB(const Rigid3& T_a_b, const Rigid3& T_w_v,
                              const std::vector<PosePair>& pairs, Matrix6d* crb_w_v = nullptr);

}  // namespace rigcal
