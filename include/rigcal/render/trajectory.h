// Rig trajectories for the renderer: listed poses (CSV), a generated sweep
// (random poses, large steps: hand-eye calibration) or a generated smooth
// trajectory (small steps: visual odometry).
//
// Poses CSV (the input of a `listed` trajectory and groundtruth/rig_poses.csv):
//   # timestamp_ns,tx,ty,tz,qx,qy,qz,qw
//   1403709385000000000,0.01,-0.02,0.0,0.0,0.0,0.0,1.0
// one line per frame, T_world_rig (maps rig points into the world; rig frame
// = cam0's frame), translation in metres, unit quaternion (Hamilton, x y z w);
// timestamps strictly increasing. Lines starting with '#' and blank lines are
// skipped.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "rigcal/geometry/rigid3.h"

namespace rigcal {

struct Trajectory {
  std::vector<int64_t> timestamps_ns;
  std::vector<Rigid3> T_world_rig;
  int NumFrames() const { return static_cast<int>(timestamps_ns.size()); }
};

// Which cameras of a generated trajectory must see a board, and which must
// see none. A camera "sees" a board's corner as VisibleCorners (renderer.h)
// says, with a 2-pixel border for board_cameras and none for
// boardless_cameras (a boardless camera has no board corner anywhere in its
// image). Scene planes hide corners behind them.
struct BoardVisibility {
  // Every camera of board_cameras sees at least this fraction of the corners
  // of some board, in every frame; (0, 1].
  double min_visible_fraction = 0.5;
  // Camera indices (0 = cam0). Empty: every camera not in boardless_cameras
  // (so by default every camera must see a board).
  std::vector<int> board_cameras;
  // Cameras that must see no board corner at all (e.g. the scene camera of a
  // non-overlapping rig whose motion comes from visual odometry).
  std::vector<int> boardless_cameras;
  // Throws InputError (field "trajectory.min_visible_fraction",
  // "trajectory.board_cameras" or "trajectory.boardless_cameras") for a
  // fraction outside (0, 1], an index outside 0..num_cameras-1, a repeated
  // index or a camera in both lists.
  void Check(int num_cameras) const;
  // board_cameras, or its default.
  std::vector<int> BoardCameras(int num_cameras) const;
};

// A generated sweep. Frame k's pose is the nominal pose turned about `pivot`
// by an offset rotation R_k = ExpSO3([tx, ty, 0]) * ExpSO3([0, 0, roll]) in rig
// axes (tilt |(tx, ty)| <= max_tilt, |roll| <= max_roll) and shifted by a
// jitter in rig axes:
//   R_world_rig = R_nom * R_k,
//   p_world_rig = pivot + R_nom R_k R_nom^T (p_nom - pivot) + R_nom * jitter.
// Candidates are drawn (rigcal::Random, seeded from the scene seed) until one
// passes every constraint: the rotation angle between consecutive frames lies
// in `rotation_step` (when given) and `visibility` holds (by default every
// camera sees at least min_visible_fraction of the corners of some board).
struct SweepOptions {
  int num_frames = 20;                           // >= 1
  int64_t start_time_ns = 1600000000000000000;   // timestamp of frame 0, >= 0
  int64_t frame_period_ns = 50000000;            // > 0
  Rigid3 T_world_rig;                            // nominal pose
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // world point, metres
  double max_tilt = 0.0;                         // radians, [0, pi/2]
  double max_roll = 0.0;                         // radians, [0, pi]
  Eigen::Vector3d translation_jitter = Eigen::Vector3d::Zero();  // half-ranges, metres, >= 0
  double min_rotation_step = 0.0;                // radians; both 0: no constraint
  double max_rotation_step = 0.0;
  BoardVisibility visibility;
  int max_attempts_per_frame = 20000;            // >= 1
  // Throws InputError (field = scene key, e.g. "trajectory.max_tilt"); the
  // visibility is checked against the cameras by the scene parser.
  void Check() const;
  bool HasRotationStep() const { return max_rotation_step > 0.0; }
};

// A generated smooth trajectory: every degree of freedom is a sum of two
// sinusoids, so consecutive frames differ little (a visual odometry front end
// can track between them) while frames further apart differ much. For each
// rig axis i (x, y, z) and frame k,
//   s(A, P, k) = A * (0.7 sin(2 pi k / P + phi_1) + 0.3 sin(2 pi k / (g P) + phi_2)),
//   g = (sqrt(5) - 1) / 2 (so the sum is never periodic), |s| <= A,
//   r_i(k) = s(rotation_amplitude_i, rotation_period_i, k)        (radians)
//   t_i(k) = s(translation_amplitude_i, translation_period_i, k)  (metres),
// and, as for the sweep (rotation about `pivot`, translation in rig axes),
//   R_k = ExpSO3(r(k)),  R_world_rig = R_nom * R_k,
//   p_world_rig = pivot + R_nom R_k R_nom^T (p_nom - pivot) + R_nom * t(k).
// A rig axis' rotation amplitude A and period P give it an angular speed of
// at most A * 2 pi / P * (0.7 + 0.3 / g) = 7.45 A / P radians per frame.
// The 12 phases are uniform in [0, 2 pi), drawn (rigcal::Random) from
// MixSeed(scene seed, 0x736d, attempt). Attempt 0 is used unless the
// trajectory violates a constraint (`rotation_step` between consecutive
// frames when given, `visibility` in every frame); then attempts 1, 2, ...
// (deterministic) until one passes, at most `max_attempts` in all, after
// which MakeTrajectory throws an InputError naming the first violation.
struct SmoothOptions {
  int num_frames = 100;                                              // >= 1
  int64_t start_time_ns = 1600000000000000000;                       // timestamp of frame 0, >= 0
  int64_t frame_period_ns = 50000000;                                // > 0
  Rigid3 T_world_rig;                                                // nominal pose
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();                   // world point, metres
  Eigen::Vector3d rotation_amplitude = Eigen::Vector3d::Zero();      // radians, [0, pi/2]
  Eigen::Vector3d rotation_period = Eigen::Vector3d(60, 45, 80);     // frames, >= 2
  Eigen::Vector3d translation_amplitude = Eigen::Vector3d::Zero();   // metres, >= 0
  Eigen::Vector3d translation_period = Eigen::Vector3d(70, 50, 90);  // frames, >= 2
  double min_rotation_step = 0.0;  // radians; both 0: no constraint
  double max_rotation_step = 0.0;
  BoardVisibility visibility;
  int max_attempts = 20;  // >= 1
  // Throws InputError (field = scene key, e.g. "trajectory.rotation_period").
  void Check() const;
  bool HasRotationStep() const { return max_rotation_step > 0.0; }
};

// Parses poses CSV text (format above). Throws InputError naming `source` and
// the line for malformed lines, non-increasing timestamps, non-unit
// quaternions (|q| off by more than 1e-6) and an empty list.
Trajectory ParsePosesCsv(const std::string& text, const std::string& source);
Trajectory ReadPosesCsv(const std::string& path);
// Serialises a trajectory in the same format (17 significant digits).
std::string PosesCsvToString(const Trajectory& trajectory);

}  // namespace rigcal
