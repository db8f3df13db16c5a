#include "quad_candidates.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace rigcal::internal {
namespace {

// Binary mask (255 = dark) from per-tile min/max over 3x3 tiles. Written as
// loops along rows of bytes, which the compiler vectorises.
cv::Mat DarkMask(const cv::Mat& gray, const QuadOptions& o) {
  const int ts = o.tile_size;
  const int cols = gray.cols, rows = gray.rows;
  const int tw = (cols + ts - 1) / ts, th = (rows + ts - 1) / ts;
  cv::Mat tmin(th, tw, CV_8U), tmax(th, tw, CV_8U);
  std::vector<uint8_t> col_lo(cols), col_hi(cols), thr(cols);
  for (int ty = 0; ty < th; ++ty) {
    // Min / max down each column of the tile row, then across each tile.
    const int y0 = ty * ts, y1 = std::min(rows, y0 + ts);
    std::copy_n(gray.ptr<uint8_t>(y0), cols, col_lo.begin());
    std::copy_n(gray.ptr<uint8_t>(y0), cols, col_hi.begin());
    for (int y = y0 + 1; y < y1; ++y) {
      const uint8_t* __restrict row = gray.ptr<uint8_t>(y);
      uint8_t* __restrict lo = col_lo.data();
      uint8_t* __restrict hi = col_hi.data();
      for (int x = 0; x < cols; ++x) {
        lo[x] = std::min(lo[x], row[x]);
        hi[x] = std::max(hi[x], row[x]);
      }
    }
    uint8_t* tlo = tmin.ptr<uint8_t>(ty);
    uint8_t* thi = tmax.ptr<uint8_t>(ty);
    for (int tx = 0; tx < tw; ++tx) {
      const int x0 = tx * ts, x1 = std::min(cols, x0 + ts);
      uint8_t l = 255, h = 0;
      for (int x = x0; x < x1; ++x) {
        l = std::min(l, col_lo[x]);
        h = std::max(h, col_hi[x]);
      }
      tlo[tx] = l;
      thi[tx] = h;
    }
  }
  const cv::Mat kernel = cv::Mat::ones(3, 3, CV_8U);
  cv::erode(tmin, tmin, kernel);
  cv::dilate(tmax, tmax, kernel);
  cv::Mat mask(gray.size(), CV_8U);
  std::vector<uint8_t> tile_thr(tw);
  std::vector<int> tile_of(cols);
  for (int x = 0; x < cols; ++x) tile_of[x] = x / ts;
  for (int ty = 0; ty < th; ++ty) {
    // Per column: dark when 2 g < lo + hi, i.e. g < (lo + hi + 1) / 2; 0
    // (never) where the tiles' contrast is too low.
    const uint8_t* lo = tmin.ptr<uint8_t>(ty);
    const uint8_t* hi = tmax.ptr<uint8_t>(ty);
    for (int tx = 0; tx < tw; ++tx) {
      const int l = lo[tx], h = hi[tx];
      tile_thr[tx] = h - l < o.min_contrast ? 0 : static_cast<uint8_t>((l + h + 1) / 2);
    }
    for (int x = 0; x < cols; ++x) thr[x] = tile_thr[tile_of[x]];
    const int y0 = ty * ts, y1 = std::min(rows, y0 + ts);
    for (int y = y0; y < y1; ++y) {
      const uint8_t* __restrict row = gray.ptr<uint8_t>(y);
      const uint8_t* __restrict t = thr.data();
      uint8_t* __restrict out = mask.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) out[x] = row[x] < t[x] ? 255 : 0;
    }
  }
  return mask;
}

// Intersection of lines p1 + s d1 and p2 + t d2.
bool Intersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& d1, const Eigen::Vector2d& p2,
               const Eigen::Vector2d& d2, Eigen::Vector2d* x) {
  const double det = d1.x() * (-d2.y()) - d1.y() * (-d2.x());
  if (std::abs(det) < 1e-9) return false;
  const Eigen::Vector2d b = p2 - p1;
  const double s = (b.x() * (-d2.y()) - b.y() * (-d2.x())) / det;
  *x = p1 + s * d1;
  return true;
}

}  // namespace

double SignedArea(const std::array<Eigen::Vector2d, 4>& q) {
  double a = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto& p = q[i];
    const auto& n = q[(i + 1) % 4];
    a += p.x() * n.y() - n.x() * p.y();
  }
  return 0.5 * a;
}

std::vector<std::array<Eigen::Vector2d, 4>> FindQuadCandidates(const cv::Mat& gray,
                                                               const QuadOptions& options) {
  cv::Mat mask = DarkMask(gray, options);
  if (options.erode_px > 0) {
    const int k = 2 * options.erode_px + 1;
    cv::erode(mask, mask, cv::Mat::ones(k, k, CV_8U));
  }
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<std::array<Eigen::Vector2d, 4>> quads;
  const double min_perimeter = 4.0 * std::max(1.0, options.min_side_px - 2.0 * options.erode_px - 1);
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;  // a hole, not an outer boundary
    const auto& c = contours[i];
    if (static_cast<double>(c.size()) < min_perimeter) continue;
    const double perimeter = cv::arcLength(c, true);
    std::vector<cv::Point> poly;
    cv::approxPolyDP(c, poly, std::max(1.2, 0.04 * perimeter), true);
    if (poly.size() != 4 || !cv::isContourConvex(poly)) continue;
    std::array<Eigen::Vector2d, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = Eigen::Vector2d(poly[k].x, poly[k].y);
    if (SignedArea(q) > 0) std::swap(q[1], q[3]);
    double min_side = 1e9, max_side = 0;
    for (int k = 0; k < 4; ++k) {
      const double s = (q[(k + 1) % 4] - q[k]).norm();
      min_side = std::min(min_side, s);
      max_side = std::max(max_side, s);
    }
    if (min_side + 2.0 * options.erode_px + 1 < options.min_side_px || max_side > 8 * min_side) continue;
    // Move each side outwards to the black region's edge: contour pixels are
    // 0.5 px inside it, plus the erosion.
    const double offset = 0.5 + options.erode_px;
    std::array<Eigen::Vector2d, 4> p0, dir;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d d = (q[(k + 1) % 4] - q[k]).normalized();
      // Outward normal for negative-area winding in image coordinates.
      const Eigen::Vector2d n(d.y(), -d.x());
      p0[k] = q[k] - offset * n;
      dir[k] = d;
    }
    std::array<Eigen::Vector2d, 4> out;
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      ok = Intersect(p0[(k + 3) % 4], dir[(k + 3) % 4], p0[k], dir[k], &out[k]);
    }
    if (ok) quads.push_back(out);
  }
  return quads;
}

}  // namespace rigcal::internal
