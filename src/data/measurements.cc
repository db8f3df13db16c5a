#include "rigcal/data/measurements.h"

#include "rigcal/geometry/covariance_propagation.h"

namespace rigcal {
namespace {

// M = P_from^-1 P_to for one camera; d n_M / d n_from = -Ad(P_from^-1), d / d n_to = +Ad(...).
PoseWithCovariance Motion(const PoseWithCovariance& from, const PoseWithCovariance& to,
                          Matrix6d* jacobian) {
  const Rigid3 from_inv = from.pose.Inverse();
  *jacobian = Adjoint(from_inv);
  PoseWithCovariance m;
  m.pose = from_inv * to.pose;
  m.cov = *jacobian * (from.cov + to.cov) * jacobian->transpose();
  return m;
}

}  // namespace

std::vector<MotionPair> MotionsFromPoses(const std::vector<PosePair>& poses, MotionGraph graph,
                                         MotionJointCovariance* joint) {
  std::vector<MotionPair> motions;
  const int n = static_cast<int>(poses.size());
  if (n < 2) {
    if (joint != nullptr) *joint = MotionJointCovariance();
    return motions;
  }
  const int k_count = n - 1;
  // Stacked motion noise = D * stacked pose noise, per camera.
  Eigen::MatrixXd d_a = Eigen::MatrixXd::Zero(6 * k_count, 6 * n), d_b = d_a;
  for (int k = 0; k < k_count; ++k) {
    const int from = graph == MotionGraph::kConsecutive ? k : 0;
    const int to = k + 1;
    MotionPair m;
    Matrix6d ja, jb;
    m.a = Motion(poses[from].a, poses[to].a, &ja);
    m.b = Motion(poses[from].b, poses[to].b, &jb);
    m.from = poses[from].frame;
    m.to = poses[to].frame;
    motions.push_back(m);
    d_a.block<6, 6>(6 * k, 6 * from) = -ja;
    d_a.block<6, 6>(6 * k, 6 * to) = ja;
    d_b.block<6, 6>(6 * k, 6 * from) = -jb;
    d_b.block<6, 6>(6 * k, 6 * to) = jb;
  }
  if (joint != nullptr) {
    Eigen::MatrixXd s_a = Eigen::MatrixXd::Zero(6 * n, 6 * n), s_b = s_a;
    for (int i = 0; i < n; ++i) {
      s_a.block<6, 6>(6 * i, 6 * i) = poses[i].a.cov;
      s_b.block<6, 6>(6 * i, 6 * i) = poses[i].b.cov;
    }
    joint->a = d_a * s_a * d_a.transpose();
    joint->b = d_b * s_b * d_b.transpose();
    joint->a = 0.5 * (joint->a + joint->a.transpose());
    joint->b = 0.5 * (joint->b + joint->b.transpose());
  }
  return motions;
}

}  // namespace rigcal
