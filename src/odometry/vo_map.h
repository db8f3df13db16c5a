// Private data of the visual odometry: frames, tracks (one track = one
// feature = at most one map point) and their observations. OpenCV-free, so the
// adjustment code and its tests need no OpenCV.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rigcal/geometry/rigid3.h"

namespace rigcal::vo {

struct Observation {
  int frame = -1;               // frame index
  Eigen::Vector2d pixel;        // tracked position, pixels (OpenCV convention)
  Eigen::Vector2d normalized;   // undistorted normalised point (x/z, y/z)
  bool outlier = false;         // rejected by PnP or an adjustment
};

struct Track {
  std::vector<Observation> observations;  // in frame order, at most one per frame
  bool has_point = false;
  bool bad = false;                       // point rejected (not used any more)
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();

  bool HasGoodPoint() const { return has_point && !bad; }
  // The observation in `frame`, or nullptr.
  const Observation* Find(int frame) const;
  Observation* Find(int frame);
};

struct Frame {
  bool readable = false;
  bool localised = false;
  bool keyframe = false;
  Rigid3 cam_from_world;            // T_cam_world, VO units
  std::vector<int> tracks;          // ids of the tracks observed in this frame
};

struct Map {
  std::vector<Frame> frames;
  std::vector<Track> tracks;        // indexed by track id
};

// Camera centre of a frame in the world frame.
inline Eigen::Vector3d CameraCentre(const Frame& frame) {
  return frame.cam_from_world.Inverse().translation;
}

}  // namespace rigcal::vo
