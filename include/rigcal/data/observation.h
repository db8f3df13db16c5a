// Observations: what the detectors extract from one image, as plain data.
//
// A BoardObservation holds, for one camera, one frame and one board, the
// detected corners: their ids (board.h conventions), pixel positions and the
// corners' coordinates in the board frame. Pixel positions use OpenCV's
// convention everywhere in rigcal: the centre of pixel (col, row) is at
// (u, v) = (col, row), so the image spans [-0.5, width - 0.5] x [-0.5, height - 0.5].
// (apriltag 3 reports corners +0.5 px off this convention, apriltag issue #121;
// the detectors subtract that offset.)
//
// These structs are what `rigcal detect` writes (observation_io.h) and what
// the estimators read; they carry no OpenCV or apriltag types.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace rigcal {

struct CornerObservation {
  int corner_id = -1;               // board corner id (board.h), unique within the board
  Eigen::Vector2d pixel{0.0, 0.0};  // (u, v), pixels, OpenCV convention (see above)
  Eigen::Vector3d point_in_board{0.0, 0.0, 0.0};  // metres, board frame (z = 0)
  // Standard deviation of the pixel position per axis, pixels (> 0): the
  // statistical error of the sub-pixel fit (image noise propagated through
  // the corner model), floored at DetectorOptions-dependent minima. It does
  // not include lens-model or print errors.
  double sigma_px = 0.1;
};

struct BoardObservation {
  int board_id = 0;  // Board::id()
  // Sorted by corner_id, no duplicates.
  std::vector<CornerObservation> corners;
  // Checkerboards whose rows + cols is even look the same rotated by 180°:
  // the image alone cannot tell corner 0 from the last corner. Such
  // observations are flagged here; ResolveCheckerboardOrientations
  // (checkerboard_detector.h) fixes their ordering across cameras and frames
  // and drops those it cannot resolve.
  bool orientation_ambiguous = false;

  int NumCorners() const { return static_cast<int>(corners.size()); }
};

// Outcome of detecting boards in one image.
enum class DetectionStatus {
  kOk,              // at least one board observed
  kNoBoard,         // image read, no board found
  kImageUnreadable, // zero bytes, truncated, not an image, or wrong size for its camera
};

// "ok", "no board", "unreadable image".
const char* DetectionStatusName(DetectionStatus status);

struct DetectionResult {
  DetectionStatus status = DetectionStatus::kNoBoard;
  std::vector<BoardObservation> boards;  // one per board seen, sorted by board_id
  // Human-readable notes that do not stop detection, e.g. rejected tag ids,
  // an ambiguous checkerboard orientation, or why an image is unreadable.
  std::vector<std::string> warnings;
  // AprilGrid statistics (zero for checkerboards): tags accepted, tags
  // rejected (id not on the board, duplicate, or inconsistent with the
  // board's homography), tags found by grid prediction rather than by the
  // quad detector.
  int num_tags = 0;
  int num_tags_rejected = 0;
  int num_tags_predicted = 0;

  int NumCorners() const;
};

// One image's detections with where they came from (a dataset frame).
struct FrameObservations {
  std::string frame_id;  // Dataset frame id (file stem or number)
  DetectionResult result;
};

// All observations of one camera, as written to / read from one CSV file.
struct CameraObservations {
  std::string camera_name;  // e.g. "cam0" or "left"
  int width = 0;            // image size, pixels (0 when unknown)
  int height = 0;
  std::vector<FrameObservations> frames;  // sorted by frame id (NaturalLess)
};

}  // namespace rigcal
