#include "tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "rigcal/util/error.h"

namespace rigcal::internal {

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
