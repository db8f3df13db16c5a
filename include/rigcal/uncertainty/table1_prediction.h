// The paper's closed-form predictions of the variance of ||xi|| (Huang &
// Stachniss, Table I), evaluated on actual data.
//
// Frames: T_a_b = [O | xi] is the extrinsic (camera b in camera a). For
// Model A and B the inputs are T_w_a = [R_a | t_a] and T_w_b (A) or T_v_b (B);
// for Model C the motions M_a'a = [R_a | t_a] and M_b'b = [R_b | t_b].
//
// Each pose pair or motion gives one first-order, correlation-free variance:
//  A, Eq. 21:  S = [(|t_a| - |t_b| cos phi) / |xi|]^2 S_|ta| + [(|t_b| - |t_a| cos phi) / |xi|]^2 S_|tb|,
//              phi = angle(t_a, t_b).
//  C, Eq. 33 with 35:
//              S = [cos(th/2) / (2 sin(th/2)) |xi|]^2 S_th + [1 / (2 sin(th/2))]^2 S_|dt|,
//              S_|dt| = 1 / (4 sin^2(th/2)) ([(|t_a| - |t_b| cos phi') / |xi|]^2 S_|ta| + (b likewise)),
//              th = angle(R_a), phi' = angle(t_a, O t_b).
//  B, Eq. 43:  S = [cot(th) |xi|]^2 S_th + [cot(psi) |xi|]^2 S_psi + [sin(psi) / sin(th)]^2 S_|dt|,
//              dt = t_a - O_wv t_b, psi = angle(eta, dt), th = angle(R_a),
//              S_|dt| as Eq. 21 with dt in place of xi and phi' = angle(t_a, O_wv t_b),
//              S_psi = S_th / 4 (the paper's own assumption in Eq. 47; it gives no other).
// The noise variances come from each measurement's covariance: S_|t| is the
// variance of |t| (u^T Cov(t) u with u = t / |t|) and S_th the variance of
// the rotation about the rotation's own axis. The N finite per-measurement
// variances are combined as the variance of the mean of N equally good
// measurements, S = mean_i(S_i) / N: the reading that reproduces the scale of
// the paper's Fig. 4 (summing information, 1/S = sum 1/S_i, would let the
// poses where a formula vanishes dominate).
//
// The formulas omit correlations and, for A, the direction noise of the
// translations (README, "rigcal simulate": with isotropic noise Eq. 21 is sqrt(3) too
// low); the reporter shows them beside the estimator's own sigma.
#pragma once

#include <string>
#include <vector>

#include "rigcal/data/measurements.h"
#include "rigcal/geometry/rigid3.h"

namespace rigcal {

struct TableIPrediction {
  // Predicted standard deviation of ||xi||, metres, combined over all
  // measurements that gave a finite variance; +inf when none did (the data
  // is in a degeneration zone: theta = 0 for C, theta = 0 or pi for B).
  double sigma_xi_norm = 0.0;
  // Per measurement (same order as the input): predicted sigma of ||xi||
  // from that pose pair / motion alone, metres (+inf when degenerate).
  std::vector<double> per_measurement_sigma;
  // Rotation magnitudes theta used (rad): C the motions of a, B the
  // rotations R_a of T_w_a; empty for A (which does not depend on theta).
  std::vector<double> theta;
  int num_used = 0;        // measurements with a finite prediction
  int num_degenerate = 0;  // measurements whose prediction is infinite
  std::string equation;    // "Eq. 21", "Eq. 33+35", "Eq. 43"
};

// Model A, Eq. 21. `T_a_b` is the (estimated) extrinsic; only |xi| is used.
TableIPrediction PredictModelA(const std::vector<PosePair>& poses, const Rigid3& T_a_b);
// Model B, Eq. 43, with the (estimated) extrinsic and board-to-board transform T_w_v.
TableIPrediction PredictModelB(const std::vector<PosePair>& poses, const Rigid3& T_a_b,
                               const Rigid3& T_w_v);
// Model C, Eq. 33 with Eq. 35.
TableIPrediction PredictModelC(const std::vector<MotionPair>& motions, const Rigid3& T_a_b);

// Noise levels as the formulas use them, from one measurement's covariance:
// variance of |t| along t, and variance of the rotation angle about the
// rotation's axis (for a rotation of ~0, the mean of the three rotation variances).
double VarianceOfTranslationNorm(const PoseWithCovariance& m);
double VarianceOfRotationAngle(const PoseWithCovariance& m);

}  // namespace rigcal
