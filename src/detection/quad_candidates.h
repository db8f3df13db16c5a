// Private: candidate tag quadrilaterals from a locally thresholded image.
//
// Black regions are found with a min/max tile threshold (as apriltag 3 does),
// then eroded by one pixel: the corner squares of a Kalibr AprilGrid touch
// the tags only at points, and the erosion cuts those contacts so that each
// tag's border becomes its own convex four-sided contour.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace rigcal::internal {

struct QuadOptions {
  double min_side_px = 8.0;   // shortest accepted side, pixels
  int min_contrast = 20;      // minimum local max - min grey level to threshold a pixel
  int tile_size = 4;          // pixels per threshold tile
  int erode_px = 1;           // erosion of black regions before contours (0 = none)
};

// Quadrilaterals in board-front winding (negative shoelace area in image
// coordinates), corners at the outer edge of the black region, pixels.
std::vector<std::array<Eigen::Vector2d, 4>> FindQuadCandidates(const cv::Mat& gray,
                                                               const QuadOptions& options);

// Signed shoelace area of a polygon (image coordinates; negative = board-front winding).
double SignedArea(const std::array<Eigen::Vector2d, 4>& q);

}  // namespace rigcal::internal
