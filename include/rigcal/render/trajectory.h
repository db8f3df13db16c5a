// Rig trajectories for the renderer: listed poses (CSV) or a generated sweep.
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

// A generated sweep. Frame k's pose is the nominal pose turned about `pivot`
// by an offset rotation R_k = ExpSO3([tx, ty, 0]) * ExpSO3([0, 0, roll]) in rig
// axes (tilt |(tx, ty)| <= max_tilt, |roll| <= max_roll) and shifted by a
// jitter in rig axes:
//   R_world_rig = R_nom * R_k,
//   p_world_rig = pivot + R_nom R_k R_nom^T (p_nom - pivot) + R_nom * jitter.
// Candidates are drawn (rigcal::Random, seeded from the scene seed) until one
// passes every constraint: the rotation angle between consecutive frames lies
// in `rotation_step` (when given) and every camera sees at least
// `min_visible_fraction` of the corners of some board.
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
  double min_visible_fraction = 0.5;             // (0, 1]
  int max_attempts_per_frame = 20000;            // >= 1
  // Throws InputError (field = scene key, e.g. "trajectory.max_tilt").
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
