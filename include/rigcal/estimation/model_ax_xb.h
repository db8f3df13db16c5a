// Model C, AX=XB: relative motions of each camera, no common frame needed (the paper's
// Sec. III-C).
//
//   A = M_a'a : camera a's motion, its pose at `to` in its own frame at `from` (T_a'_a),
//   X = T_a_b : the extrinsics (= T_a'_b', the rig is rigid),
//   B = M_b'b : camera b's motion over the same interval (T_b'_b);
//   A X = X B, i.e. M_a'a T_a_b = T_a_b M_b'b  (Eq. 6).
//
// Estimation: closed form (SolveAxXbParkMartin: Park-Martin rotation with the theta = pi sign
// fix, least-squares translation), then maximum likelihood with the true motions of camera a
// as nuisance parameters (equivalent to the Gauss-Helmert model of the paper's ref. [9]),
// each motion weighted by its full 6x6 covariance (AxXbResidual) or, when motions share
// poses, all of them whitened jointly (MotionJointCovariance, CorrelatedCostFunction).
#pragma once

#include <vector>

#include "rigcal/estimation/estimation_result.h"
#include "rigcal/estimation/estimator_options.h"
#include "rigcal/data/measurements.h"

namespace rigcal {

// Estimates T_a_b from motions[k] = {M_a'a, M_b'b} (with covariances). `joint`, if not empty,
// gives the joint covariance of each camera's motions (see MotionJointCovariance; the robust
// loss is then not applied and the per-motion outlier test uses the marginal covariances);
// the dense joint solve costs O((6K)^3), fine for a few hundred motions.
// Needs at least 2 motions rotating about non-parallel axes (else kUnobservable, with the
// directions named, e.g. all of xi under pure translation, the translation along the axis
// under single-axis rotation). kFailed for a covariance that is not positive definite or a
// joint covariance of the wrong size. Throws CheckError if options.Check() fails.
EstimationResult EstimateModelC(const std::vector<MotionPair>& motions,
                                const EstimatorOptions& options = EstimatorOptions(),
                                const MotionJointCovariance& joint = MotionJointCovariance());

// Cramer-Rao bound of T_a_b (6x6, left-perturbation tangent, rad and m) marginalised over
// the nuisance motions. motions[k].a.pose is taken as the TRUE M_a'a; motions[k].b.pose is
// ignored (the truth is T_a_b^-1 M_a'a T_a_b); the covariances (or `joint`) are used.
// +inf entries if the information is singular. Throws CheckError for a covariance that is
// not positive definite.
Matrix6d CramerRaoBoundModelC(const Rigid3& T_a_b, const std::vector<MotionPair>& motions,
                              const MotionJointCovariance& joint = MotionJointCovariance());

}  // namespace rigcal
