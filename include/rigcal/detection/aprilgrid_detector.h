// AprilGrid detection: Kalibr's printed AprilGrid (tag36h11 with a 2-bit
// black border and black corner squares between the tags) and plain grids of
// stock 1-bit-border tag36h11 tags.
//
// Pipeline, per image:
//  1. Seeds. Kalibr grid: black regions from a min/max tile threshold, eroded
//     by one pixel so that the corner squares (which touch the tags only at
//     points) come apart from the tags; convex four-sided contours are read as
//     tag36h11 codes with the border widened to 2 cells. 1-bit grid: the
//     apriltag 3 library with its stock tag36h11 family. Either may be
//     forced (SeedSource) for comparison.
//  2. Tags whose id is on no board are rejected; per board, seeds that do not
//     agree with the board's homography (RANSAC over tags) are rejected, as
//     are duplicate ids.
//  3. Grid growth. From the accepted tags, local homographies predict every
//     other tag; each prediction is refined at its corners and accepted only
//     if it decodes as the expected id (and that id is the nearest code).
//  4. Sub-pixel refinement of every corner (corner_refinement.h): an
//     X-junction fit on the Kalibr grid (each tag corner touches a corner
//     square); on the 1-bit grid an L-corner fit, then edge fits of each
//     tag's four sides intersected at the corners (no L-corner model is
//     unbiased). Corners whose fit fails are dropped; corners that disagree
//     with a local homography of their surroundings are dropped.
// Corner ids, board points and pixel convention as in observation.h / board.h.
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal {

enum class SeedSource {
  kAuto,      // contours for 2-bit borders, apriltag for 1-bit borders
  kContours,  // rigcal's quad finder (corner squares separated) + decoder
  kApriltag,  // the apriltag 3 library (family widened for border_bits 2)
};

struct AprilGridDetectorOptions {
  // Width of each tag's black border in cells: 0 takes each board's
  // AprilGridParams::tag_border_bits (target.yaml tagBorderBits, default 2);
  // 2 forces Kalibr's printed AprilGrid (with corner squares), 1 grids of
  // stock tag36h11 tags.
  int border_bits = 0;
  SeedSource seeds = SeedSource::kAuto;
  // Maximum Hamming distance of a seed tag's code (0..3); apriltag's default is 2.
  int max_seed_hamming = 2;
  // Maximum Hamming distance when verifying a tag predicted from the grid
  // (0..5); the expected id must also be the nearest code.
  int max_predicted_hamming = 4;
  bool grid_prediction = true;  // step 3
  bool refine_corners = true;   // step 4 (off: quad / apriltag corners as they come)
  // 1-bit grid, with refine_corners: the corners from edge fits of the tags'
  // sides (RefineQuadByEdges) rather than the L-corner fit alone.
  bool edge_refinement = true;
  double min_tag_size_px = 10.0;  // tags with a shorter side are not looked for, pixels, >= 4
  double min_contrast = 15.0;     // grey levels between a tag's border and its surround, >= 1
  // A corner is dropped when it is further than
  //   max(homography_tolerance_px, homography_tolerance_rel * tag side)
  // from where its neighbouring tags' homography puts it (pixels, > 0; ratio in (0, 1]).
  double homography_tolerance_px = 1.5;
  double homography_tolerance_rel = 0.06;
  // Corner-fit window: the parallelogram spanned by +-refine_radius_rel times
  // the tag's two edges at the corner (corner_refinement.h), in (0, 0.5].
  // The Kalibr border is 0.2 of the side, the stock border 0.125; a larger
  // window sees data bits. 0 picks 0.18 (border 2) or 0.11 (border 1).
  double refine_radius_rel = 0.0;
  // Lower bound of a corner's sigma_px (pixels, > 0): the fit's own
  // statistical error ignores print and model errors.
  double min_sigma_px = 0.02;
  // apriltag's quad_decimate for SeedSource::kApriltag (>= 1).
  double apriltag_decimate = 2.0;

  // Throws InputError (field "aprilgrid.<name>") naming the value and the constraint.
  void Check() const;
};

// Detects every AprilGrid of a target set in 8-bit grey images. Holds
// apriltag state: Detect is not thread-safe; use one detector per thread.
class AprilGridDetector {
 public:
  // `targets` must hold at least one AprilGrid (CheckError otherwise);
  // checkerboards in it are ignored. Throws InputError when options fail Check().
  AprilGridDetector(const TargetSet& targets, const AprilGridDetectorOptions& options);
  ~AprilGridDetector();
  AprilGridDetector(AprilGridDetector&&) noexcept;
  AprilGridDetector& operator=(AprilGridDetector&&) noexcept;

  // `gray`: CV_8UC1 (CheckError otherwise). Status kOk when any board has
  // corners; boards sorted by id.
  DetectionResult Detect(const cv::Mat& gray);

  const AprilGridDetectorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigcal
