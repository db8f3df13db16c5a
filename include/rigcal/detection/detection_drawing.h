// Pictures of detections, for checking a detector's output by eye (`rigcal detect --draw`).
#pragma once

#include <opencv2/core.hpp>

#include "rigcal/data/observation.h"

namespace rigcal {

// `gray` (8-bit) as colour with every detected corner circled (green, 3 px radius, at its
// sub-pixel position) and labelled with its corner id (red).
cv::Mat DrawDetections(const cv::Mat& gray, const DetectionResult& result);

}  // namespace rigcal
