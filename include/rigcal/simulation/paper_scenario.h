// The paper's Section V Monte Carlo scenario (Huang & Stachniss): ground truth, trajectories of
// a given rotation magnitude theta, and noisy measurements for Models A, B and C. Used by
// `rigcal simulate` (monte_carlo.h), the estimation tests and the benchmarks.
//
// Protocol (the paper leaves it open; this is what rigcal does, and why):
//  - X = T_a_b: rotation about a uniformly random axis by an angle uniform in [0, pi);
//    translation xi of length |xi| (1 m) in a uniformly random direction.
//  - Y = T_w_v (Model B's board-to-board transform): drawn the same way, |eta| (1 m).
//  - Camera a, sample i = 0..N-1 (N = 100): a rotation of magnitude EXACTLY theta about an axis
//    that is uniformly random on the sphere (axes = kRandom) or uniformly random in the plane
//    perpendicular to xi (axes = kPerpendicular: the geometry of the paper's triangles, Eq. 30
//    and 40, where the angle between xi and R xi is theta), and a translation of length |t_a|
//    (10 m) in a uniformly random direction. The same N transforms serve every model, so the
//    three models see "the same trajectories" (Fig. 4):
//      Model A and B: they are the absolute poses P_w_a,i (so theta is the rotation of R_w_a,
//                     the angle in Eq. 40);
//      Model C:       they are the relative motions M_a'a,i, all from one common origin
//                     (theta is the motion's rotation, Eq. 30), each measured independently.
//  - Camera b from the model equations: A: P_w_b = P_w_a X;  B: P_v_b = Y^-1 P_w_a X;
//    C: M_b'b = X^-1 M_a'a X.
//  - Noise: every measured transform independently, as a LEFT perturbation
//    T~ = ExpSE3(n) T,  n ~ N(0, diag(sigma_rot^2 I3, sigma_trans^2 I3)) over [omega; v]
//    (sigma_rot = 0.001 rad and sigma_trans = 0.01 m per axis: the paper's
//    Sigma_theta = (0.001 rad)^2 is then the variance about any axis, in particular the
//    rotation's own, and Sigma_|t| = (0.01 m)^2 the variance along t). The same matrix is
//    given to the estimators as the measurement's covariance.
//  - Random numbers are drawn in a fixed order (truth: X's angle, axis, xi's direction, Y
//    likewise, then per sample axis and translation direction; noise: per measurement camera
//    a's 6 normals then camera b's), so a seed reproduces a trial exactly.
#pragma once

#include <vector>

#include "rigcal/data/measurements.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/util/random.h"

namespace rigcal {

// How the rotation axes of camera a's poses / motions are drawn.
enum class RotationAxes {
  kRandom,         // uniform on the sphere: the general case
  kPerpendicular,  // uniform in the plane perpendicular to xi: the paper's triangle geometry
};

// "random" or "perpendicular".
const char* RotationAxesName(RotationAxes axes);

struct PaperScenario {
  double theta = 1.0;         // rotation magnitude of camera a's poses / motions, rad, [0, pi]
  int count = 100;            // poses (A, B) or motions (C) per trajectory
  double t_norm = 10.0;       // |t_a|, m
  double xi_norm = 1.0;       // |xi|, m
  double eta_norm = 1.0;      // |eta|, m (Model B)
  double sigma_rot = 0.001;   // rad per axis
  double sigma_trans = 0.01;  // m per axis
  RotationAxes axes = RotationAxes::kRandom;

  // Throws CheckError naming the field, its value and the broken constraint.
  void Check() const;
};

struct PaperTruth {
  Rigid3 T_a_b;
  Rigid3 T_w_v;
  std::vector<Rigid3> camera_a;  // P_w_a,i (Models A, B) or M_a'a,i (Model C)
};

Eigen::Vector3d RandomUnitVector(Random& rng);
// diag(sigma_rot^2 I3, sigma_trans^2 I3).
Matrix6d PaperCovariance(const PaperScenario& scenario);
// ExpSE3(n) * T with n ~ N(0, cov).
Rigid3 PerturbLeft(const Rigid3& T, const Matrix6d& cov, Random& rng);

PaperTruth MakePaperTruth(const PaperScenario& scenario, Random& rng);
// Measurements of the truth, each with cov = PaperCovariance; noise-free when `noise` is null.
std::vector<PosePair> MakeModelAPairs(const PaperTruth& truth, const PaperScenario& scenario,
                                      Random* noise);
std::vector<PosePair> MakeModelBPairs(const PaperTruth& truth, const PaperScenario& scenario,
                                      Random* noise);
std::vector<MotionPair> MakeModelCMotions(const PaperTruth& truth, const PaperScenario& scenario,
                                          Random* noise);

// The same into *out, reusing its capacity (a Monte Carlo makes millions of these; same
// random draws as the functions above).
void MakePaperTruth(const PaperScenario& scenario, Random& rng, PaperTruth* out);
void MakeModelAPairs(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                     std::vector<PosePair>* out);
void MakeModelBPairs(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                     std::vector<PosePair>* out);
void MakeModelCMotions(const PaperTruth& truth, const PaperScenario& scenario, Random* noise,
                       std::vector<MotionPair>* out);

}  // namespace rigcal
