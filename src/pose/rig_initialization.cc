#include "rigcal/pose/rig_initialization.h"

#include <map>
#include <set>

#include "rigcal/estimation/model_ax_b.h"
#include "rigcal/estimation/model_ax_yb.h"
#include "rigcal/data/frame_sync.h"

namespace rigcal {
namespace {

// Corners seen per board id by one camera's usable poses.
std::map<int, int> BoardUse(const CameraBoardPoses& poses) {
  std::map<int, int> use;
  for (const BoardPose& p : poses.poses) {
    if (p.IsUsable()) use[p.board_id] += p.num_corners;
  }
  return use;
}

// Model A pairs of cameras j and k over every board both see.
std::vector<PosePair> CommonBoardPairs(const CameraBoardPoses& j, const CameraBoardPoses& k) {
  std::vector<PosePair> pairs;
  const std::map<int, int> use_j = BoardUse(j), use_k = BoardUse(k);
  for (const auto& [board, corners] : use_j) {
    if (use_k.count(board) == 0) continue;
    const std::vector<PosePair> p = MakePosePairs(j, board, k, board);
    pairs.insert(pairs.end(), p.begin(), p.end());
  }
  return pairs;
}

int MostSeenBoard(const CameraBoardPoses& poses) {
  int best = -1, best_corners = 0;
  for (const auto& [board, corners] : BoardUse(poses)) {
    if (corners > best_corners) {
      best = board;
      best_corners = corners;
    }
  }
  return best;
}

}  // namespace

RigInitialization InitializeRigExtrinsics(const std::vector<Camera>& cameras,
                                          const std::vector<CameraObservations>& observations,
                                          const TargetSet& targets,
                                          const BoardPoseOptions& pose_options) {
  RIGCAL_CHECK_EQ(cameras.size(), observations.size());
  RIGCAL_CHECK(!cameras.empty());
  (void)targets;
  const int n = static_cast<int>(cameras.size());
  RigInitialization out;
  for (int k = 0; k < n; ++k) {
    out.board_poses.push_back(EstimateBoardPoses(cameras[k], observations[k], pose_options));
  }
  for (const CameraBoardPoses& poses : out.board_poses) out.guess.board_poses.push_back(&poses);
  out.guess.T_cam_cam0.assign(n, Rigid3::Identity());
  std::vector<bool> known(n, false);
  known[0] = true;
  out.message = "cam0: reference\n";
  for (bool progress = true; progress;) {
    progress = false;
    for (int k = 1; k < n; ++k) {
      if (known[k]) continue;
      // Model A through the known camera sharing the most frames.
      int best_j = -1;
      std::vector<PosePair> best_pairs;
      for (int j = 0; j < n; ++j) {
        if (!known[j]) continue;
        std::vector<PosePair> pairs = CommonBoardPairs(out.board_poses[j], out.board_poses[k]);
        if (pairs.size() > best_pairs.size()) {
          best_pairs = std::move(pairs);
          best_j = j;
        }
      }
      std::string how;
      Rigid3 T_j_k;
      if (best_j >= 0) {
        const EstimationResult a = EstimateModelA(best_pairs);
        if (a.status == EstimationStatus::kFailed) continue;
        T_j_k = a.T_a_b;
        how = "Model A with cam" + std::to_string(best_j) + " over " +
              std::to_string(best_pairs.size()) + " frames";
      } else {
        // Model B: each camera its own board.
        for (int j = 0; j < n && best_j < 0; ++j) {
          if (!known[j]) continue;
          const int bj = MostSeenBoard(out.board_poses[j]);
          const int bk = MostSeenBoard(out.board_poses[k]);
          if (bj < 0 || bk < 0) continue;
          const std::vector<PosePair> pairs =
              MakePosePairs(out.board_poses[j], bj, out.board_poses[k], bk);
          if (pairs.size() < 3) continue;
          const EstimationResult b = EstimateModelB(pairs);
          if (b.status == EstimationStatus::kFailed) continue;
          T_j_k = b.T_a_b;
          best_j = j;
          how = "Model B with cam" + std::to_string(j) + " (boards " + std::to_string(bj) +
                ", " + std::to_string(bk) + ") over " + std::to_string(pairs.size()) + " frames";
        }
      }
      if (best_j < 0) continue;
      out.guess.T_cam_cam0[k] = T_j_k.Inverse() * out.guess.T_cam_cam0[best_j];
      known[k] = true;
      progress = true;
      out.message += "cam" + std::to_string(k) + ": " + how + "\n";
    }
  }
  out.success = true;
  for (int k = 1; k < n; ++k) {
    if (known[k]) continue;
    out.success = false;
    out.message += "cam" + std::to_string(k) +
                   ": shares no frame with a board pose with any initialised camera\n";
  }
  return out;
}

}  // namespace rigcal
