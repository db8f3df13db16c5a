// Measurements consumed by the extrinsic estimators of Models A, B and C
// (README, "Conventions"; the paper's Section III).
//
// Every measured transform carries a 6x6 covariance over the tangent vector
// [omega; v] (radians, then metres) of a LEFT perturbation:
//   T_measured = ExpSE3(n) * T_true,  n ~ N(0, cov).
// This is the convention of rigid3.h and of every covariance rigcal writes.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

// A measured rigid transform and its left-perturbation covariance.
struct PoseWithCovariance {
  Rigid3 pose;
  // 6x6 over [omega; v] of T = ExpSE3(delta) * pose. Must be symmetric positive definite.
  Matrix6d cov = Matrix6d::Identity();
};

// Model A and Model B input: the poses of both cameras at one instant.
//   a: T_w_a, camera a's pose in the world (board) frame w.
//   b: Model A: T_w_b, camera b's pose in the SAME frame w.
//      Model B: T_v_b, camera b's pose in its own frame v (its own board).
// The two measurements are assumed independent of each other.
struct PosePair {
  PoseWithCovariance a;
  PoseWithCovariance b;
  int frame = -1;  // caller's frame id, carried through for reports; not used by the estimators
};

// Model C input: the relative motions of both cameras between instants `from` and `to`.
//   a: M_a'a = T_a'_a, camera a at `to` expressed in camera a at `from`.
//   b: M_b'b = T_b'_b, likewise for camera b.
struct MotionPair {
  PoseWithCovariance a;
  PoseWithCovariance b;
  int from = -1;  // caller's frame ids, carried through for reports
  int to = -1;
};

// Optional joint covariance of all motions of one camera, for motions that share poses and
// are therefore correlated (consecutive-frame board odometry M_k = P_k^-1 P_k+1 correlates
// neighbours; a "star" M_k = P_0^-1 P_k correlates all of them through P_0).
// `a` (and `b`) is 6K x 6K over the stacked left-perturbation noises [n_0; n_1; ...] of the
// K motions in the order of the MotionPair vector. An empty matrix means "independent: use
// each motion's own cov". When given, its diagonal 6x6 blocks are used in place of the
// motions' cov. The two cameras' noises are always assumed independent of each other.
struct MotionJointCovariance {
  Eigen::MatrixXd a;
  Eigen::MatrixXd b;

  bool empty() const { return a.size() == 0 && b.size() == 0; }
};

// How MotionsFromPoses pairs the poses into motions.
enum class MotionGraph {
  kConsecutive,  // motion k from pose k to pose k+1 (odometry); K = N - 1 motions
  kStar,         // motion k from pose 0 to pose k+1 (common origin); K = N - 1 motions
};

// Forms Model C motions from synchronised absolute poses (e.g. each camera's board poses):
//   M_a'a = T_w_a(from)^-1 * T_w_a(to),  likewise for b (in its own frame),
// with covariances propagated to first order from the poses' (independent) covariances:
//   n_M = Ad(T_w_a(from)^-1) (n_to - n_from).
// If `joint` is not null it receives the joint covariances of the motions (the correlations
// through shared poses; see MotionJointCovariance). `frame` ids become `from`/`to`.
// Returns an empty vector for fewer than two poses.
std::vector<MotionPair> MotionsFromPoses(const std::vector<PosePair>& poses, MotionGraph graph,
                                         MotionJointCovariance* joint = nullptr);

}  // namespace rigcal
