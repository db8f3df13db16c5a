// Private: plane-to-image homographies for the detectors (Eigen, no OpenCV).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcal::internal {

// H maps (x, y, 1) to image (u, v, w) up to scale.
using Homography = Eigen::Matrix3d;

// Least-squares homography (normalised DLT) from >= 4 point pairs; false when
// degenerate.
bool FitHomography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   Homography* h);

inline Eigen::Vector2d Apply(const Homography& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return q.head<2>() / q.z();
}

}  // namespace rigcal::internal
