#include "tag_family.h"

#include <algorithm>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "rigcal/util/error.h"

namespace rigcal::internal {

const Tag36h11Codes& Tag36h11Codes::Get() {
  static const Tag36h11Codes codes;
  return codes;
}

Tag36h11Codes::Tag36h11Codes() {
  apriltag_family_t* family = tag36h11_create();
  RIGCAL_CHECK(family != nullptr);
  codes_.assign(family->codes, family->codes + family->ncodes);
  // Stock layout: 8 cells at the border (1-bit border), data at 1..6.
  const int border = (static_cast<int>(family->width_at_border) - 6) / 2;
  for (uint32_t i = 0; i < family->nbits; ++i) {
    bit_x_.push_back(static_cast<int>(family->bit_x[i]) - border);
    bit_y_.push_back(static_cast<int>(family->bit_y[i]) - border);
  }
  tag36h11_destroy(family);
  RIGCAL_CHECK_EQ(NumBits(), 36);
  for (int i = 0; i < NumCodes(); ++i) sorted_.emplace_back(codes_[i], i);
  std::sort(sorted_.begin(), sorted_.end());
}

void Tag36h11Codes::Nearest(uint64_t word, int* id, int* hamming) const {
  int best = -1, best_d = 1000;
  for (int i = 0; i < NumCodes(); ++i) {
    const int d = Hamming(word, codes_[i]);
    if (d < best_d) {
      best_d = d;
      best = i;
      if (d <= kUniqueRadius) break;  // no other code is as near
    }
  }
  *id = best;
  *hamming = best_d;
}

int Tag36h11Codes::Find(uint64_t word) const {
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(word, -1));
  return it != sorted_.end() && it->first == word ? it->second : -1;
}

void ApriltagDetector::FamilyDeleter::operator()(apriltag_family* family) const {
  tag36h11_destroy(family);
}

void ApriltagDetector::DetectorDeleter::operator()(apriltag_detector* detector) const {
  apriltag_detector_destroy(detector);  // also releases the family's decode tables
}

ApriltagDetector::ApriltagDetector(int border_bits, float quad_decimate, int max_hamming) {
  RIGCAL_CHECK(border_bits == 1 || border_bits == 2) << border_bits;
  family_.reset(tag36h11_create());
  RIGCAL_CHECK(family_ != nullptr);
  if (border_bits == 2) {
    // Widen the black border by one cell on every side: the data bits move
    // one cell inwards, the tag grows from 8 to 10 cells at its border.
    family_->width_at_border += 2;
    family_->total_width += 2;
    for (uint32_t i = 0; i < family_->nbits; ++i) {
      family_->bit_x[i] += 1;
      family_->bit_y[i] += 1;
    }
  }
  detector_.reset(apriltag_detector_create());
  RIGCAL_CHECK(detector_ != nullptr);
  detector_->nthreads = 1;
  detector_->quad_decimate = quad_decimate;
  detector_->refine_edges = true;
  apriltag_detector_add_family_bits(detector_.get(), family_.get(), max_hamming);
}

ApriltagDetector::~ApriltagDetector() {
  detector_.reset();
  family_.reset();
}

std::vector<ApriltagDetector::Detection> ApriltagDetector::Detect(const uint8_t* gray, int width,
                                                                   int height, int stride) {
  image_u8_t image{width, height, stride, const_cast<uint8_t*>(gray)};
  zarray_t* detections = apriltag_detector_detect(detector_.get(), &image);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    Detection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    for (int k = 0; k < 4; ++k) {
      // apriltag's pixel (i, j) spans [i, i+1): its coordinates are +0.5 px
      // from OpenCV's (apriltag issue #121).
      d.corners[k][0] = det->p[k][0] - 0.5;
      d.corners[k][1] = det->p[k][1] - 0.5;
    }
    out.push_back(d);
  }
  apriltag_detections_destroy(detections);
  return out;
}

}  // namespace rigcal::internal
