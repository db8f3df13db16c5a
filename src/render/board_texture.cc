#include "rigcal/render/board_texture.h"

#include <algorithm>
#include <cmath>

#include "rigcal/board/aruco_dictionary.h"
#include "rigcal/board/tag36h11.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

struct Rect {
  double x0, y0, x1, y1;
  float albedo;
};

// Sorted, de-duplicated breaks; values closer than `tolerance` merge, and an
// exact value from `exact` (the board's corner coordinates) wins the merge so
// that corners lie exactly on cell edges.
std::vector<double> MakeBreaks(std::vector<double> values, const std::vector<double>& exact,
                               double tolerance) {
  std::sort(values.begin(), values.end());
  std::vector<double> breaks;
  for (double v : values) {
    if (breaks.empty() || v - breaks.back() > tolerance) breaks.push_back(v);
  }
  for (double e : exact) {
    auto it = std::lower_bound(breaks.begin(), breaks.end(), e - tolerance);
    if (it != breaks.end() && std::abs(*it - e) <= tolerance) *it = e;
  }
  return breaks;
}

// Edge k of n equal steps from a to b, exactly a and b at the ends.
double Lerp(double a, double b, int k, int n) {
  if (k == 0) return a;
  if (k == n) return b;
  return a + (b - a) * static_cast<double>(k) / static_cast<double>(n);
}

void AddAprilGridRects(const Board& board, const BoardTextureOptions& options,
                       std::vector<Rect>* rects, double* pattern_lo_x, double* pattern_lo_y,
                       double* pattern_hi_x, double* pattern_hi_y) {
  const AprilGridParams& p = board.aprilgrid();
  const bool kalibr = options.flavour == BoardFlavour::kKalibr;
  const int border_bits = kalibr ? 2 : 1;
  const int n = 6 + 2 * border_bits;  // bits across the black square
  const double gap = p.tag_spacing * p.tag_size;
  *pattern_lo_x = *pattern_lo_y = kalibr ? -gap : 0.0;
  const Eigen::Vector2d size = board.Size();
  *pattern_hi_x = size.x() + (kalibr ? gap : 0.0);
  *pattern_hi_y = size.y() + (kalibr ? gap : 0.0);
  for (int tag_id = board.FirstTagId(); tag_id <= board.LastTagId(); ++tag_id) {
    const std::array<int, 4> ids = board.TagCornerIds(tag_id);
    const double x0 = board.CornerPoint(ids[0]).x(), y0 = board.CornerPoint(ids[0]).y();
    const double x1 = board.CornerPoint(ids[2]).x(), y1 = board.CornerPoint(ids[2]).y();
    rects->push_back({x0, y0, x1, y1, options.black_albedo});
    const std::vector<bool> bits = Tag36h11Bits(tag_id);
    for (int row = 0; row < 6; ++row) {
      for (int col = 0; col < 6; ++col) {
        if (!bits[row * 6 + col]) continue;
        // Row 0 is the top of the upright tag: largest board y.
        const int kx = border_bits + col;
        const int ky = n - border_bits - row - 1;
        rects->push_back({Lerp(x0, x1, kx, n), Lerp(y0, y1, ky, n), Lerp(x0, x1, kx + 1, n),
                          Lerp(y0, y1, ky + 1, n), options.white_albedo});
      }
    }
    if (kalibr) {
      const double xs[2] = {x0 - gap, x1};
      const double ys[2] = {y0 - gap, y1};
      for (double cx : xs) {
        for (double cy : ys) rects->push_back({cx, cy, cx + gap, cy + gap, options.black_albedo});
      }
    }
  }
}

void AddCheckerboardRects(const Board& board, const BoardTextureOptions& options,
                          std::vector<Rect>* rects, double* pattern_lo_x, double* pattern_lo_y,
                          double* pattern_hi_x, double* pattern_hi_y) {
  const CheckerboardParams& p = board.checkerboard();
  // Square (i, j), i = -1..cols-1, j = -1..rows-1, spans
  // [i*cs, (i+1)*cs] x [j*rs, (j+1)*rs]; black when i + j is even.
  auto edge_x = [&](int i) {
    if (i >= 0 && i < p.cols) return board.CornerPoint(board.CheckerboardCornerId(0, i)).x();
    return i * p.col_spacing;
  };
  auto edge_y = [&](int j) {
    if (j >= 0 && j < p.rows) return board.CornerPoint(board.CheckerboardCornerId(j, 0)).y();
    return j * p.row_spacing;
  };
  *pattern_lo_x = edge_x(-1);
  *pattern_lo_y = edge_y(-1);
  *pattern_hi_x = edge_x(p.cols);
  *pattern_hi_y = edge_y(p.rows);
  for (int j = -1; j < p.rows; ++j) {
    for (int i = -1; i < p.cols; ++i) {
      if ((i + j) % 2 != 0) continue;
      rects->push_back({edge_x(i), edge_y(j), edge_x(i + 1), edge_y(j + 1), options.black_albedo});
    }
  }
}

void AddCharucoRects(const Board& board, const BoardTextureOptions& options,
                     std::vector<Rect>* rects, double* pattern_hi_x, double* pattern_hi_y) {
  const CharucoParams& p = board.charuco();
  const double L = p.square_length;
  const int n = ArucoMarkerBitsPerSide(p.dictionary) + 2;  // bits across the black square
  *pattern_hi_x = p.squares_x * L;
  *pattern_hi_y = p.squares_y * L;
  for (int row = 0; row < p.squares_y; ++row) {
    for (int col = 0; col < p.squares_x; ++col) {
      const int marker_id = board.CharucoMarkerAt(col, row);
      if (marker_id < 0) {
        rects->push_back({col * L, row * L, (col + 1) * L, (row + 1) * L, options.black_albedo});
        continue;
      }
      const std::array<Eigen::Vector3d, 4> c = board.CharucoMarkerCorners(marker_id);
      const double x0 = c[3].x(), y0 = c[3].y(), x1 = c[1].x(), y1 = c[1].y();
      rects->push_back({x0, y0, x1, y1, options.black_albedo});
      const std::vector<bool> bits = ArucoMarkerBits(p.dictionary, marker_id);
      for (int r = 0; r < n - 2; ++r) {
        for (int k = 0; k < n - 2; ++k) {
          if (!bits[static_cast<size_t>(r) * (n - 2) + k]) continue;
          const int ky = n - 2 - r;  // bit row 0 at the top: the largest y
          rects->push_back({Lerp(x0, x1, k + 1, n), Lerp(y0, y1, ky, n), Lerp(x0, x1, k + 2, n),
                            Lerp(y0, y1, ky + 1, n), options.white_albedo});
        }
      }
    }
  }
}

}  // namespace

void BoardTexture::IndexDiscs() {
  disc_buckets.clear();
  disc_buckets_x = disc_buckets_y = 0;
  if (discs.empty()) return;
  Eigen::Vector2d lo = discs[0].center, hi = lo;
  double largest = 0.0;
  for (const TextureDisc& d : discs) {
    lo = lo.cwiseMin(d.center - Eigen::Vector2d::Constant(d.radius));
    hi = hi.cwiseMax(d.center + Eigen::Vector2d::Constant(d.radius));
    largest = std::max(largest, d.radius);
  }
  disc_bucket_origin = lo;
  // Buckets of a disc's diameter, at most 1000 along the larger side.
  disc_bucket_size = std::max({2.0 * largest, 1e-3 * (hi - lo).maxCoeff(), 1e-12});
  disc_buckets_x = static_cast<int>(std::floor((hi.x() - lo.x()) / disc_bucket_size)) + 1;
  disc_buckets_y = static_cast<int>(std::floor((hi.y() - lo.y()) / disc_bucket_size)) + 1;
  disc_buckets.assign(static_cast<size_t>(disc_buckets_x) * disc_buckets_y, {});
  for (size_t k = 0; k < discs.size(); ++k) {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(discs[k].radius);
    const Eigen::Vector2d a = (discs[k].center - r - lo) / disc_bucket_size;
    const Eigen::Vector2d b = (discs[k].center + r - lo) / disc_bucket_size;
    for (int j = std::max(0, static_cast<int>(a.y())); j <= std::min(disc_buckets_y - 1, static_cast<int>(b.y())); ++j) {
      for (int i = std::max(0, static_cast<int>(a.x())); i <= std::min(disc_buckets_x - 1, static_cast<int>(b.x())); ++i) {
        disc_buckets[static_cast<size_t>(j) * disc_buckets_x + i].push_back(static_cast<int>(k));
      }
    }
  }
}

const char* BoardFlavourName(BoardFlavour flavour) {
  return flavour == BoardFlavour::kKalibr ? "kalibr" : "apriltag";
}

std::vector<bool> Tag36h11Bits(int tag_id) { return Tag36h11Codes::Get().Bits(tag_id); }

int BoardTexture::CellX(double x) const {
  const auto it = std::upper_bound(x_breaks.begin(), x_breaks.end(), x);
  const int i = static_cast<int>(it - x_breaks.begin()) - 1;
  return std::clamp(i, 0, NumCellsX() - 1);
}

int BoardTexture::CellY(double y) const {
  const auto it = std::upper_bound(y_breaks.begin(), y_breaks.end(), y);
  const int i = static_cast<int>(it - y_breaks.begin()) - 1;
  return std::clamp(i, 0, NumCellsY() - 1);
}

float BoardTexture::AlbedoAt(double x, double y) const {
  if (!Contains(x, y)) return -1.0f;
  float value = albedo[static_cast<size_t>(CellY(y)) * NumCellsX() + CellX(x)];
  const Eigen::Vector2d p(x, y);
  ForEachDiscNear(p, p, [&](const TextureDisc& d) {
    if ((p - d.center).squaredNorm() <= d.radius * d.radius) value = d.albedo;
  });
  return value;
}

void BoardTextureOptions::Check() const {
  if (!std::isfinite(margin)) throw InputError("", "margin", "must be a finite number of metres");
  auto check_albedo = [](float v, const char* field) {
    if (!(v >= 0.0f && v <= 1.0f)) {
      throw InputError("", field, "is " + std::to_string(v) + "; expected an albedo in [0, 1]");
    }
  };
  check_albedo(black_albedo, "black_albedo");
  check_albedo(white_albedo, "white_albedo");
}

BoardTexture MakeBoardTexture(const Board& board, const BoardTextureOptions& options) {
  options.Check();
  std::vector<Rect> rects;
  double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
  double margin = options.margin;
  std::vector<TextureDisc> discs;
  if (board.IsAprilGrid()) {
    AddAprilGridRects(board, options, &rects, &lo_x, &lo_y, &hi_x, &hi_y);
    if (margin < 0) margin = 0.5 * board.aprilgrid().tag_size;
  } else if (board.IsCharuco()) {
    AddCharucoRects(board, options, &rects, &hi_x, &hi_y);
    if (margin < 0) margin = 0.5 * board.charuco().square_length;
  } else if (board.IsCircleGrid()) {
    const double radius = 0.5 * board.circlegrid().Diameter();
    lo_x = lo_y = -radius;
    hi_x = board.Size().x();
    hi_y = board.Size().y();
    for (const auto& [id, point] : board.corners()) {
      discs.push_back({point.head<2>(), radius, options.black_albedo});
    }
    if (margin < 0) margin = board.circlegrid().NearestDistance();
  } else {
    RIGCAL_CHECK(board.IsCheckerboard()) << "a " << BoardTypeName(board.type()) << " cannot be printed";
    AddCheckerboardRects(board, options, &rects, &lo_x, &lo_y, &hi_x, &hi_y);
    if (margin < 0) {
      margin = std::max(board.checkerboard().col_spacing, board.checkerboard().row_spacing);
    }
  }
  const double sheet[4] = {lo_x - margin, lo_y - margin, hi_x + margin, hi_y + margin};
  std::vector<double> xs = {sheet[0], sheet[2]}, ys = {sheet[1], sheet[3]};
  for (const Rect& r : rects) {
    xs.push_back(r.x0);
    xs.push_back(r.x1);
    ys.push_back(r.y0);
    ys.push_back(r.y1);
  }
  std::vector<double> exact_x, exact_y;
  for (const auto& [id, point] : board.corners()) {
    if (board.IsCircleGrid()) break;  // circle centres are not cell edges
    exact_x.push_back(point.x());
    exact_y.push_back(point.y());
  }
  const double tolerance = 1e-12 * std::max(1.0, std::max(hi_x - lo_x, hi_y - lo_y));
  BoardTexture texture;
  texture.x_breaks = MakeBreaks(xs, exact_x, tolerance);
  texture.y_breaks = MakeBreaks(ys, exact_y, tolerance);
  const int nx = texture.NumCellsX(), ny = texture.NumCellsY();
  texture.albedo.assign(static_cast<size_t>(nx) * ny, options.white_albedo);
  // Paint in order; a cell takes the albedo of the last rectangle holding its centre.
  auto first_cell = [&](const std::vector<double>& breaks, double v) {
    return static_cast<int>(std::lower_bound(breaks.begin(), breaks.end(), v - tolerance) -
                            breaks.begin());
  };
  for (const Rect& r : rects) {
    const int ix0 = first_cell(texture.x_breaks, r.x0);
    const int iy0 = first_cell(texture.y_breaks, r.y0);
    for (int iy = iy0; iy < ny; ++iy) {
      const double cy = 0.5 * (texture.y_breaks[iy] + texture.y_breaks[iy + 1]);
      if (cy > r.y1) break;
      for (int ix = ix0; ix < nx; ++ix) {
        const double cx = 0.5 * (texture.x_breaks[ix] + texture.x_breaks[ix + 1]);
        if (cx > r.x1) break;
        texture.albedo[static_cast<size_t>(iy) * nx + ix] = r.albedo;
      }
    }
  }
  texture.discs = std::move(discs);
  texture.disc_background = options.white_albedo;
  texture.IndexDiscs();
  return texture;
}

}  // namespace rigcal
