// One entry point for all boards of a target set: reads an image file (or
// takes an image), runs the detector of each board type in the set, and
// reports unreadable images as a status instead of an exception.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "rigcal/board/board.h"
#include "rigcal/detection/aprilgrid_detector.h"
#include "rigcal/detection/charuco_detector.h"
#include "rigcal/detection/checkerboard_detector.h"
#include "rigcal/detection/circlegrid_detector.h"
#include "rigcal/data/observation.h"

namespace rigcal {

// Images larger than this (width x height, read from the file's header before any
// decoding) are not decoded: a 400 KB PNG can claim 20000 x 20000 pixels.
constexpr long long kDefaultMaxImagePixels = 50000000;

struct DetectorOptions {
  AprilGridDetectorOptions aprilgrid;
  CheckerboardDetectorOptions checkerboard;
  CharucoDetectorOptions charuco;
  CircleGridDetectorOptions circlegrid;
  long long max_image_pixels = kDefaultMaxImagePixels;  // > 0
  void Check() const;  // every detector's Check(), and max_image_pixels > 0
};

// Width and height from an image file's header (PNG, JPEG, BMP, PGM/PPM, TIFF) without
// decoding it; false when the header is not one of these or is damaged.
bool ImageHeaderSize(const std::vector<unsigned char>& bytes, long long* width,
                     long long* height);

// Reads `path` as an 8-bit grey image (colour is converted). Returns false
// and says why in `*problem` (e.g. "file is empty", "not a decodable image",
// "truncated PNG (no IEND chunk)", "truncated JPEG (no end-of-image marker)",
// "20000x20000 pixels, above the limit ...") for unreadable files. Never throws
// for file content. 16-bit images are scaled by their real bit depth: the
// significant bits of the largest value (12-bit data stored in 16-bit PNGs, as
// machine-vision cameras write them, maps 4095 to 255).
bool ReadGrayImage(const std::string& path, cv::Mat* gray, std::string* problem,
                   long long max_pixels = kDefaultMaxImagePixels);
// The same for the bytes of an image file (what ReadGrayImage does after reading it).
bool DecodeGrayImage(const std::vector<unsigned char>& bytes, cv::Mat* gray, std::string* problem,
                     long long max_pixels = kDefaultMaxImagePixels);

// Not thread-safe (holds apriltag state): one per thread.
class BoardDetector {
 public:
  // Throws InputError when options fail Check(); CheckError for an empty target set.
  BoardDetector(const TargetSet& targets, const DetectorOptions& options);
  ~BoardDetector();
  BoardDetector(BoardDetector&&) noexcept;
  BoardDetector& operator=(BoardDetector&&) noexcept;

  // `image`: 8-bit grey or BGR. Results of all boards, sorted by board id.
  DetectionResult Detect(const cv::Mat& image);

  // Reads and detects. Status kImageUnreadable (with the reason as the only
  // warning) when ReadGrayImage fails or, with expected_width/height > 0,
  // when the image has another size.
  DetectionResult DetectFile(const std::string& path, int expected_width = 0, int expected_height = 0,
                             cv::Mat* gray_out = nullptr);

 private:
  std::unique_ptr<AprilGridDetector> aprilgrid_;
  std::unique_ptr<CheckerboardDetector> checkerboard_;
  std::unique_ptr<CharucoDetector> charuco_;
  std::unique_ptr<CircleGridDetector> circlegrid_;
  long long max_image_pixels_ = kDefaultMaxImagePixels;
};

}  // namespace rigcal
