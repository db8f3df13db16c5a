// Test and benchmark helper: renders a board seen by an undistorted pinhole
// camera, with exact ground-truth corner pixels (OpenCV convention), area
// sampling (supersampled), Gaussian blur and Gaussian noise. A stand-in until
// the render module's datasets are used; kept small on purpose.
#pragma once

#include <map>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"

namespace rigcal::testing {

struct SyntheticView {
  int width = 752;
  int height = 480;
  double focal_px = 460.0;
  // Board pose: rotation (board -> camera) and board origin in the camera, metres.
  Eigen::Matrix3d R_cam_board = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_cam_board = Eigen::Vector3d(0, 0, 1);
  double blur_sigma_px = 0.0;   // Gaussian blur after area sampling (0 = none)
  double noise_sigma = 0.0;     // grey levels
  int supersampling = 6;        // samples per pixel per axis
  int border_bits = 2;          // AprilGrid: 2 (Kalibr, with corner squares) or 1 (plain)
  double black = 25.0, white = 225.0, background = 110.0;
  unsigned seed = 1;
};

struct SyntheticImage {
  cv::Mat gray;  // CV_8UC1
  // Ground truth of every board corner in front of the camera, pixels.
  std::map<int, Eigen::Vector2d> corners;
  // AprilGrid: tags whose four corners lie at least `margin` px inside the
  // image (computed by FullyVisibleTags); checkerboard: empty.
};

// A pose looking at the board's centre from `distance` metres with the
// board tilted by `tilt_deg` about an in-plane axis at `tilt_axis_deg` and
// rolled by `roll_deg`, its front (z) facing the camera.
void LookAtBoard(const Board& board, double distance, double tilt_deg, double tilt_axis_deg,
                 double roll_deg, SyntheticView* view);

SyntheticImage RenderBoard(const Board& board, const SyntheticView& view);

// Tag ids (AprilGrid) whose four corners are >= margin px inside the image.
std::vector<int> FullyVisibleTags(const Board& board, const SyntheticImage& image, double margin,
                                  int width, int height);

}  // namespace rigcal::testing
