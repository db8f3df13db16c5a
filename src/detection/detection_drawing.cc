#include "rigcal/detection/detection_drawing.h"

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace rigcal {

cv::Mat DrawDetections(const cv::Mat& gray, const DetectionResult& result) {
  cv::Mat image;
  cv::cvtColor(gray, image, cv::COLOR_GRAY2BGR);
  constexpr int kShift = 4;  // sub-pixel circle centres: coordinates in 1/16 px
  for (const BoardObservation& board : result.boards) {
    for (const CornerObservation& c : board.corners) {
      const cv::Point p(static_cast<int>(std::lround(c.pixel.x() * (1 << kShift))),
                        static_cast<int>(std::lround(c.pixel.y() * (1 << kShift))));
      cv::circle(image, p, 3 << kShift, cv::Scalar(0, 200, 0), 1, cv::LINE_AA, kShift);
      cv::putText(image, std::to_string(c.corner_id),
                  cv::Point(static_cast<int>(c.pixel.x()) + 3, static_cast<int>(c.pixel.y()) - 3),
                  cv::FONT_HERSHEY_PLAIN, 0.6, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
  }
  return image;
}

}  // namespace rigcal
