// Frame synchronisation across cameras by frame id (the image stem,
// README, "Conventions"), and pairing of two cameras' board poses by frame for the
// estimators (data/measurements.h). SynchronizeFrames' frame_ids is rigcal's frame table:
// the pose level's PosePair::frame and MotionPair::from/to index it (MakePosePairs,
// MakeMotionPairs), and the rig bundle adjustment indexes its frames by it. A frame is a
// string only at the edges: in the observations read and the reports written.
#pragma once

#include <string>
#include <vector>

#include "rigcal/data/observation.h"
#include "rigcal/data/measurements.h"
#include "rigcal/data/board_pose.h"

namespace rigcal {

// What one camera has of one frame.
enum class FrameState {
  kMissing,   // no image with this frame id
  kNoBoard,   // image present, no board detected (or unreadable)
  kObserved,  // at least one board observed
};

struct FrameSynchronization {
  std::vector<std::string> camera_names;
  // Union of every camera's frame ids, sorted numeric-aware (NaturalLess).
  std::vector<std::string> frame_ids;
  // state[f][c]: camera c's state in frame frame_ids[f].
  std::vector<std::vector<FrameState>> state;
  // frame_index[f][c]: index into cameras[c].frames, or -1 when kMissing.
  std::vector<std::vector<int>> frame_index;

  // Index of `frame_id` in frame_ids (binary search in NaturalLess order), or -1.
  int Index(const std::string& frame_id) const;

  // Frames every camera has an image of / has observed a board in.
  std::vector<std::string> CompleteFrameIds() const;
  std::vector<std::string> ObservedByAllFrameIds() const;
  // Frames that some camera lacks (kMissing) while another has them.
  std::vector<std::string> PartialFrameIds() const;
  // Multi-line report: counts, and per camera the frames it lacks and the
  // frames where it saw no board (the first `max_listed` ids of each).
  std::string Report(int max_listed = 10) const;
};

// Matches frames across `cameras` by FrameObservations::frame_id. A camera
// listing one frame id twice keeps the first (CheckError would be harsher on
// files that rigcal did not write).
FrameSynchronization SynchronizeFrames(const std::vector<CameraObservations>& cameras);

// Pairs usable board poses of two cameras by frame id, in NaturalLess frame
// order: PosePair{a = T_board_a_cam_a, b = T_board_b_cam_b} with the
// transported covariances (BoardPose::BoardFromCam), for Model A (board_a ==
// board_b) or Model B (each camera its own board). PosePair::frame is the
// frame's index in frames->frame_ids (-1 when `frames` is null, or when the
// table lacks the frame). Poses that are not IsUsable() are left out.
std::vector<PosePair> MakePosePairs(const CameraBoardPoses& a, int board_a,
                                    const CameraBoardPoses& b, int board_b,
                                    const FrameSynchronization* frames = nullptr);

}  // namespace rigcal
