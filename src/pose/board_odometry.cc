#include "rigcal/pose/board_odometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>

#include "rigcal/data/dataset.h"
#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"
#include "rigcal/util/enum_names.h"

namespace rigcal {
namespace {

double PairAngle(const std::vector<Rigid3>& poses, int i, int j) {
  return RotationAngle(poses[i].Inverse() * poses[j]);
}

// Maximum spanning tree (Prim, O(N^2)) over edges with weight >= min_weight;
// a forest when some frames have no such edge.
std::vector<std::pair<int, int>> MaximumSpanningForest(const Eigen::MatrixXd& weight,
                                                       const Eigen::MatrixXi& allowed) {
  const int n = static_cast<int>(weight.rows());
  std::vector<bool> in_tree(n, false);
  std::vector<double> best(n, -std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<std::pair<int, int>> edges;
  for (int iteration = 0; iteration < n; ++iteration) {
    int next = -1;
    for (int v = 0; v < n; ++v) {
      if (!in_tree[v] && (next < 0 || best[v] > best[next])) next = v;
    }
    in_tree[next] = true;  // a new root when parent is -1 (start of another tree)
    if (parent[next] >= 0) {
      edges.emplace_back(std::min(parent[next], next), std::max(parent[next], next));
    }
    for (int v = 0; v < n; ++v) {
      if (!in_tree[v] && allowed(next, v) && weight(next, v) > best[v]) {
        best[v] = weight(next, v);
        parent[v] = next;
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// Symmetrises `cov` and checks that it is positive definite. A forest of
// motions of positive definite poses is, but round-off can break that when the
// intrinsics term dominates: then a ridge of up to 1e-9 of the mean diagonal
// is added. CheckError when even that fails (e.g. the pairs form a cycle).
void EnsurePositiveDefinite(const char* camera, Eigen::MatrixXd* cov) {
  *cov = 0.5 * (*cov + cov->transpose());
  if (cov->size() == 0) return;
  const double mean_diagonal = cov->diagonal().mean();
  for (double ridge : {0.0, 1e-15, 1e-12, 1e-9}) {
    Eigen::MatrixXd candidate = *cov;
    candidate.diagonal().array() += ridge * mean_diagonal;
    if (Eigen::LLT<Eigen::MatrixXd>(candidate).info() == Eigen::Success) {
      *cov = candidate;
      return;
    }
  }
  RIGCAL_CHECK(false) << "joint motion covariance of camera " << camera
                      << " is not positive definite";
}

// The usable poses of `board_id` in frame order.
std::vector<const BoardPose*> UsablePoses(const CameraBoardPoses& poses, int board_id) {
  std::vector<const BoardPose*> used;
  for (const BoardPose& pose : poses.poses) {
    if (pose.board_id == board_id && pose.IsUsable()) used.push_back(&pose);
  }
  std::stable_sort(used.begin(), used.end(), [](const BoardPose* x, const BoardPose* y) {
    return NaturalLess(x->frame_id, y->frame_id);
  });
  return used;
}

}  // namespace

const char* MotionPairSelectionName(MotionPairSelection selection) {
  switch (selection) {
    case MotionPairSelection::kConsecutive:
      return "consecutive";
    case MotionPairSelection::kLargeRotation:
      return "large-rotation";
  }
  return "unknown";
}

std::optional<MotionPairSelection> ParseMotionPairSelection(const std::string& name) {
  return ParseByName(name, {MotionPairSelection::kConsecutive, MotionPairSelection::kLargeRotation},
                     MotionPairSelectionName);
}

void BoardOdometryOptions::Check() const {
  if (!(min_rotation_rad >= 0.0 && min_rotation_rad < M_PI)) {
    std::ostringstream s;
    s << min_rotation_rad << " must be in [0, pi)";
    throw InputError("", "BoardOdometryOptions.min_rotation_rad", s.str());
  }
  if (max_frames != 0 && max_frames < 3) {
    throw InputError("", OptionName("BoardOdometryOptions::max_frames"),
                     "is " + std::to_string(max_frames) +
                         "; Model C needs at least 3 frames (0: all frames)");
  }
}

std::vector<int> SelectFramesByRotation(const std::vector<Rigid3>& poses_a,
                                        const std::vector<Rigid3>& poses_b, int max_frames) {
  RIGCAL_CHECK(poses_b.empty() || poses_b.size() == poses_a.size());
  const int n = static_cast<int>(poses_a.size());
  std::vector<int> kept;
  if (max_frames <= 0 || n <= max_frames) {
    for (int i = 0; i < n; ++i) kept.push_back(i);
    return kept;
  }
  std::vector<double> s(n, 0.0);
  for (int i = 1; i < n; ++i) {
    double step = PairAngle(poses_a, i - 1, i);
    if (!poses_b.empty()) step = 0.5 * (step + PairAngle(poses_b, i - 1, i));
    s[i] = s[i - 1] + step;
  }
  kept.push_back(0);
  for (int k = 1, i = 1; k + 1 < max_frames && i < n - 1; ++k) {
    const double target = s[n - 1] * k / (max_frames - 1);
    while (i < n - 1 && s[i] < target) ++i;
    if (i >= n - 1) break;
    kept.push_back(i++);
  }
  kept.push_back(n - 1);
  return kept;
}

std::vector<std::pair<int, int>> SelectMotionPairs(const std::vector<Rigid3>& poses_a,
                                                   const std::vector<Rigid3>& poses_b,
                                                   const BoardOdometryOptions& options) {
  try {
    options.Check();
  } catch (const InputError& e) {
    RIGCAL_CHECK(false) << e.what();
  }
  RIGCAL_CHECK(poses_b.empty() || poses_b.size() == poses_a.size());
  const int n = static_cast<int>(poses_a.size());
  const int cameras = poses_b.empty() ? 1 : 2;
  auto angle = [&](int i, int j) {
    double sum = PairAngle(poses_a, i, j);
    if (!poses_b.empty()) sum += PairAngle(poses_b, i, j);
    return sum / cameras;
  };
  std::vector<std::pair<int, int>> pairs;
  if (options.selection == MotionPairSelection::kConsecutive) {
    for (int i = 0; i + 1 < n; ++i) {
      if (angle(i, i + 1) >= options.min_rotation_rad) pairs.emplace_back(i, i + 1);
    }
    return pairs;
  }
  Eigen::MatrixXd weight(n, n);
  Eigen::MatrixXi allowed(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      weight(i, j) = i == j ? 0.0 : (i < j ? angle(i, j) : weight(j, i));
      allowed(i, j) = i != j && weight(i, j) >= options.min_rotation_rad ? 1 : 0;
    }
  }
  return MaximumSpanningForest(weight, allowed);
}

CameraMotions MotionsFromBoardPoses(const std::vector<PoseWithCovariance>& poses,
                                    const std::vector<std::pair<int, int>>& pairs,
                                    const Eigen::MatrixXd& joint_pose_cov) {
  const int n = static_cast<int>(poses.size());
  RIGCAL_CHECK(joint_pose_cov.size() == 0 ||
               (joint_pose_cov.rows() == 6 * n && joint_pose_cov.cols() == 6 * n))
      << "joint pose covariance is " << joint_pose_cov.rows() << "x" << joint_pose_cov.cols()
      << " for " << n << " poses";
  const int k_count = static_cast<int>(pairs.size());
  CameraMotions result;
  // Stacked motion noise = D * stacked pose noise.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(6 * k_count, 6 * n);
  for (int k = 0; k < k_count; ++k) {
    const auto [from, to] = pairs[k];
    RIGCAL_CHECK(from >= 0 && from < n && to >= 0 && to < n && from != to);
    const Rigid3 from_inv = poses[from].pose.Inverse();
    const Matrix6d j = Adjoint(from_inv);
    PoseWithCovariance m;
    m.pose = from_inv * poses[to].pose;
    m.cov = j * (poses[from].cov + poses[to].cov) * j.transpose();
    m.cov = 0.5 * (m.cov + m.cov.transpose());
    result.motions.push_back(m);
    d.block<6, 6>(6 * k, 6 * from) = -j;
    d.block<6, 6>(6 * k, 6 * to) = j;
  }
  if (joint_pose_cov.size() == 0) {
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(6 * n, 6 * n);
    for (int i = 0; i < n; ++i) s.block<6, 6>(6 * i, 6 * i) = poses[i].cov;
    result.joint_cov = d * s * d.transpose();
  } else {
    result.joint_cov = d * joint_pose_cov * d.transpose();
  }
  result.joint_cov = 0.5 * (result.joint_cov + result.joint_cov.transpose());
  if (joint_pose_cov.size() != 0) {
    for (int k = 0; k < k_count; ++k) {
      result.motions[k].cov = result.joint_cov.block<6, 6>(6 * k, 6 * k);
    }
  }
  return result;
}

CameraMotions ComputeBoardOdometry(const CameraBoardPoses& poses, int board_id,
                                   const BoardOdometryOptions& options,
                                   const Eigen::MatrixXd& intrinsics_cov) {
  const std::vector<const BoardPose*> used = UsablePoses(poses, board_id);
  std::vector<PoseWithCovariance> board_from_cam;
  std::vector<Rigid3> rigid;
  for (const BoardPose* pose : used) {
    board_from_cam.push_back(pose->BoardFromCam());
    rigid.push_back(board_from_cam.back().pose);
  }
  const auto pairs = SelectMotionPairs(rigid, {}, options);
  CameraMotions result = MotionsFromBoardPoses(
      board_from_cam, pairs,
      intrinsics_cov.size() == 0
          ? Eigen::MatrixXd()
          : JointCovarianceWithIntrinsics(used, intrinsics_cov, PoseDirection::kBoardFromCam));
  EnsurePositiveDefinite(poses.camera_name.c_str(), &result.joint_cov);
  for (const auto& [from, to] : pairs) {
    result.frame_pairs.emplace_back(used[from]->frame_id, used[to]->frame_id);
  }
  return result;
}

ModelCInput MakeMotionPairs(const CameraBoardPoses& a, int board_a, const CameraBoardPoses& b,
                            int board_b, const FrameSynchronization& frames,
                            const BoardOdometryOptions& options,
                            const Eigen::MatrixXd& intrinsics_cov_a,
                            const Eigen::MatrixXd& intrinsics_cov_b) {
  ModelCInput input;
  std::vector<PoseWithCovariance> poses_a, poses_b;
  std::vector<Rigid3> rigid_a, rigid_b;
  std::vector<const BoardPose*> common_a, common_b;
  for (const BoardPose* pose_a : UsablePoses(a, board_a)) {
    const BoardPose* pose_b = b.Find(pose_a->frame_id, board_b);
    if (pose_b == nullptr || !pose_b->IsUsable()) continue;
    const int frame = frames.Index(pose_a->frame_id);
    if (frame < 0 || (!input.frames.empty() && input.frames.back() == frame)) continue;
    input.frames.push_back(frame);
    common_a.push_back(pose_a);
    common_b.push_back(pose_b);
    poses_a.push_back(pose_a->BoardFromCam());
    poses_b.push_back(pose_b->BoardFromCam());
    rigid_a.push_back(poses_a.back().pose);
    rigid_b.push_back(poses_b.back().pose);
  }
  input.num_common_frames = static_cast<int>(input.frames.size());
  const std::vector<int> kept = SelectFramesByRotation(rigid_a, rigid_b, options.max_frames);
  if (static_cast<int>(kept.size()) < input.num_common_frames) {
    auto subset = [&kept](auto& v) {
      std::remove_reference_t<decltype(v)> out;
      for (int i : kept) out.push_back(v[i]);
      v = std::move(out);
    };
    subset(input.frames);
    subset(common_a);
    subset(common_b);
    subset(poses_a);
    subset(poses_b);
    subset(rigid_a);
    subset(rigid_b);
  }
  const auto pairs = SelectMotionPairs(rigid_a, rigid_b, options);
  auto joint_poses = [](const std::vector<const BoardPose*>& poses, const Eigen::MatrixXd& cov) {
    return cov.size() == 0
               ? Eigen::MatrixXd()
               : JointCovarianceWithIntrinsics(poses, cov, PoseDirection::kBoardFromCam);
  };
  CameraMotions motions_a =
      MotionsFromBoardPoses(poses_a, pairs, joint_poses(common_a, intrinsics_cov_a));
  CameraMotions motions_b =
      MotionsFromBoardPoses(poses_b, pairs, joint_poses(common_b, intrinsics_cov_b));
  EnsurePositiveDefinite(a.camera_name.c_str(), &motions_a.joint_cov);
  EnsurePositiveDefinite(b.camera_name.c_str(), &motions_b.joint_cov);
  for (size_t k = 0; k < pairs.size(); ++k) {
    MotionPair m;
    m.a = motions_a.motions[k];
    m.b = motions_b.motions[k];
    // The diagonal blocks of the (checked) joint covariances.
    m.a.cov = motions_a.joint_cov.block<6, 6>(6 * k, 6 * k);
    m.b.cov = motions_b.joint_cov.block<6, 6>(6 * k, 6 * k);
    m.from = input.frames[pairs[k].first];
    m.to = input.frames[pairs[k].second];
    input.motions.push_back(m);
  }
  input.joint.a = motions_a.joint_cov;
  input.joint.b = motions_b.joint_cov;
  return input;
}

}  // namespace rigcal
