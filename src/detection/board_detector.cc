#include "rigcal/detection/board_detector.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

bool EndsWithPngIend(const std::vector<uchar>& bytes) {
  static const uchar kIend[] = {'I', 'E', 'N', 'D'};
  if (bytes.size() < 12) return false;
  return std::equal(kIend, kIend + 4, bytes.end() - 8);
}

bool EndsWithJpegEoi(const std::vector<uchar>& bytes) {
  // The end-of-image marker FF D9, allowing trailing padding.
  size_t n = bytes.size();
  while (n > 2 && (bytes[n - 1] == 0x00 || bytes[n - 1] == 0xFF) && !(bytes[n - 2] == 0xFF && bytes[n - 1] == 0xD9)) --n;
  return n >= 2 && bytes[n - 2] == 0xFF && bytes[n - 1] == 0xD9;
}

}  // namespace

void DetectorOptions::Check() const {
  aprilgrid.Check();
  checkerboard.Check();
}

bool ReadGrayImage(const std::string& path, cv::Mat* gray, std::string* problem) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *problem = "cannot be opened";
    return false;
  }
  const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
  return DecodeGrayImage(bytes, gray, problem);
}

bool DecodeGrayImage(const std::vector<uchar>& bytes, cv::Mat* gray, std::string* problem) {
  if (bytes.empty()) {
    *problem = "file is empty (0 bytes)";
    return false;
  }
  const bool png = bytes.size() >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
  const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (png && !EndsWithPngIend(bytes)) {
    *problem = "truncated PNG (no IEND chunk at the end)";
    return false;
  }
  if (jpeg && !EndsWithJpegEoi(bytes)) {
    *problem = "truncated JPEG (no end-of-image marker)";
    return false;
  }
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) {
    *problem = "not a decodable image";
    return false;
  }
  if (decoded.depth() == CV_16U) decoded.convertTo(decoded, CV_8U, 1.0 / 256.0);
  if (decoded.depth() != CV_8U) {
    *problem = "unsupported pixel type (expected 8- or 16-bit)";
    return false;
  }
  if (decoded.channels() == 3) {
    cv::cvtColor(decoded, *gray, cv::COLOR_BGR2GRAY);
  } else if (decoded.channels() == 4) {
    cv::cvtColor(decoded, *gray, cv::COLOR_BGRA2GRAY);
  } else if (decoded.channels() == 1) {
    *gray = decoded;
  } else {
    *problem = "unsupported number of channels";
    return false;
  }
  return true;
}

BoardDetector::BoardDetector(const TargetSet& targets, const DetectorOptions& options) {
  options.Check();
  RIGCAL_CHECK(!targets.empty()) << "BoardDetector needs at least one board";
  bool april = false, checker = false;
  for (const Board& b : targets.boards()) {
    april = april || b.IsAprilGrid();
    checker = checker || b.IsCheckerboard();
  }
  if (april) aprilgrid_ = std::make_unique<AprilGridDetector>(targets, options.aprilgrid);
  if (checker) checkerboard_ = std::make_unique<CheckerboardDetector>(targets, options.checkerboard);
}

BoardDetector::~BoardDetector() = default;
BoardDetector::BoardDetector(BoardDetector&&) noexcept = default;
BoardDetector& BoardDetector::operator=(BoardDetector&&) noexcept = default;

DetectionResult BoardDetector::Detect(const cv::Mat& image) {
  cv::Mat gray = image;
  if (image.type() == CV_8UC3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "BoardDetector needs an 8-bit grey or BGR image";
  DetectionResult result;
  if (aprilgrid_) result = aprilgrid_->Detect(gray);
  if (checkerboard_) {
    DetectionResult c = checkerboard_->Detect(gray);
    for (auto& b : c.boards) result.boards.push_back(std::move(b));
    for (auto& w : c.warnings) result.warnings.push_back(std::move(w));
    std::sort(result.boards.begin(), result.boards.end(),
              [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
  }
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

DetectionResult BoardDetector::DetectFile(const std::string& path, int expected_width,
                                          int expected_height, cv::Mat* gray_out) {
  cv::Mat gray;
  std::string problem;
  DetectionResult result;
  if (!ReadGrayImage(path, &gray, &problem)) {
    result.status = DetectionStatus::kImageUnreadable;
    result.warnings.push_back(problem);
    return result;
  }
  if (expected_width > 0 && expected_height > 0 &&
      (gray.cols != expected_width || gray.rows != expected_height)) {
    result.status = DetectionStatus::kImageUnreadable;
    result.warnings.push_back("wrong size " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                              " (the camera's other images are " + std::to_string(expected_width) + "x" +
                              std::to_string(expected_height) + ")");
    return result;
  }
  if (gray_out != nullptr) *gray_out = gray;
  return Detect(gray);
}

}  // namespace rigcal
