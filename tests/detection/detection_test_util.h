// Helpers for the detection tests: ground truth of rendered datasets and
// recall / error statistics against it.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal::testing {

// Path of a rendered test set, or "" when missing.
std::string TestImagesDir(const std::string& name);
// ../shared/data/<name>, or "" when missing.
std::string SharedDataDir(const std::string& name);

// groundtruth/corners.csv of a rendered dataset:
// (timestamp, camera index) -> corner id -> true pixel.
using CornerTruth = std::map<std::pair<std::string, int>, std::map<int, Eigen::Vector2d>>;
CornerTruth ReadCornerTruth(const std::string& path);

struct MatchStats {
  long expected = 0;  // corners of fully visible tags (AprilGrid) or of fully visible boards
  long found = 0;     // of those, detected
  long wrong = 0;     // detections > 3 px from the truth of their id, or ids not visible
  long matched = 0;   // detections compared with the truth (within 3 px)
  double sum_sq = 0.0;
  double Recall() const { return expected ? static_cast<double>(found) / expected : 1.0; }
  double Rms() const;
  void Add(const MatchStats& o);
  std::string ToString() const;
};

// Compares one image's detections with its truth. A tag counts as fully
// visible when all four of its corners are in `truth`; a checkerboard when
// all its corners are.
MatchStats Match(const TargetSet& targets, const std::map<int, Eigen::Vector2d>& truth,
                 const DetectionResult& result);

// OpenCV's own ChArUco corners of `board` in `gray`, by corner id (the same ids as rigcal's):
// cv::aruco::detectMarkers, then interpolateCornersCharuco (local homographies and
// cornerSubPix; no camera model). OpenCV 4.6 shifts its refined corners by +0.5 px in x
// and y (it moves the start of cornerSubPix by -0.5 px and the result back by +0.5;
// opencv_contrib #3024, undone upstream in opencv #28380): `unshift` takes that half pixel
// off again.
std::map<int, Eigen::Vector2d> OpenCvCharucoCorners(const Board& board, const cv::Mat& gray,
                                                    bool unshift);

}  // namespace rigcal::testing
