// ChArUco board detection: OpenCV's ArUco marker detector finds and identifies the
// markers (cv::aruco::detectMarkers, then refineDetectedMarkers with the board to recover
// missed ones); rigcal then places every chessboard corner next to an identified marker
// and refines it with its own X-junction fit (corner_refinement.h), with its sigma.
//
// Where OpenCV's interpolateCornersCharuco fits one homography per board and refines with
// cornerSubPix, rigcal predicts each corner from the marker(s) beside it (a local
// homography, which lens distortion does not bend), requires the two markers beside an
// inner corner to agree when both are seen, and fits the junction in a window that stays
// inside the white margin between the corner and the markers where it approaches them
// (so that no marker edge enters the fit) and reaches along the edges where it does not.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace cv::aruco {
class CharucoBoard;
class Dictionary;
}  // namespace cv::aruco

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal {

struct CharucoDetectorOptions {
  // Fit window: the parallelogram spanned by +-refine_extent times the vectors to the
  // neighbouring corners (half-diagonal capped at refine_max_radius_px), of which only
  // the cross along the corner's two edges enters the fit, of half-width
  // refine_margin_fraction * (squareLength - markerLength) / (2 squareLength): the white
  // margin between the corner and the markers (CornerRefinementOptions::cross_half_width).
  double refine_extent = 0.4;            // (0, 0.5]
  double refine_margin_fraction = 0.85;  // share of the white margin the window may use, (0, 1]
  double refine_max_radius_px = 7.0;     // >= 2
  double min_sigma_px = 0.02;            // lower bound of sigma_px, > 0
  // Two markers' predictions of one corner may differ by this share of a square's side.
  double max_prediction_disagreement = 0.15;  // (0, 1]
  int min_corners = 4;  // a board with fewer refined corners is not reported, >= 1
  void Check() const;   // InputError (field "charuco.<name>")
};

// Detects the ChArUco boards of a target set (others are ignored). Detect is thread-safe.
class CharucoDetector {
 public:
  // CheckError when `targets` holds no ChArUco board; InputError when options fail Check().
  CharucoDetector(const TargetSet& targets, const CharucoDetectorOptions& options);
  // `gray`: CV_8UC1 (CheckError otherwise). num_tags counts identified markers,
  // num_tags_rejected the corners beside an identified marker that were not reported (the
  // markers beside them disagreed, or the fit failed). OpenCV exceptions become warnings.
  DetectionResult Detect(const cv::Mat& gray) const;

 private:
  std::vector<Board> boards_;
  // Per board, made once: OpenCV's model of it (for refineDetectedMarkers) and its dictionary.
  std::vector<cv::Ptr<cv::aruco::CharucoBoard>> opencv_boards_;
  std::vector<cv::Ptr<cv::aruco::Dictionary>> dictionaries_;
  CharucoDetectorOptions options_;
};

// The first of OpenCV's dictionaries DICT_4X4_50, DICT_5X5_100, DICT_6X6_250, DICT_7X7_1000
// and DICT_ARUCO_ORIGINAL of which `gray` (CV_8UC1) shows at least `min_markers` markers,
// or "" (what a wrongly described ChArUco board's images show instead).
std::string ArucoDictionaryInImage(const cv::Mat& gray, int min_markers = 4);

}  // namespace rigcal
