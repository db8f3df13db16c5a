// Board odometry: a camera's relative motions between frames from its board
// poses, for Model C (AX=XB).
//
// With P(f) = T_board_cam(f) (the camera's pose in the board frame at frame f,
// the paper's P_wa), the motion from frame `from` to frame `to` is
//   M_c'c = P(from)^-1 P(to) = T_cam(from)_cam(to)
// (camera at `to` expressed in the camera at `from`, data/measurements.h).
// Covariance (left perturbation [omega; v], rad and m): with P = Exp(n_P) P^,
//   n_M = Ad(P^(from)^-1) (n_P(to) - n_P(from)),
// so motions sharing a frame are correlated. The joint 6K x 6K covariance of a
// camera's K motions is D S D^T (S block-diagonal of the pose covariances,
// poses of different frames assumed independent) and is what
// MotionJointCovariance carries to EstimateModelC. It is positive definite
// only if the frame pairs form no cycle: both selections below give a forest.
//
// Intrinsics: poses computed with calibrated intrinsics are correlated through
// the intrinsics' error (board_pose.h). Given the camera's intrinsics
// covariance Sigma_K, S is the joint pose covariance
//   S_ij = delta_ij S_i + J_K,i Sigma_K J_K,j^T   (JointCovarianceWithIntrinsics)
// and the motions' joint covariance D S D^T. An empty Sigma_K means exact
// intrinsics (block-diagonal S). The two cameras of a pair stay independent of
// each other (their intrinsics are calibrated from their own images).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rigcal/data/frame_sync.h"
#include "rigcal/data/measurements.h"
#include "rigcal/pose/board_pose.h"

namespace rigcal {

enum class MotionPairSelection {
  // Each frame with the next frame that has a usable pose (K = N - 1, a chain).
  kConsecutive,
  // The maximum spanning tree of the frames with edge weight theta (the
  // motion's rotation magnitude; both cameras' summed for pairs): the N - 1
  // motions with the largest total rotation that form no cycle. The paper's
  // analysis (Sec. IV) is that large theta makes Model C accurate.
  kLargeRotation,
};
// "consecutive", "large-rotation", and back (nullopt for any other text).
const char* MotionPairSelectionName(MotionPairSelection selection);
std::optional<MotionPairSelection> ParseMotionPairSelection(const std::string& name);

struct BoardOdometryOptions {
  MotionPairSelection selection = MotionPairSelection::kConsecutive;
  // Motions rotating less than this are dropped (radians, >= 0, < pi). With
  // kConsecutive this breaks the chain; with kLargeRotation edges below it
  // are not considered.
  double min_rotation_rad = 0.0;
  // Model C over a long recording (MakeMotionPairs): at most this many frames are made into
  // motions (0: all). The frames kept are spread evenly along the rig's accumulated rotation
  // (SelectFramesByRotation), so near-duplicate video frames go first. The joint covariance
  // of a camera's motions is dense in their number (correlated through shared frames and the
  // intrinsics), so the estimator's cost grows with its cube: the budget bounds it.
  int max_frames = 100;

  // Throws InputError (field = the member's name) for a value out of range.
  void Check() const;
};

// One camera's relative motions.
struct CameraMotions {
  // motions[k]: M_c'c from frame_pairs[k].first to frame_pairs[k].second, with cov.
  std::vector<PoseWithCovariance> motions;
  std::vector<std::pair<std::string, std::string>> frame_pairs;
  // 6K x 6K joint covariance of the stacked motion noises (see above).
  Eigen::MatrixXd joint_cov;
};

// Chooses frame pairs (indices into the poses' order) by `options` from the
// camera poses P(f) = T_board_cam given as `poses_a` (and optionally `poses_b`,
// empty or of the same length, whose angles are added to the weights). Pairs
// are (from, to) with from < to. Exposed for tests and tools.
std::vector<std::pair<int, int>> SelectMotionPairs(const std::vector<Rigid3>& poses_a,
                                                   const std::vector<Rigid3>& poses_b,
                                                   const BoardOdometryOptions& options);

// At most `max_frames` indices into `poses_a` (and `poses_b`, empty or of the same length), in
// increasing order, evenly spaced along the accumulated rotation s(i) = sum over j < i of the
// (mean over the cameras) rotation from frame j to j+1: the first and last frame, then for
// each target s_k = k s(N-1) / (max_frames - 1) the first frame not yet kept with s(i) >= s_k.
// Frames where the rig is still therefore share one slot. All indices when N <= max_frames or
// max_frames <= 0. O(N).
std::vector<int> SelectFramesByRotation(const std::vector<Rigid3>& poses_a,
                                        const std::vector<Rigid3>& poses_b, int max_frames);

// Motions of the frame pairs `pairs` (indices into `poses`, each
// P(f) = T_board_cam with covariance) with their joint covariance D S D^T.
// `joint_pose_cov`: the 6N x 6N joint covariance S of the stacked pose
// perturbations (left, board frame, in the order of `poses`), e.g.
// JointCovarianceWithIntrinsics(..., PoseDirection::kBoardFromCam); empty =
// block-diagonal of the poses' cov. Each motion's cov is its diagonal block of
// D S D^T (poses[i].cov is not used when joint_pose_cov is given).
CameraMotions MotionsFromBoardPoses(const std::vector<PoseWithCovariance>& poses,
                                    const std::vector<std::pair<int, int>>& pairs,
                                    const Eigen::MatrixXd& joint_pose_cov = Eigen::MatrixXd());

// One camera's board odometry on `board_id`: its usable poses in frame order
// (NaturalLess), pairs chosen by `options`. `intrinsics_cov`: covariance of the
// params of the camera the poses were computed with (N x N, storage order,
// IntrinsicsCalibrationResult::covariance), or empty for exact intrinsics.
// The joint covariance is checked positive definite (CheckError otherwise).
CameraMotions ComputeBoardOdometry(const CameraBoardPoses& poses, int board_id,
                                   const BoardOdometryOptions& options = BoardOdometryOptions(),
                                   const Eigen::MatrixXd& intrinsics_cov = Eigen::MatrixXd());

// Model C input for a camera pair: the frames where camera a has a usable
// pose of board_a AND camera b one of board_b (the boards may differ), pairs
// chosen once for both cameras, motions and joint covariances filled.
// MotionPair::from / to and `frames` index frames.frame_ids, the rig's frame
// table (SynchronizeFrames of the observations the poses came from); frames
// the table lacks are left out.
//
// `intrinsics_cov_a` / `intrinsics_cov_b`: the covariance of camera a's / b's
// params (N x N, storage order; IntrinsicsCalibrationResult::covariance of the
// camera the poses were computed with), or empty when that camera's
// intrinsics are taken as exact (given intrinsics; the previous behaviour).
// With them, joint.a / joint.b include the correlation of all the camera's
// motions through its intrinsics (see the file comment) and each MotionPair's
// a.cov / b.cov is the matching 6x6 diagonal block (so the marginals include
// the intrinsics' error too). joint.a and joint.b are checked positive
// definite (CheckError otherwise); the cameras are independent of each other.
struct ModelCInput {
  std::vector<MotionPair> motions;
  MotionJointCovariance joint;
  std::vector<int> frames;    // the frames kept (see BoardOdometryOptions::max_frames)
  int num_common_frames = 0;  // frames with both cameras' poses, before the budget
};
ModelCInput MakeMotionPairs(const CameraBoardPoses& a, int board_a, const CameraBoardPoses& b,
                            int board_b, const FrameSynchronization& frames,
                            const BoardOdometryOptions& options = BoardOdometryOptions(),
                            const Eigen::MatrixXd& intrinsics_cov_a = Eigen::MatrixXd(),
                            const Eigen::MatrixXd& intrinsics_cov_b = Eigen::MatrixXd());

}  // namespace rigcal
