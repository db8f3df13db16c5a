// Two-view and multi-view geometry on normalised points for the visual
// odometry: linear triangulation and ray angles. Private to the module.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rigcal/geometry/rigid3.h"

namespace rigcal::vo {

// Linear (DLT) triangulation: the point p minimising the algebraic error of
//   a_i (P_i,3 . p~) - (P_i,1 . p~) = 0,  b_i (P_i,3 . p~) - (P_i,2 . p~) = 0
// for normalised points (a_i, b_i) in frames with T_cam_world = P_i (rows of
// the 3x4 matrix), by SVD of the 2N x 4 system. False when the solution is at
// infinity (homogeneous coordinate ~0) or N < 2.
bool TriangulateLinear(const std::vector<Rigid3>& cam_from_world,
                       const std::vector<Eigen::Vector2d>& normalized, Eigen::Vector3d* point);

// Angle (radians) between the world-frame viewing rays of normalised points
// `a` in the frame with T_cam_world = `pose_a` and `b` in `pose_b`.
double RayAngle(const Rigid3& pose_a, const Eigen::Vector2d& a, const Rigid3& pose_b,
                const Eigen::Vector2d& b);

// Median of `values` (copied); 0 for an empty vector.
double Median(std::vector<double> values);

}  // namespace rigcal::vo
