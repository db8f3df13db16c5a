// Circle grid detection (symmetric and asymmetric grids of dark circles on white).
//
// OpenCV's cv::findCirclesGrid finds and orders the grid, from blobs found once per image
// (its clustering search when there are more than 4 blobs per circle: its default graph
// search takes seconds among hundreds of blobs that are not circles); rigcal then
//  - gives the circles ids that mean the same circle in every view (board.h): among the
//    orderings the grid's symmetry allows, the one seen from the front of the board;
//    grids that look the same after a half (or quarter) turn are flagged
//    orientation_ambiguous (GridOrientationSymmetry, board.h) and fixed across views by
//    ResolveCheckerboardOrientations;
//  - measures each centre itself. OpenCV takes the centre of a thresholded blob. rigcal
//    takes the centroid of the circle's darkness, 1 - I / B, over a region around it,
//    B the local white level fitted on a ring outside the circle (so uneven lighting
//    and vignetting cancel). Blur and pixel integration are symmetric, so they do not
//    move the centroid, and no threshold enters. The projected centre of a circle is not
//    the centre of its image ellipse under perspective: the offset between the two is
//    computed from the local board-to-image map (a cubic fitted to the 5x5 neighbouring
//    centres, which follows lens distortion as well as perspective) and removed. Each
//    centre's sigma is propagated from the ring's noise.
#pragma once

#include <vector>

#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal {

struct CircleGridDetectorOptions {
  // Centre refinement (off: OpenCV's blob centres with unrefined_sigma_px).
  bool refine_centers = true;
  // Remove the perspective offset of the ellipse centre.
  bool correct_perspective = true;
  double min_sigma_px = 0.01;         // lower bound of sigma_px, > 0
  double unrefined_sigma_px = 0.15;   // sigma_px of OpenCV's centres, > 0
  // A refined centre further than this from OpenCV's is dropped, pixels (> 0).
  double max_shift_px = 2.0;
  void Check() const;  // InputError (field "circlegrid.<name>")
};

// Detects the circle grids of a target set (others are ignored). Detect is thread-safe.
class CircleGridDetector {
 public:
  // CheckError when `targets` has no circle grid; InputError when options fail Check().
  CircleGridDetector(const TargetSet& targets, const CircleGridDetectorOptions& options);
  // `gray`: CV_8UC1. A board is reported only when the whole grid was found.
  DetectionResult Detect(const cv::Mat& gray) const;

 private:
  std::vector<Board> boards_;
  // Per board: the id permutations of its grid's symmetries (turns and mirrors).
  std::vector<std::vector<std::vector<int>>> symmetries_;
  CircleGridDetectorOptions options_;
};

}  // namespace rigcal
