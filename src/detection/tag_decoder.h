// Private: reading a tag36h11 code from the image inside a quadrilateral.
#pragma once

#include <array>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace rigcal::internal {

struct TagDecodeResult {
  bool ok = false;        // a code was read with an acceptable Hamming distance
  int code_index = -1;    // tag36h11 code (tag id without board offset)
  int hamming = 99;
  int rotation = 0;       // corners[(k + rotation) % 4] is the tag's corner k
  double contrast = 0.0;  // white minus black level, grey levels
  double margin = 0.0;    // mean |bit - threshold| / contrast, in [0, 0.5]
};

// Reads the code inside `corners` (image pixels, in board-front winding:
// negative shoelace area in image coordinates, i.e. the order of the tag's
// corners k = 0..3 up to a cyclic shift). `border_bits` is the width of the
// tag's black border in cells (1 stock, 2 Kalibr). Tries the four cyclic
// shifts. With expected_code >= 0 the corners must already be in the order
// k = 0..3 (only rotation 0 is read) and only that code is accepted, and only
// when it is also the nearest code; otherwise the nearest code is taken. Fails
// when the black border or the white surround do not read as such, the
// contrast is below `min_contrast` or the distance exceeds `max_hamming`.
TagDecodeResult DecodeTag(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners,
                          int border_bits, int max_hamming, double min_contrast,
                          int expected_code = -1);

}  // namespace rigcal::internal
