#include "rigcal/render/coverage.h"

#include <algorithm>
#include <cmath>

namespace rigcal {
namespace {

constexpr int kMaxVertices = 16;

struct Polygon {
  std::array<Eigen::Vector2d, kMaxVertices> v;
  int n = 0;
};

// Sutherland-Hodgman against the half-plane sign * (p[axis] - bound) >= 0.
void ClipHalfPlane(const Polygon& in, int axis, double bound, double sign, Polygon* out) {
  out->n = 0;
  if (in.n == 0) return;
  for (int i = 0; i < in.n; ++i) {
    const Eigen::Vector2d& a = in.v[i];
    const Eigen::Vector2d& b = in.v[(i + 1) % in.n];
    const double da = sign * (a[axis] - bound);
    const double db = sign * (b[axis] - bound);
    if (da >= 0.0) out->v[out->n++] = a;
    if ((da >= 0.0) != (db >= 0.0)) {
      const double s = da / (da - db);
      Eigen::Vector2d p = a + s * (b - a);
      p[axis] = bound;  // exact on the clip line
      out->v[out->n++] = p;
    }
  }
}

void ClipSlab(const Polygon& in, int axis, double lo, double hi, Polygon* out) {
  Polygon tmp;
  ClipHalfPlane(in, axis, lo, 1.0, &tmp);
  ClipHalfPlane(tmp, axis, hi, -1.0, out);
}

// Signed area of the triangle (0, p, q) intersected with the disc of radius r about 0.
double TriangleDiscArea(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double r) {
  const Eigen::Vector2d d = q - p;
  const double a = d.squaredNorm();
  if (!(a > 0.0)) return 0.0;
  const double b = p.dot(d), c = p.squaredNorm() - r * r;
  double ts[4] = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  const double disc = b * b - a * c;
  if (disc > 0.0) {
    const double root = std::sqrt(disc);
    for (double t : {(-b - root) / a, (-b + root) / a}) {
      if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
  }
  ts[n++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d u = p + ts[i] * d, v = p + ts[i + 1] * d;
    const double cross = u.x() * v.y() - u.y() * v.x();
    if ((0.5 * (u + v)).squaredNorm() <= r * r) {
      area += 0.5 * cross;
    } else {
      area += 0.5 * r * r * std::atan2(cross, u.dot(v));
    }
  }
  return area;
}

}  // namespace

double PolygonDiscArea(const Eigen::Vector2d* points, int num_points,
                       const Eigen::Vector2d& center, double radius) {
  double area = 0.0;
  for (int i = 0; i < num_points; ++i) {
    area += TriangleDiscArea(points[i] - center, points[(i + 1) % num_points] - center, radius);
  }
  return area;
}

namespace {

// Adds the discs' share of the footprint: each disc replaces the disc_background
// albedo under it by its own.
void AddDiscs(const BoardTexture& texture, const std::array<Eigen::Vector2d, 4>& quad,
              const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, FootprintIntegral* result) {
  texture.ForEachDiscNear(lo, hi, [&](const TextureDisc& d) {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(d.radius);
    if ((lo.array() > (d.center + r).array()).any() || (hi.array() < (d.center - r).array()).any()) {
      return;
    }
    double area = 0.0;
    bool inside = true;
    for (const Eigen::Vector2d& v : quad) inside = inside && (v - d.center).norm() <= d.radius;
    if (inside) {
      area = result->area;
    } else {
      area = std::abs(PolygonDiscArea(quad.data(), 4, d.center, d.radius));
    }
    result->albedo_sum += area * (static_cast<double>(d.albedo) - texture.disc_background);
  });
}

}  // namespace

double PolygonArea(const Eigen::Vector2d* points, int num_points) {
  double twice = 0.0;
  for (int i = 0; i < num_points; ++i) {
    const Eigen::Vector2d& a = points[i];
    const Eigen::Vector2d& b = points[(i + 1) % num_points];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

namespace {

FootprintIntegral IntegrateCells(const BoardTexture& texture,
                                 const std::array<Eigen::Vector2d, 4>& quad, bool back_side,
                                 int max_cells) {
  FootprintIntegral result;
  double min_x = quad[0].x(), max_x = min_x, min_y = quad[0].y(), max_y = min_y;
  for (int i = 1; i < 4; ++i) {
    min_x = std::min(min_x, quad[i].x());
    max_x = std::max(max_x, quad[i].x());
    min_y = std::min(min_y, quad[i].y());
    max_y = std::max(max_y, quad[i].y());
  }
  result.area = std::abs(PolygonArea(quad.data(), 4));
  const double sx0 = texture.x_breaks.front(), sx1 = texture.x_breaks.back();
  const double sy0 = texture.y_breaks.front(), sy1 = texture.y_breaks.back();
  if (max_x < sx0 || min_x > sx1 || max_y < sy0 || min_y > sy1) return result;
  const int nx = texture.NumCellsX();
  auto albedo = [&](int ix, int iy) {
    return back_side ? static_cast<double>(texture.back_albedo)
                     : static_cast<double>(texture.albedo[static_cast<size_t>(iy) * nx + ix]);
  };
  const int ix0 = texture.CellX(min_x), ix1 = texture.CellX(max_x);
  const int iy0 = texture.CellY(min_y), iy1 = texture.CellY(max_y);
  const bool inside_sheet = min_x >= sx0 && max_x <= sx1 && min_y >= sy0 && max_y <= sy1;
  if (inside_sheet && ix0 == ix1 && iy0 == iy1) {  // the common case: one cell
    result.covered_area = result.area;
    result.albedo_sum = result.area * albedo(ix0, iy0);
    return result;
  }
  if (!(result.area > 0.0) ||
      static_cast<double>(ix1 - ix0 + 1) * (iy1 - iy0 + 1) > static_cast<double>(max_cells)) {
    // Degenerate or edge-on footprint: point sample at the centroid.
    const Eigen::Vector2d c = 0.25 * (quad[0] + quad[1] + quad[2] + quad[3]);
    if (texture.Contains(c.x(), c.y())) {
      result.covered_area = result.area;
      result.albedo_sum = result.area * albedo(texture.CellX(c.x()), texture.CellY(c.y()));
    }
    return result;
  }
  Polygon poly;
  for (int i = 0; i < 4; ++i) poly.v[i] = quad[i];
  poly.n = 4;
  Polygon strip, cell;
  for (int iy = iy0; iy <= iy1; ++iy) {
    ClipSlab(poly, 1, texture.y_breaks[iy], texture.y_breaks[iy + 1], &strip);
    if (strip.n < 3) continue;
    for (int ix = ix0; ix <= ix1; ++ix) {
      ClipSlab(strip, 0, texture.x_breaks[ix], texture.x_breaks[ix + 1], &cell);
      if (cell.n < 3) continue;
      const double a = std::abs(PolygonArea(cell.v.data(), cell.n));
      result.covered_area += a;
      result.albedo_sum += a * albedo(ix, iy);
    }
  }
  return result;
}

}  // namespace

FootprintIntegral IntegrateFootprint(const BoardTexture& texture,
                                     const std::array<Eigen::Vector2d, 4>& quad, bool back_side,
                                     int max_cells) {
  FootprintIntegral result = IntegrateCells(texture, quad, back_side, max_cells);
  if (back_side || texture.discs.empty() || !(result.covered_area > 0.0)) return result;
  Eigen::Vector2d lo = quad[0], hi = quad[0];
  for (const Eigen::Vector2d& v : quad) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  AddDiscs(texture, quad, lo, hi, &result);
  return result;
}

}  // namespace rigcal
