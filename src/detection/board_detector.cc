#include "rigcal/detection/board_detector.h"

#include <cctype>
#include <cstdint>
#include <cstdlib>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rigcal/util/error.h"
#include "rigcal/util/option_names.h"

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

uint32_t Big32(const std::vector<uchar>& b, size_t i) {
  return (uint32_t{b[i]} << 24) | (uint32_t{b[i + 1]} << 16) | (uint32_t{b[i + 2]} << 8) | b[i + 3];
}
uint32_t Little32(const std::vector<uchar>& b, size_t i) {
  return (uint32_t{b[i + 3]} << 24) | (uint32_t{b[i + 2]} << 16) | (uint32_t{b[i + 1]} << 8) | b[i];
}

// TIFF: the first IFD's ImageWidth (256) and ImageLength (257).
bool TiffSize(const std::vector<uchar>& b, long long* width, long long* height) {
  const bool little = b[0] == 'I';
  const auto u16 = [&](size_t i) -> uint32_t {
    return little ? (b[i] | (uint32_t{b[i + 1]} << 8)) : ((uint32_t{b[i]} << 8) | b[i + 1]);
  };
  const auto u32 = [&](size_t i) { return little ? Little32(b, i) : Big32(b, i); };
  const size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return false;
  const uint32_t n = u16(ifd);
  *width = *height = 0;
  for (uint32_t k = 0; k < n && ifd + 2 + 12 * (k + 1) <= b.size(); ++k) {
    const size_t e = ifd + 2 + 12 * k;
    const uint32_t tag = u16(e), type = u16(e + 2);
    const uint32_t value = type == 3 ? u16(e + 8) : u32(e + 8);
    if (tag == 256) *width = value;
    if (tag == 257) *height = value;
  }
  return *width > 0 && *height > 0;
}

// PGM / PPM: "P5" or "P6", then width and height as text (with # comments).
bool PnmSize(const std::vector<uchar>& b, long long* width, long long* height) {
  size_t i = 2;
  long long values[2] = {0, 0};
  for (int v = 0; v < 2; ++v) {
    while (i < b.size() && (std::isspace(b[i]) || b[i] == '#')) {
      if (b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
      } else {
        ++i;
      }
    }
    if (i >= b.size() || !std::isdigit(b[i])) return false;
    while (i < b.size() && std::isdigit(b[i]) && values[v] < (1LL << 40)) {
      values[v] = 10 * values[v] + (b[i++] - '0');
    }
  }
  *width = values[0];
  *height = values[1];
  return *width > 0 && *height > 0;
}

// JPEG: the first start-of-frame marker (SOF0..SOF15 but DHT, JPG and DAC).
bool JpegSize(const std::vector<uchar>& b, long long* width, long long* height) {
  size_t i = 2;
  while (i + 9 < b.size()) {
    if (b[i] != 0xFF) return false;
    const uchar marker = b[i + 1];
    if (marker == 0xFF) {
      ++i;
      continue;
    }
    const size_t length = (size_t{b[i + 2]} << 8) | b[i + 3];
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      *height = (b[i + 5] << 8) | b[i + 6];
      *width = (b[i + 7] << 8) | b[i + 8];
      return *width > 0 && *height > 0;
    }
    if (marker == 0xD9 || marker == 0xDA || length < 2) return false;
    i += 2 + length;
  }
  return false;
}

// 16-bit pixels to 8: by the significant bits of the largest value, so that 12-bit data
// (0..4095, as machine-vision cameras store it in 16-bit PNGs) is not divided by 256.
void SixteenToEightBit(const cv::Mat& in, cv::Mat* out) {
  double max_value = 0.0;
  cv::minMaxLoc(in.reshape(1), nullptr, &max_value);
  int bits = 8;
  while (bits < 16 && max_value > (1 << bits) - 1) ++bits;
  in.convertTo(*out, CV_8U, 255.0 / ((1 << bits) - 1));
}

}  // namespace

bool ImageHeaderSize(const std::vector<uchar>& b, long long* width, long long* height) {
  if (b.size() >= 24 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') {
    *width = Big32(b, 16);
    *height = Big32(b, 20);
    return *width > 0 && *height > 0;
  }
  if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) return JpegSize(b, width, height);
  if (b.size() >= 26 && b[0] == 'B' && b[1] == 'M') {
    *width = static_cast<int32_t>(Little32(b, 18));
    *height = std::llabs(static_cast<int32_t>(Little32(b, 22)));
    return *width > 0 && *height > 0;
  }
  if (b.size() >= 3 && b[0] == 'P' && (b[1] == '5' || b[1] == '6' || b[1] == '2' || b[1] == '3')) {
    return PnmSize(b, width, height);
  }
  if (b.size() >= 8 && ((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M'))) {
    return TiffSize(b, width, height);
  }
  return false;
}

void DetectorOptions::Check() const {
  aprilgrid.Check();
  checkerboard.Check();
  charuco.Check();
  circlegrid.Check();
  if (!(max_image_pixels > 0)) {
    throw InputError("", "max_image_pixels",
                     "is " + std::to_string(max_image_pixels) + "; must be > 0");
  }
}

bool ReadGrayImage(const std::string& path, cv::Mat* gray, std::string* problem,
                   long long max_pixels) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *problem = "cannot be opened";
    return false;
  }
  const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
  return DecodeGrayImage(bytes, gray, problem, max_pixels);
}

bool DecodeGrayImage(const std::vector<uchar>& bytes, cv::Mat* gray, std::string* problem,
                     long long max_pixels) {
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
  long long width = 0, height = 0;
  if (ImageHeaderSize(bytes, &width, &height) && width * height > max_pixels) {
    *problem = std::to_string(width) + "x" + std::to_string(height) +
               " pixels, above the limit of " + std::to_string(max_pixels) +
               " (raise it with " + OptionName("DetectorOptions::max_image_pixels") +
               " if the images really are that large)";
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
  if (static_cast<long long>(decoded.cols) * decoded.rows > max_pixels) {
    *problem = std::to_string(decoded.cols) + "x" + std::to_string(decoded.rows) +
               " pixels, above the limit of " + std::to_string(max_pixels) +
               " (raise it with " + OptionName("DetectorOptions::max_image_pixels") +
               " if the images really are that large)";
    return false;
  }
  if (decoded.depth() == CV_16U) SixteenToEightBit(decoded, &decoded);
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
  bool april = false, checker = false, charuco = false, circles = false;
  for (const Board& b : targets.boards()) {
    april = april || b.IsAprilGrid();
    checker = checker || b.IsCheckerboard();
    charuco = charuco || b.IsCharuco();
    circles = circles || b.IsCircleGrid();
  }
  max_image_pixels_ = options.max_image_pixels;
  if (april) aprilgrid_ = std::make_unique<AprilGridDetector>(targets, options.aprilgrid);
  if (checker) checkerboard_ = std::make_unique<CheckerboardDetector>(targets, options.checkerboard);
  if (charuco) charuco_ = std::make_unique<CharucoDetector>(targets, options.charuco);
  if (circles) circlegrid_ = std::make_unique<CircleGridDetector>(targets, options.circlegrid);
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
  auto merge = [&result](DetectionResult more) {
    for (auto& b : more.boards) result.boards.push_back(std::move(b));
    for (auto& w : more.warnings) result.warnings.push_back(std::move(w));
    result.num_tags += more.num_tags;
    result.num_tags_rejected += more.num_tags_rejected;
  };
  if (checkerboard_) merge(checkerboard_->Detect(gray));
  if (charuco_) merge(charuco_->Detect(gray));
  if (circlegrid_) merge(circlegrid_->Detect(gray));
  std::sort(result.boards.begin(), result.boards.end(),
            [](const BoardObservation& a, const BoardObservation& b) { return a.board_id < b.board_id; });
  result.status = result.boards.empty() ? DetectionStatus::kNoBoard : DetectionStatus::kOk;
  return result;
}

DetectionResult BoardDetector::DetectFile(const std::string& path, int expected_width,
                                          int expected_height, cv::Mat* gray_out) {
  cv::Mat gray;
  std::string problem;
  DetectionResult result;
  if (!ReadGrayImage(path, &gray, &problem, max_image_pixels_)) {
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
