#include "quad_candidates.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rigcal::internal {
namespace {

// Binary mask (255 = dark) from per-tile min/max over 3x3 tiles.
cv::Mat DarkMask(const cv::Mat& gray, const QuadOptions& o) {
  const int ts = o.tile_size;
  const int tw = (gray.cols + ts - 1) / ts, th = (gray.rows + ts - 1) / ts;
  cv::Mat tmin(th, tw, CV_8U), tmax(th, tw, CV_8U);
  for (int ty = 0; ty < th; ++ty) {
    for (int tx = 0; tx < tw; ++tx) {
      uint8_t lo = 255, hi = 0;
      const int y1 = std::min(gray.rows, (ty + 1) * ts), x1 = std::min(gray.cols, (tx + 1) * ts);
      for (int y = ty * ts; y < y1; ++y) {
        const uint8_t* row = gray.ptr<uint8_t>(y);
        for (int x = tx * ts; x < x1; ++x) {
          lo = std::min(lo, row[x]);
          hi = std::max(hi, row[x]);
        }
      }
      tmin.at<uint8_t>(ty, tx) = lo;
      tmax.at<uint8_t>(ty, tx) = hi;
    }
  }
  const cv::Mat kernel = cv::Mat::ones(3, 3, CV_8U);
  cv::erode(tmin, tmin, kernel);
  cv::dilate(tmax, tmax, kernel);
  cv::Mat mask(gray.size(), CV_8U);
  for (int y = 0; y < gray.rows; ++y) {
    const uint8_t* row = gray.ptr<uint8_t>(y);
    const uint8_t* lo = tmin.ptr<uint8_t>(y / ts);
    const uint8_t* hi = tmax.ptr<uint8_t>(y / ts);
    uint8_t* out = mask.ptr<uint8_t>(y);
    for (int tx = 0; tx < tw; ++tx) {
      const int l = lo[tx], h = hi[tx];
      const int x1 = std::min(gray.cols, (tx + 1) * ts);
      if (h - l < o.min_contrast) {
        for (int x = tx * ts; x < x1; ++x) out[x] = 0;
        continue;
      }
      for (int x = tx * ts; x < x1; ++x) out[x] = 2 * row[x] < l + h ? 255 : 0;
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
