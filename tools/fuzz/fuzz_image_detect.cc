// The image-to-observations path on arbitrary file bytes: DecodeGrayImage
// (what ReadGrayImage does with a file's bytes: cv::imdecode and the checks
// around it), then BoardDetector::Detect. The first byte picks the target, by its value
// modulo 4: 0 an AprilGrid 6x6 (Kalibr), 1 a 9x6 checkerboard, 2 a 9x7 ChArUco board
// (DICT_4X4_50), 3 an asymmetric 6x11 circle grid. Nothing may throw
// (unreadable bytes are a `false` from DecodeGrayImage), and every
// observation must satisfy observation.h's invariants.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "rigcal/board/board.h"
#include "rigcal/detection/board_detector.h"

namespace {

// Images above this are skipped (the run's memory limit, not a property of rigcal:
// OpenCV itself refuses more than 2^30 pixels).
constexpr double kMaxPixels = 2e6;

struct Detectors {
  std::vector<rigcal::TargetSet> targets;
  std::vector<std::unique_ptr<rigcal::BoardDetector>> detectors;
};

Detectors& GetDetectors() {
  static Detectors* d = [] {
    auto* out = new Detectors;
    rigcal::AprilGridParams a;
    a.tag_rows = a.tag_cols = 6;
    a.tag_size = 0.088;
    a.tag_spacing = 0.3;
    rigcal::CheckerboardParams c;
    c.rows = 6;
    c.cols = 9;
    rigcal::CharucoParams ch;
    ch.squares_x = 9;
    ch.squares_y = 7;
    ch.dictionary = "DICT_4X4_50";
    rigcal::CircleGridParams g;
    g.rows = 11;
    g.cols = 6;
    g.spacing = 0.025;
    g.asymmetric = true;
    out->targets = {rigcal::TargetSet({rigcal::MakeAprilGrid(a)}),
                    rigcal::TargetSet({rigcal::MakeCheckerboard(c)}),
                    rigcal::TargetSet({rigcal::MakeCharucoBoard(ch)}),
                    rigcal::TargetSet({rigcal::MakeCircleGrid(g)})};
    for (const rigcal::TargetSet& t : out->targets) {
      out->detectors.push_back(std::make_unique<rigcal::BoardDetector>(t, rigcal::DetectorOptions()));
    }
    return out;
  }();
  return *d;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::setNumThreads(1);
  GetDetectors();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const int which = data[0] % 4;
  const std::vector<unsigned char> bytes(data + 1, data + size);
  cv::Mat gray;
  std::string problem;
  if (!rigcal::DecodeGrayImage(bytes, &gray, &problem)) return 0;
  if (static_cast<double>(gray.total()) > kMaxPixels) return 0;
  if (gray.type() != CV_8UC1) std::abort();
  Detectors& d = GetDetectors();
  const rigcal::TargetSet& targets = d.targets[which];
  const rigcal::DetectionResult r = d.detectors[which]->Detect(gray);
  if ((r.status == rigcal::DetectionStatus::kOk) != !r.boards.empty()) std::abort();
  for (const rigcal::BoardObservation& b : r.boards) {
    if (b.corners.empty()) std::abort();
    const rigcal::Board& board = targets.board(0);
    if (b.board_id != board.id()) std::abort();
    for (size_t i = 0; i < b.corners.size(); ++i) {
      const rigcal::CornerObservation& c = b.corners[i];
      if (i > 0 && !(b.corners[i - 1].corner_id < c.corner_id)) std::abort();
      if (!board.HasCorner(c.corner_id)) std::abort();
      if ((board.CornerPoint(c.corner_id) - c.point_in_board).norm() > 1e-12) std::abort();
      if (!c.pixel.allFinite() || !(c.sigma_px > 0.0) || !std::isfinite(c.sigma_px)) std::abort();
      // Inside the image, give or take the sub-pixel refinement's reach.
      if (c.pixel.x() < -2.0 || c.pixel.y() < -2.0 || c.pixel.x() > gray.cols + 1.0 ||
          c.pixel.y() > gray.rows + 1.0) {
        std::abort();
      }
    }
  }
  return 0;
}
