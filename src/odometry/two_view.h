// Relative motion of two views from normalised point correspondences, for the
// odometry's initialisation: essential matrix (OpenCV RANSAC, K = I), its
// decomposition (cv::recoverPose) and the rotation-compensated parallax, with
// guards against pure rotations. Private to the odometry module.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcal::vo {

struct TwoViewMotion {
  // x_to = rotation * x_from + translation (T_to_from), |translation| = 1.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<char> inliers;   // per correspondence: essential-matrix and cheirality inlier
  int inlier_count = 0;
  // Median angle between the `to` bearings and the `from` bearings rotated by
  // `rotation`, over the inliers, degrees; 0 when the decomposition is not
  // trusted (see below).
  double parallax_deg = 0.0;
  // Median residual of the best pure rotation (Procrustes on the essential
  // matrix's inliers), pixels (angle times `focal`).
  double rotation_residual_px = 0.0;
};

// Estimates the motion from `from` to `to` (undistorted normalised points,
// same size). `threshold` is the RANSAC threshold on the normalised plane,
// `focal` (pixels) converts angles to pixels. Under a pure rotation the
// essential matrix is degenerate and its rotation can be off by a degree or
// more, faking that much parallax: the caller compares
// rotation_residual_px with its own threshold. parallax_deg is 0 when the
// essential matrix's rotation disagrees with the best pure rotation by more
// than 10 deg (recoverPose picked the twisted-pair solution), or when OpenCV
// finds no essential matrix. Deterministic (OpenCV's RANSAC seed is fixed).
TwoViewMotion EstimateTwoViewMotion(const std::vector<Eigen::Vector2d>& from,
                                    const std::vector<Eigen::Vector2d>& to, double threshold,
                                    double focal);

}  // namespace rigcal::vo
