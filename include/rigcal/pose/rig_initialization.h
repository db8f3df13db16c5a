// Starting values for the rig bundle adjustment (rig_bundle_adjustment.h) from pose-level
// estimates: each camera's board poses by planar PnP with its given intrinsics
// (EstimateBoardPoses), then, per camera k >= 1, the pose-level maximum-likelihood Model A
// (EstimateModelA over the frames where camera k and an already initialised camera j see the
// same board) or, when they never share a board, Model B (EstimateModelB over the frames where
// each sees a board of its own). T_camk_cam0 = T_camk_camj * T_camj_cam0, starting from j = 0.
#pragma once

#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/pose/board_pose.h"
#include "rigcal/rig/rig_bundle_adjustment.h"

namespace rigcal {

// Move-only: guess.board_poses points into board_poses (a std::vector's elements keep their
// addresses when the vector is moved, not when it is copied).
struct RigInitialization {
  RigInitialization() = default;
  RigInitialization(RigInitialization&&) = default;
  RigInitialization& operator=(RigInitialization&&) = default;
  RigInitialization(const RigInitialization&) = delete;
  RigInitialization& operator=(const RigInitialization&) = delete;

  bool success = false;
  // One line per camera: how it was initialised, or why it could not be.
  std::string message;
  // Each camera's board poses (with the given intrinsics), computed once.
  std::vector<CameraBoardPoses> board_poses;
  // T_camk_cam0 (identity for k = 0) and those board poses; the board-to-board transforms and
  // the frames' poses are left to RunRigBundleAdjustment's own initialisation. Ready for
  // RunRigBundleAdjustment while this object lives.
  RigInitialGuess guess;
};

// Initial extrinsics of every camera. Fails (success false) when some camera shares no frame
// with any initialised camera (message names it). Throws CheckError for mismatched sizes.
RigInitialization InitializeRigExtrinsics(
    const std::vector<Camera>& cameras, const std::vector<CameraObservations>& observations,
    const TargetSet& targets, const BoardPoseOptions& pose_options = BoardPoseOptions());

}  // namespace rigcal
