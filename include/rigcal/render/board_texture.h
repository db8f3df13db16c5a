// Printed appearance of a planar board: its albedo as a rectilinear grid of
// constant-albedo cells in the board frame (metres, z = 0, see board/board.h).
// Every printed edge of an AprilGrid or checkerboard is axis-aligned in the
// board frame, so the grid represents the printed sheet exactly and the
// renderer can integrate it exactly over a pixel footprint.
//
// Printed layouts (BoardFlavour):
//  - kKalibr (AprilGrid): Kalibr's kalibr_create_target_pdf. Each tag is the
//    tag36h11 code (6x6 data bits, white = 1) inside a 2-bit black border, so
//    a bit is tag_size / 10. Viewed with the board upright (tag 0 at the
//    bottom-left), every tag reads as apriltag's canonical image of its id
//    (apriltag_to_image(): bit row 0 at the top); checked on the real EuRoC
//    image of the EuRoC calibration sequence. Black squares of edge tag_spacing * tag_size fill
//    the gaps at every tag corner, including the board's outer corners.
//  - kAprilTag (AprilGrid): the standard tag36h11 layout that stock apriltag 3
//    detects: 1-bit black border (a bit is tag_size / 8), no corner squares.
//  - ChArUco: OpenCV 4.6's CharucoBoard::draw: squares alternate from a black one at
//    the top-left, and every white square holds its marker centred, a one-bit black
//    border around the dictionary's data bits.
//  - Circle grid: black discs of the grid's diameter on white (BoardTexture::discs).
//  - Checkerboard (either flavour): squares of col_spacing x row_spacing whose
//    corners are exactly the Board's inner corners; the square whose
//    bottom-left corner is corner 0 is black; one row/column of squares lies
//    outside the inner corners on every side (so cols+1 x rows+1 squares).
// Around the pattern the sheet is white for `margin` metres; outside the
// sheet there is no board. Discs (circle grids) are the only edges that are not
// axis-aligned; coverage.h integrates them exactly too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcal/board/board.h"

namespace rigcal {

enum class BoardFlavour { kKalibr, kAprilTag };

// "kalibr" or "apriltag" (scene file values).
const char* BoardFlavourName(BoardFlavour flavour);

// The 6x6 tag36h11 data bits of `tag_id` (0..586) as apriltag 3 prints them:
// bits[row * 6 + col], row 0 at the top of the upright tag image, col 0 at its
// left, true = white: Tag36h11Codes::Bits (rigcal/board/tag36h11.h), the code
// book the detector decodes against. CheckError for an id outside the family.
std::vector<bool> Tag36h11Bits(int tag_id);

// A filled circle painted over the cells, on cells of albedo BoardTexture::disc_background.
struct TextureDisc {
  Eigen::Vector2d center;
  double radius = 0.0;
  float albedo = 0.0f;
};

struct BoardTexture {
  // Cell edges, strictly increasing, metres in the board frame. The sheet is
  // [x_breaks.front(), x_breaks.back()] x [y_breaks.front(), y_breaks.back()].
  std::vector<double> x_breaks;
  std::vector<double> y_breaks;
  // Albedo in [0, 1] of cell (ix, iy) at albedo[iy * NumCellsX() + ix].
  std::vector<float> albedo;
  // Albedo of the sheet's back side (uniform).
  float back_albedo = 0.55f;
  // Discs over the cells (circle grids), and the albedo of the cells under them.
  std::vector<TextureDisc> discs;
  float disc_background = 0.0f;
  // Disc lookup: buckets of disc_bucket_size metres from disc_bucket_origin, bucket (i, j)
  // at disc_buckets[j * disc_buckets_x + i] lists the discs whose box touches it.
  Eigen::Vector2d disc_bucket_origin = Eigen::Vector2d::Zero();
  double disc_bucket_size = 1.0;
  int disc_buckets_x = 0, disc_buckets_y = 0;
  std::vector<std::vector<int>> disc_buckets;
  // Calls f(disc) once for each disc whose bounding box may meet [lo, hi].
  template <typename F>
  void ForEachDiscNear(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const;
  void IndexDiscs();  // builds the buckets from `discs`

  int NumCellsX() const { return static_cast<int>(x_breaks.size()) - 1; }
  int NumCellsY() const { return static_cast<int>(y_breaks.size()) - 1; }
  bool Contains(double x, double y) const {
    return x >= x_breaks.front() && x <= x_breaks.back() && y >= y_breaks.front() &&
           y <= y_breaks.back();
  }
  // Index of the cell column holding x (clamped to the sheet).
  int CellX(double x) const;
  int CellY(double y) const;
  // Albedo at a point of the sheet (front side); -1 outside the sheet.
  float AlbedoAt(double x, double y) const;
};

template <typename F>
void BoardTexture::ForEachDiscNear(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                   F&& f) const {
  if (disc_buckets.empty()) return;
  auto bucket = [&](double v, double origin, int n) {
    const double k = std::floor((v - origin) / disc_bucket_size);
    return static_cast<int>(std::min<double>(std::max<double>(k, 0.0), n - 1));
  };
  const int i0 = bucket(lo.x(), disc_bucket_origin.x(), disc_buckets_x);
  const int i1 = bucket(hi.x(), disc_bucket_origin.x(), disc_buckets_x);
  const int j0 = bucket(lo.y(), disc_bucket_origin.y(), disc_buckets_y);
  const int j1 = bucket(hi.y(), disc_bucket_origin.y(), disc_buckets_y);
  if (i0 == i1 && j0 == j1) {  // the common case: no duplicates possible
    for (int k : disc_buckets[static_cast<size_t>(j0) * disc_buckets_x + i0]) f(discs[k]);
    return;
  }
  std::vector<int> seen;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      for (int k : disc_buckets[static_cast<size_t>(j) * disc_buckets_x + i]) {
        if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
        seen.push_back(k);
        f(discs[k]);
      }
    }
  }
}

struct BoardTextureOptions {
  BoardFlavour flavour = BoardFlavour::kKalibr;
  // White margin around the pattern, metres, >= 0. Negative: the default,
  // tag_size / 2 for an AprilGrid, one square for a checkerboard, half a square for a
  // ChArUco board, one nearest-neighbour distance for a circle grid.
  double margin = -1.0;
  float black_albedo = 0.08f;  // printed black
  float white_albedo = 0.85f;  // paper white
  void Check() const;  // InputError naming the field
};

// Builds the printed sheet of `board`. Throws InputError as Check().
BoardTexture MakeBoardTexture(const Board& board, const BoardTextureOptions& options);

}  // namespace rigcal
