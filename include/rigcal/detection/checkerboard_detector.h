// Checkerboard detection with ids that mean the same corner in every view.
//
// Corners come from OpenCV (the classic cv::findChessboardCorners, falling
// back to cv::findChessboardCornersSB) and are then refined by rigcal's
// X-junction fit (corner_refinement.h); cv::cornerSubPix refines the classic
// detector's corners where that fit fails, and all of them with
// refine_corners off.
//
// Ordering. OpenCV returns the grid in an order that depends on the view.
// rigcal orders it so that, seen from the front of the board, x runs along a
// row to the right and y up (board frame z towards the camera, as for the
// AprilGrid), corner id = row * cols + col (board.h). Among the orderings
// left (180° rotation, and 90° ones for square boards), it picks the one
// where the square diagonally outside corner 0 is black:
//  - rows + cols odd: that square and the one outside the last corner have
//    opposite colours, so the ordering is unique;
//  - rows + cols even (e.g. 8x6, or any square board): the board looks the
//    same rotated by 180°; the image cannot tell the orderings apart. The
//    detector then takes the ordering whose x axis points most to the right
//    in the image and flags the observation orientation_ambiguous;
//    ResolveCheckerboardOrientations fixes these across cameras and frames.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal {

// Measured on renders (8x5 board, noise 2, blur 0.6) with OpenCV 4.6: raw
// findChessboardCornersSB 0.13 px RMS at ~150 ms per 752x480 image; classic +
// cornerSubPix 0.04 px at ~1.5 ms; either + rigcal's fit 0.012 px. Both found
// every board, so the default runs the classic detector and falls back to
// the sector-based one when it fails.
enum class CheckerboardMethod {
  kAuto,         // classic, then findChessboardCornersSB when it finds nothing
  kSectorBased,  // cv::findChessboardCornersSB only
  kClassic,      // cv::findChessboardCorners + cv::cornerSubPix only
};

struct CheckerboardDetectorOptions {
  CheckerboardMethod method = CheckerboardMethod::kAuto;
  // Refine every corner with rigcal's X-junction fit (off: OpenCV's corners).
  bool refine_corners = true;
  // Fit window: the parallelogram spanned by +-refine_extent times the
  // vectors to the neighbouring corners, in (0, 0.5]; half-diagonal capped
  // at refine_max_radius_px (>= 2).
  double refine_extent = 0.4;
  double refine_max_radius_px = 7.0;
  double min_sigma_px = 0.02;  // lower bound of sigma_px, pixels, > 0
  // sigma_px of corners whose fit fails (kept at OpenCV's position), pixels, > 0.
  double unrefined_sigma_px = 0.15;

  // Throws InputError (field "checkerboard.<name>").
  void Check() const;
};

// Detects the checkerboards of a target set. Stateless apart from options:
// Detect is thread-safe.
class CheckerboardDetector {
 public:
  // `targets` must hold at least one checkerboard (CheckError otherwise);
  // AprilGrids in it are ignored. Throws InputError when options fail Check().
  CheckerboardDetector(const TargetSet& targets, const CheckerboardDetectorOptions& options);

  // `gray`: CV_8UC1 (CheckError otherwise). A board is reported only when all
  // its inner corners were found. Adds a warning for boards with rows + cols
  // even (orientation ambiguous).
  DetectionResult Detect(const cv::Mat& gray) const;

 private:
  std::vector<Board> boards_;
  CheckerboardDetectorOptions options_;
};

// True when the grid (checkerboard with rows + cols even, or a circle grid that
// GridOrientationSymmetry (board.h) says repeats under a turn) looks the same rotated, so
// that single images cannot fix its corner ids.
bool CheckerboardOrientationAmbiguous(const Board& board);

// Makes the orderings of ambiguous checkerboard observations agree across
// the cameras of each frame and over time within each camera:
//  - across cameras: the in-image angle between two cameras' views of the
//    board is nearly constant over a rigid rig's frames, so a camera whose
//    view is off by about 180° (90° for square boards) from that typical
//    difference is re-ordered;
//  - over time: the board's in-image angle changes little between a
//    camera's consecutive frames (sorted by NaturalLess frame id), so a
//    camera whose single-image choice flips as the board turns past 90° is
//    re-ordered to follow the board through the turn (monocular datasets
//    too). Where the board turns by more than 45° between a camera's
//    consecutive observations (22.5° for square boards) and no other camera
//    links them, the two sides cannot be related; a note says so.
// Frames whose cameras still disagree have that board's observations
// removed from every camera. `cameras[c].frames` are matched by frame_id.
// Observations of unambiguous boards are left alone. Returns human-readable
// notes (what was re-ordered, dropped or could not be linked) for the summary.
std::vector<std::string> ResolveCheckerboardOrientations(const TargetSet& targets,
                                                         std::vector<CameraObservations>* cameras);

}  // namespace rigcal
