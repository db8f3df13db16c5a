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

FootprintIntegral IntegrateFootprint(const BoardTexture& texture,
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

}  // namespace rigcal
