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

// The same with a weight > 0 per pair (the DLT rows of pair i scaled by
// sqrt(weights[i]); normalisation by the weighted centroid and spread).
// `weights` may be null (all 1). n >= 4.
bool FitHomography(const Eigen::Vector2d* from, const Eigen::Vector2d* to, const double* weights, int n,
                   Homography* h);

inline Eigen::Vector2d Apply(const Homography& h, const Eigen::Vector2d& p) {
  const double w = h(2, 0) * p.x() + h(2, 1) * p.y() + h(2, 2);
  return Eigen::Vector2d((h(0, 0) * p.x() + h(0, 1) * p.y() + h(0, 2)) / w,
                         (h(1, 0) * p.x() + h(1, 1) * p.y() + h(1, 2)) / w);
}

}  // namespace rigcal::internal
