#include "tag_decoder.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "homography.h"
#include "tag_family.h"

namespace rigcal::internal {
namespace {

// Bilinear grey level at (u, v) (OpenCV convention); -1 outside the image.
double Sample(const cv::Mat& gray, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y();
  if (!(x >= 0.0 && y >= 0.0 && x <= gray.cols - 1.001 && y <= gray.rows - 1.001)) return -1.0;
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const double fx = x - ix, fy = y - iy;
  const uint8_t* r0 = gray.ptr<uint8_t>(iy);
  const uint8_t* r1 = gray.ptr<uint8_t>(iy + 1);
  return (1 - fy) * ((1 - fx) * r0[ix] + fx * r0[ix + 1]) + fy * ((1 - fx) * r1[ix] + fx * r1[ix + 1]);
}

// Mean of 5 samples around the centre of a cell (cell units c = (cx, cy)
// measured from the tag's printed top-left, y down, `width` cells across).
double SampleCell(const cv::Mat& gray, const Homography& h, double cx, double cy, double width) {
  static const double kOffsets[5][2] = {{0, 0}, {-0.2, -0.2}, {0.2, -0.2}, {-0.2, 0.2}, {0.2, 0.2}};
  double sum = 0.0;
  int n = 0;
  for (const auto& o : kOffsets) {
    // Tag-local (x right, y up) in [0, 1]^2 from printed cell coordinates.
    const Eigen::Vector2d local((cx + o[0]) / width, 1.0 - (cy + o[1]) / width);
    const double v = Sample(gray, Apply(h, local));
    if (v < 0) return -1.0;
    sum += v;
    ++n;
  }
  return sum / n;
}

// The grey levels of a tag's cells, printed orientation, and the levels that tell black from
// white: its border cells and samples just outside the square.
struct TagCells {
  int w = 0;                 // cells across the black square
  std::vector<double> cell;  // cell[row * w + col]
  std::vector<double> black, white;
};

// Samples every cell once with corners[0] as the tag's corner 0 (the other rotations permute
// the cells). False when the homography fails or a cell or too little of the surround is
// off the image.
bool SampleTagCells(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners,
                    int border_bits, TagCells* t) {
  const int w = 6 + 2 * border_bits;
  const double width = w;
  static const std::vector<Eigen::Vector2d> kUnit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Eigen::Vector2d> image_pts(corners.begin(), corners.end());
  Homography h;
  if (!FitHomography(kUnit, image_pts, &h)) return false;
  t->w = w;
  t->cell.assign(w * w, -1.0);
  for (int j = 0; j < w; ++j) {
    for (int i = 0; i < w; ++i) {
      const bool border = std::min({i, j, w - 1 - i, w - 1 - j}) < border_bits;
      const double v = SampleCell(gray, h, i + 0.5, j + 0.5, width);
      if (v < 0) return false;
      t->cell[j * w + i] = v;
      if (border) t->black.push_back(v);
    }
  }
  // White level: just outside the square, away from its corners (the Kalibr
  // grid's corner squares sit there).
  for (int i = 2; i < w - 2; ++i) {
    const double pos[4][2] = {{i + 0.5, -0.6}, {i + 0.5, width + 0.6}, {-0.6, i + 0.5},
                              {width + 0.6, i + 0.5}};
    for (const auto& q : pos) {
      const double v = SampleCell(gray, h, q[0], q[1], width);
      if (v >= 0) t->white.push_back(v);  // may be off the image near its edge
    }
  }
  return t->white.size() >= 4;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The data cells sharpened against blur (as apriltag 3's decode_sharpening): on small tags a
// lone cell takes much of its neighbours' level.
std::vector<double> SharpenedCells(const TagCells& t, int border_bits) {
  constexpr double kSharpening = 0.25;
  const int w = t.w;
  const std::vector<double>& cell = t.cell;
  std::vector<double> sharp(cell);
  for (int j = border_bits; j < w - border_bits; ++j) {
    for (int i = border_bits; i < w - border_bits; ++i) {
      const double lap = 4 * cell[j * w + i] - cell[j * w + i - 1] - cell[j * w + i + 1] -
                         cell[(j - 1) * w + i] - cell[(j + 1) * w + i];
      sharp[j * w + i] = cell[j * w + i] + kSharpening * lap;
    }
  }
  return sharp;
}

// The code word read in the frame whose corner 0 is corners[rotation], and its mean margin
// from the threshold per bit, in units of the contrast.
uint64_t ReadWord(const Tag36h11Codes& codes, const std::vector<double>& sharp, int w,
                  int border_bits, int rotation, double threshold, double contrast,
                  double* margin_out) {
  uint64_t word = 0;
  double margin = 0.0;
  for (int b = 0; b < codes.NumBits(); ++b) {
    // Cell (i, j) of the frame whose corner 0 is corners[rotation]; each
    // quarter turn maps (i, j) to (j, w - 1 - i) of the previous frame.
    int i = codes.BitX(b) + border_bits, j = codes.BitY(b) + border_bits;
    for (int r = 0; r < rotation; ++r) {
      const int ni = j, nj = w - 1 - i;
      i = ni;
      j = nj;
    }
    const double v = sharp[j * w + i];
    word = (word << 1) | (v > threshold ? 1u : 0u);
    margin += std::abs(v - threshold);
  }
  *margin_out = margin / (codes.NumBits() * contrast);
  return word;
}

}  // namespace

TagDecodeResult DecodeTag(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners,
                          int border_bits, int max_hamming, double min_contrast,
                          int expected_code) {
  const Tag36h11Codes& codes = Tag36h11Codes::Get();
  TagDecodeResult best;
  TagCells t;
  if (!SampleTagCells(gray, corners, border_bits, &t)) return best;
  const double black_level = Median(t.black), white_level = Median(t.white);
  const double contrast = white_level - black_level;
  if (contrast < min_contrast) return best;
  const double threshold = 0.5 * (black_level + white_level);
  // The border must read black and the surround white (a few misreads from
  // blur near the corners are tolerated).
  int bad = 0;
  for (double v : t.black) bad += v > threshold;
  for (double v : t.white) bad += v < threshold;
  if (bad > static_cast<int>(0.1 * (t.black.size() + t.white.size()))) return best;

  const std::vector<double> sharp = SharpenedCells(t, border_bits);
  const int num_rotations = expected_code >= 0 ? 1 : 4;
  uint64_t words[4];
  double margins[4];
  for (int rotation = 0; rotation < num_rotations; ++rotation) {
    words[rotation] = ReadWord(codes, sharp, t.w, border_bits, rotation, threshold, contrast,
                               &margins[rotation]);
  }
  auto take = [&](int rotation, int id, int hamming) {
    best.code_index = id;
    best.hamming = hamming;
    best.rotation = rotation;
    best.contrast = contrast;
    best.margin = margins[rotation];
  };
  // tag36h11's codes are >= 11 bits apart, also turned by any quarter turn:
  // a code within Tag36h11Codes::kUniqueRadius (5) bits of a word is its
  // nearest, and no other rotation of the word comes as near to any code.
  if (expected_code < 0) {
    for (int rotation = 0; rotation < num_rotations; ++rotation) {
      const int id = codes.Find(words[rotation]);
      if (id >= 0) {
        take(rotation, id, 0);
        best.ok = 0 <= max_hamming;
        return best;
      }
    }
  }
  for (int rotation = 0; rotation < num_rotations; ++rotation) {
    int id = -1, hamming = 99;
    if (expected_code >= 0) {
      hamming = Tag36h11Codes::Hamming(words[rotation], codes.Code(expected_code));
      if (hamming > Tag36h11Codes::kUniqueRadius) {
        int nearest = -1, nearest_hamming = 99;
        codes.Nearest(words[rotation], &nearest, &nearest_hamming);
        if (nearest_hamming != hamming) continue;  // another code is nearer
      }
      id = expected_code;
    } else {
      codes.Nearest(words[rotation], &id, &hamming);
    }
    if (hamming < best.hamming) take(rotation, id, hamming);
    if (best.hamming <= Tag36h11Codes::kUniqueRadius) break;
  }
  best.ok = best.code_index >= 0 && best.hamming <= max_hamming;
  return best;
}

}  // namespace rigcal::internal
