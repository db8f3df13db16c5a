// Synthetic data on the paper's Section V setup, for the estimation tests.
//
// Protocol (documented here because tests and the benchmark rely on it):
//  - X = T_a_b: rotation about a uniformly random axis by an angle uniform in [0, pi);
//    translation xi of length |xi| = 1 m in a uniformly random direction.
//  - Y = T_w_v (Model B): likewise, |eta| = 1 m.
//  - Camera a, sample i = 0..N-1: rotation of magnitude exactly theta about a uniformly random
//    axis (or, with perpendicular_axes, a random axis perpendicular to xi), translation of
//    length |t_a| = 10 m in a uniformly random direction. This is P_w_a,i for Models A and B
//    and the motion M_a'a,i for Model C (motions from a common origin).
//  - Camera b from the model: A: P_w_b = P_w_a X;  B: P_v_b = Y^-1 P_w_a X;
//    C: M_b'b = X^-1 M_a'a X.
//  - Noise: every measurement independently, as a LEFT perturbation T~ = ExpSE3(n) T with
//    n ~ N(0, diag(s_rot^2 I3, s_trans^2 I3)), s_rot = 0.001 rad, s_trans = 0.01 m per axis;
//    the same matrix is the measurement's cov.
//  - Errors are e = LogSE3(T_est * T_true^-1) (the left-perturbation tangent), and the
//    paper's scalar error |xi_est| - |xi_true|.
#pragma once

#include <vector>

#include "rigcal/estimation/measurements.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/util/random.h"

namespace rigcal::testing {

struct PaperSetup {
  double theta = 1.0;         // rotation magnitude of camera a's poses / motions, rad
  int count = 100;            // poses (A, B) or motions (C)
  double t_norm = 10.0;       // |t_a|, m
  double xi_norm = 1.0;       // |xi|, m
  double eta_norm = 1.0;      // |eta|, m (Model B)
  double sigma_rot = 0.001;   // rad per axis
  double sigma_trans = 0.01;  // m per axis
  bool perpendicular_axes = false;
};

struct PaperTruth {
  Rigid3 T_a_b;
  Rigid3 T_w_v;
  std::vector<Rigid3> camera_a;  // P_w_a,i or M_a'a,i
};

Eigen::Vector3d RandomUnitVector(Random& rng);
// diag(s_rot^2 I3, s_trans^2 I3).
Matrix6d PaperCovariance(const PaperSetup& setup);
// ExpSE3(n) * T with n ~ N(0, cov).
Rigid3 PerturbLeft(const Rigid3& T, const Matrix6d& cov, Random& rng);

PaperTruth MakePaperTruth(const PaperSetup& setup, Random& rng);
// Measurements of the truth; noise-free when `noise` is null.
std::vector<PosePair> MakeModelAPairs(const PaperTruth& truth, const PaperSetup& setup,
                                      Random* noise);
std::vector<PosePair> MakeModelBPairs(const PaperTruth& truth, const PaperSetup& setup,
                                      Random* noise);
std::vector<MotionPair> MakeModelCMotions(const PaperTruth& truth, const PaperSetup& setup,
                                          Random* noise);

// Monte Carlo accumulators for one estimator.
struct MonteCarloStats {
  int trials = 0;
  double sum_sq_xi_error = 0.0;  // (|xi_est| - |xi_true|)^2
  double sum_crb_xi = 0.0;       // CRB variance of |xi| (SigmaTranslationNorm^2)
  double sum_sq_error6 = 0.0;    // |e|^2 over the 6 tangent components
  double sum_crb_trace = 0.0;
  double sum_nees = 0.0;      // e' cov^-1 e with the estimator's reported cov
  double sum_nees_crb = 0.0;  // e' CRB^-1 e

  void Add(const Rigid3& estimate, const Matrix6d& cov, const Rigid3& truth, const Matrix6d& crb);
  double RmseXi() const;
  double SqrtCrbXi() const;
  double RatioXi() const { return RmseXi() / SqrtCrbXi(); }
  double Ratio6() const;  // sqrt(mean |e|^2 / mean trace CRB)
  double Nees() const { return sum_nees / trials; }
  double NeesCrb() const { return sum_nees_crb / trials; }
};

}  // namespace rigcal::testing
