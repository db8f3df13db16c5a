// Synthetic rigs for the rig tests: N cameras with known intrinsics and extrinsics looking at one
// board (Model A) or each at its own board of a rigid pair (Model B), Gaussian pixel noise.
#pragma once

#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/camera/camera.h"
#include "rigcal/data/observation.h"
#include "rigcal/geometry/rigid3.h"
#include "rigcal/util/random.h"
#include "rigcal/rig/rig_bundle_adjustment.h"

namespace rigcal::testing {

struct SyntheticRig {
  std::vector<Camera> cameras;
  std::vector<Rigid3> T_cam_cam0;          // truth, T_camk_cam0
  TargetSet targets;
  Rigid3 T_ref_board1;                     // Model B truth (board 1 in board 0), else identity
  std::vector<Rigid3> T_cam0_board0;       // truth per frame
};

// EuRoC-like stereo (cam1 11 cm to the right, slightly rotated), plus a third camera
// (10 cm below cam0, turned 5 degrees) when num_cameras == 3. One AprilGrid 6x6 (tags 0.088 m).
// Frames: cam0 views of the board from ~1 m, tilt <= 0.6 rad, with >= 40 corners in cam0.
// `tags` x `tags` tags (smaller boards make faster Monte Carlo tests; 4: board 0.44 m, ~0.6 m away).
SyntheticRig MakeStereoRig(int num_cameras, int num_frames, Random& rng, int tags = 6);

// Model B: two cameras back to back (cam1 turned 180 degrees about y, 5 cm right, 10 cm
// behind), board 0 (tags 0..35) before cam0 and board 1 (tags 36..71) before cam1, rigidly
// joined; rig rotations of 20-60 degrees about varied axes.
SyntheticRig MakeNonOverlappingRig(int num_frames, Random& rng, int tags = 6);

// Observations of every camera and frame with N(0, sigma_px^2) pixel noise per axis (frames
// named "0", "1", ...). Views with fewer than 8 corners are left out.
std::vector<CameraObservations> Observe(const SyntheticRig& rig, double sigma_px, Random& rng);

// Intrinsics perturbed by relative `scale` (focal, principal point) and distortion offsets.
Camera PerturbIntrinsics(const Camera& camera, double scale, Random& rng);

// e^T cov^-1 e, e = LogSE3(T_est * T_true^-1).
double Nees(const Rigid3& T_est, const Rigid3& T_true, const Matrix6d& cov);

// RunRigBundleAdjustment with `guess.board_poses` filled as a caller's per-camera state
// holds them: each camera's EstimateBoardPoses with the cameras given (default options).
RigBundleAdjustmentResult AdjustRig(const std::vector<Camera>& cameras,
                                    const std::vector<CameraObservations>& observations,
                                    const TargetSet& targets, RigInitialGuess guess,
                                    const RigBundleAdjustmentOptions& options = {});

}  // namespace rigcal::testing
