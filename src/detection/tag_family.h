// Private: RAII ownership of apriltag 3's C objects (apriltag_family_t,
// apriltag_detector_t). The code book is rigcal/board/tag36h11.h.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "rigcal/board/tag36h11.h"

struct apriltag_family;
struct apriltag_detector;

namespace rigcal::internal {

// Owns one apriltag detector with its own tag36h11 family (apriltag requires
// one family instance per detector). `border_bits` = 1 is the stock family;
// 2 widens the black border by one bit (the tags of Kalibr's AprilGrid).
// Not thread-safe: use one instance per thread.
class ApriltagDetector {
 public:
  struct Detection {
    int id = -1;
    int hamming = 0;
    double decision_margin = 0.0;
    // Corners in OpenCV's pixel convention (apriltag's +0.5 px removed),
    // in apriltag's order: printed bottom-left, bottom-right, top-right,
    // top-left (= AprilGrid corner order k = 0..3).
    double corners[4][2];
  };

  ApriltagDetector(int border_bits, float quad_decimate, int max_hamming);
  ~ApriltagDetector();
  ApriltagDetector(const ApriltagDetector&) = delete;
  ApriltagDetector& operator=(const ApriltagDetector&) = delete;

  // `gray`: 8-bit, row-major with `stride` bytes per row.
  std::vector<Detection> Detect(const uint8_t* gray, int width, int height, int stride);

 private:
  struct FamilyDeleter {
    void operator()(apriltag_family* family) const;
  };
  struct DetectorDeleter {
    void operator()(apriltag_detector* detector) const;
  };
  // Destruction order matters: the detector (declared last) goes first.
  std::unique_ptr<apriltag_family, FamilyDeleter> family_;
  std::unique_ptr<apriltag_detector, DetectorDeleter> detector_;
};

}  // namespace rigcal::internal
