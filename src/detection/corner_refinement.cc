#include "rigcal/detection/corner_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

constexpr int kNumParams = 7;
constexpr double kMaxSharpness = 2.75;  // cx, cy (relative to the window centre), t1, t2, a, b, k
using Params = Eigen::Matrix<double, kNumParams, 1>;

struct Window {
  std::vector<double> dx, dy, value;  // pixel offsets from the centre, grey levels
  int Size() const { return static_cast<int>(value.size()); }
};

// Window shape: a disc of `radius` (axes empty) or the parallelogram
// |a|, |b| <= 1 in p - centre = a * axis1 + b * axis2.
struct WindowShape {
  double radius = 0.0;
  bool parallelogram = false;
  Eigen::Matrix2d to_ab = Eigen::Matrix2d::Identity();  // (p - centre) -> (a, b)
  double half_extent = 0.0;  // bounding half-size, pixels
  double half_width = 0.0;   // smaller half-width, pixels
};

// Pixels of the window around `centre` (clipped to the image); false when
// fewer than 60% of it lie on the image or fewer than 12 pixels remain.
bool CollectWindow(const cv::Mat& gray, const Eigen::Vector2d& centre, const WindowShape& shape,
                   Window* window) {
  const double r = shape.half_extent;
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - r)));
  const int x1 = std::min(gray.cols - 1, static_cast<int>(std::ceil(centre.x() + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - r)));
  const int y1 = std::min(gray.rows - 1, static_cast<int>(std::ceil(centre.y() + r)));
  window->dx.clear();
  window->dy.clear();
  window->value.clear();
  int total = 0;
  const int fx0 = static_cast<int>(std::floor(centre.x() - r)), fx1 = static_cast<int>(std::ceil(centre.x() + r));
  const int fy0 = static_cast<int>(std::floor(centre.y() - r)), fy1 = static_cast<int>(std::ceil(centre.y() + r));
  auto inside = [&](double ddx, double ddy) {
    if (!shape.parallelogram) return ddx * ddx + ddy * ddy <= shape.radius * shape.radius;
    const Eigen::Vector2d ab = shape.to_ab * Eigen::Vector2d(ddx, ddy);
    return std::abs(ab.x()) <= 1.0 && std::abs(ab.y()) <= 1.0;
  };
  for (int y = fy0; y <= fy1; ++y) {
    for (int x = fx0; x <= fx1; ++x) {
      const double ddx = x - centre.x(), ddy = y - centre.y();
      if (!inside(ddx, ddy)) continue;
      ++total;
      if (x < x0 || x > x1 || y < y0 || y > y1) continue;
      window->dx.push_back(ddx);
      window->dy.push_back(ddy);
      window->value.push_back(gray.ptr<uint8_t>(y)[x]);
    }
  }
  return window->Size() >= 12 && window->Size() >= 0.6 * total;
}

// Profile and its derivative with respect to its argument.
inline double FastTanh(double t) {
  const double e = std::exp(-2.0 * std::abs(t));
  const double th = (1.0 - e) / (1.0 + e);
  return t < 0 ? -th : th;
}

inline void Profile(CornerModel model, double t, double* s, double* ds) {
  const double th = FastTanh(t);
  if (model == CornerModel::kXJunction) {
    *s = th;
    *ds = 1.0 - th * th;
  } else {
    *s = 0.5 * (1.0 + th);
    *ds = 0.5 * (1.0 - th * th);
  }
}

// Sum of squared residuals; optionally the normal equations J^T J and J^T r.
double Evaluate(CornerModel model, const Window& w, const Params& p,
                Eigen::Matrix<double, kNumParams, kNumParams>* jtj,
                Params* jtr) {
  const double c1 = std::cos(p[2]), s1 = std::sin(p[2]);
  const double c2 = std::cos(p[3]), s2 = std::sin(p[3]);
  const double a = p[4], b = p[5], k = p[6];
  double cost = 0.0;
  // Upper triangle of J^T J and J^T r, accumulated by hand (7 x 7).
  double acc[kNumParams * (kNumParams + 1) / 2] = {0};
  double accr[kNumParams] = {0};
  double j[kNumParams];
  for (int i = 0; i < w.Size(); ++i) {
    const double ex = w.dx[i] - p[0], ey = w.dy[i] - p[1];
    const double d1 = c1 * ex + s1 * ey, d2 = c2 * ex + s2 * ey;
    double f1, g1, f2, g2;
    Profile(model, k * d1, &f1, &g1);
    Profile(model, k * d2, &f2, &g2);
    const double r = a + b * f1 * f2 - w.value[i];
    cost += r * r;
    if (jtj == nullptr) continue;
    const double bf2g1 = b * f2 * g1, bf1g2 = b * f1 * g2;
    j[0] = -k * (bf2g1 * c1 + bf1g2 * c2);
    j[1] = -k * (bf2g1 * s1 + bf1g2 * s2);
    j[2] = k * bf2g1 * (-s1 * ex + c1 * ey);
    j[3] = k * bf1g2 * (-s2 * ex + c2 * ey);
    j[4] = 1.0;
    j[5] = f1 * f2;
    j[6] = bf2g1 * d1 + bf1g2 * d2;
    int idx = 0;
    for (int u = 0; u < kNumParams; ++u) {
      accr[u] += j[u] * r;
      for (int v = u; v < kNumParams; ++v) acc[idx++] += j[u] * j[v];
    }
  }
  if (jtj != nullptr) {
    int idx = 0;
    for (int u = 0; u < kNumParams; ++u) {
      (*jtr)[u] = accr[u];
      for (int v = u; v < kNumParams; ++v) {
        (*jtj)(u, v) = acc[idx];
        (*jtj)(v, u) = acc[idx++];
      }
    }
  }
  return cost;
}

// Linear least squares for a, b with the other parameters fixed.
void FitAmplitude(CornerModel model, const Window& w, Params* p) {
  const double c1 = std::cos((*p)[2]), s1 = std::sin((*p)[2]);
  const double c2 = std::cos((*p)[3]), s2 = std::sin((*p)[3]);
  double n = 0, sf = 0, sff = 0, sv = 0, sfv = 0;
  for (int i = 0; i < w.Size(); ++i) {
    const double ex = w.dx[i] - (*p)[0], ey = w.dy[i] - (*p)[1];
    double f1, f2, g;
    Profile(model, (*p)[6] * (c1 * ex + s1 * ey), &f1, &g);
    Profile(model, (*p)[6] * (c2 * ex + s2 * ey), &f2, &g);
    const double f = f1 * f2;
    n += 1;
    sf += f;
    sff += f * f;
    sv += w.value[i];
    sfv += f * w.value[i];
  }
  const double det = n * sff - sf * sf;
  if (std::abs(det) < 1e-9) {
    (*p)[4] = sv / std::max(n, 1.0);
    (*p)[5] = 0.0;
    return;
  }
  (*p)[5] = (n * sfv - sf * sv) / det;
  (*p)[4] = (sv - (*p)[5] * sf) / n;
}

// Levenberg-Marquardt on one window; returns the final cost, fills the
// unscaled covariance of (cx, cy).
double Solve(CornerModel model, const Window& w, int max_iterations, Params* p,
             Eigen::Matrix2d* cov_unscaled, bool* ok) {
  Eigen::Matrix<double, kNumParams, kNumParams> jtj;
  Params jtr;
  double cost = Evaluate(model, w, *p, &jtj, &jtr);
  double lambda = 1e-3;
  *ok = true;
  for (int it = 0; it < max_iterations; ++it) {
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::Matrix<double, kNumParams, kNumParams> a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-9);
      const Params step = a.ldlt().solve(-jtr);
      if (!step.allFinite()) {
        *ok = false;
        return cost;
      }
      Params candidate = *p + step;
      // Edge sharpness bounds: an edge is never sharper than the pixel's own
      // footprint (a box, std 1/sqrt(12) px across the edge at any
      // orientation; tanh(k d) matches that Gaussian for k = 0.8 / 0.29).
      // Without the bound a sharp axis-aligned edge leaves k and the
      // position confounded (one row of mixed pixels).
      candidate[6] = std::clamp(candidate[6], 0.05, kMaxSharpness);
      Eigen::Matrix<double, kNumParams, kNumParams> jtj_new;
      Params jtr_new;
      const double new_cost = Evaluate(model, w, candidate, &jtj_new, &jtr_new);
      if (new_cost < cost) {
        const double moved = step.head<2>().norm();
        *p = candidate;
        jtj = jtj_new;
        jtr = jtr_new;
        const double rel = (cost - new_cost) / std::max(cost, 1e-12);
        cost = new_cost;
        lambda = std::max(lambda / 3.0, 1e-7);
        improved = true;
        if (moved < 2e-3 && rel < 1e-4) it = max_iterations;
      } else {
        lambda *= 5.0;
      }
    }
    if (!improved) break;
  }
  Eigen::Matrix<double, kNumParams, kNumParams> inv =
      jtj.ldlt().solve(Eigen::Matrix<double, kNumParams, kNumParams>::Identity());
  *cov_unscaled = inv.topLeftCorner<2, 2>();
  if (!cov_unscaled->allFinite()) *ok = false;
  return cost;
}

double NormalAngle(const Eigen::Vector2d& edge_dir) {
  // Normal = edge direction rotated by +90 degrees.
  return std::atan2(edge_dir.x(), -edge_dir.y());
}

}  // namespace

void CornerRefinementOptions::Check() const {
  auto fail = [](const char* name, double value, const char* what) {
    std::ostringstream s;
    s << "is " << value << "; must be " << what;
    throw InputError("", std::string("corner_refinement.") + name, s.str());
  };
  if (!(radius_px >= 1.5 && radius_px <= 30.0)) fail("radius_px", radius_px, "in [1.5, 30]");
  if (!(window_extent >= 0.0 && window_extent <= 0.5)) fail("window_extent", window_extent, "in [0, 0.5]");
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
  if (!(max_shift_fraction > 0.0 && max_shift_fraction <= 2.0))
    fail("max_shift_fraction", max_shift_fraction, "in (0, 2]");
  if (!(min_contrast >= 0.0)) fail("min_contrast", min_contrast, ">= 0");
  if (!(min_edge_angle_deg >= 1.0 && min_edge_angle_deg <= 89.0))
    fail("min_edge_angle_deg", min_edge_angle_deg, "in [1, 89]");
  if (!(max_relative_residual > 0.0 && max_relative_residual <= 1.0))
    fail("max_relative_residual", max_relative_residual, "in (0, 1]");
  if (!(recenter_threshold_px >= 0.0)) fail("recenter_threshold_px", recenter_threshold_px, ">= 0");
}

CornerRefinementResult RefineCorner(const cv::Mat& gray, const Eigen::Vector2d& initial,
                                    const Eigen::Vector2d& edge_dir1,
                                    const Eigen::Vector2d& edge_dir2,
                                    const CornerRefinementOptions& options) {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "RefineCorner needs an 8-bit grey image";
  CornerRefinementResult result;
  result.pixel = initial;
  if (!initial.allFinite() || edge_dir1.norm() < 1e-9 || edge_dir2.norm() < 1e-9) return result;

  Params p;
  p[0] = 0.0;
  p[1] = 0.0;
  p[2] = NormalAngle(edge_dir1);
  p[3] = NormalAngle(edge_dir2);
  if (options.model == CornerModel::kLCorner) {
    // Normals point into the dark square: n1 towards edge 2's side and vice versa.
    const Eigen::Vector2d n1(std::cos(p[2]), std::sin(p[2]));
    const Eigen::Vector2d n2(std::cos(p[3]), std::sin(p[3]));
    if (n1.dot(edge_dir2) < 0) p[2] += M_PI;
    if (n2.dot(edge_dir1) < 0) p[3] += M_PI;
  }
  p[6] = 1.0 / 0.8;
  WindowShape shape;
  shape.radius = options.radius_px;
  shape.half_extent = options.radius_px;
  shape.half_width = options.radius_px;
  if (options.window_extent > 0.0) {
    Eigen::Vector2d a1 = options.window_extent * edge_dir1, a2 = options.window_extent * edge_dir2;
    // Cap the half-diagonals at radius_px.
    const double diag = std::max((a1 + a2).norm(), (a1 - a2).norm());
    if (diag > options.radius_px) {
      a1 *= options.radius_px / diag;
      a2 *= options.radius_px / diag;
    }
    Eigen::Matrix2d axes;
    axes.col(0) = a1;
    axes.col(1) = a2;
    if (std::abs(axes.determinant()) < 1e-6) return result;
    shape.parallelogram = true;
    shape.to_ab = axes.inverse();
    shape.half_extent = std::max(std::abs(a1.x()) + std::abs(a2.x()), std::abs(a1.y()) + std::abs(a2.y()));
    // Smaller distance from the centre to a side of the parallelogram.
    const double area = std::abs(axes.determinant());
    shape.half_width = std::min(area / a1.norm(), area / a2.norm());
  }
  const double max_shift = options.max_shift_fraction * std::max(shape.half_width, 0.75);
  Eigen::Vector2d centre = initial;
  Window window;
  Eigen::Matrix2d cov_unscaled;
  double cost = 0.0;
  bool ok = false;
  for (int pass = 0; pass < 2; ++pass) {
    if (!CollectWindow(gray, centre, shape, &window)) return result;
    FitAmplitude(options.model, window, &p);
    cost = Solve(options.model, window, options.max_iterations, &p, &cov_unscaled, &ok);
    if (!ok || !p.allFinite()) return result;
    const Eigen::Vector2d shift(p[0], p[1]);
    if (pass == 1 || shift.norm() <= options.recenter_threshold_px) break;
    if ((centre + shift - initial).norm() > max_shift) break;
    centre += shift;
    p[0] = 0.0;
    p[1] = 0.0;
  }
  const Eigen::Vector2d pixel = centre + Eigen::Vector2d(p[0], p[1]);
  const int n = window.Size();
  const double contrast = std::abs(2.0 * p[5]);
  const double rms = std::sqrt(cost / n);
  result.contrast = contrast;
  result.edge_width_px = 1.0 / p[6];
  result.relative_residual = contrast > 0 ? rms / contrast : 1.0;
  result.angle1 = p[2];
  result.angle2 = p[3];
  double angle = std::fmod(std::abs(p[2] - p[3]), M_PI);
  angle = std::min(angle, M_PI - angle) * 180.0 / M_PI;
  if ((pixel - initial).norm() > max_shift) return result;
  if (contrast < options.min_contrast) return result;
  if (angle < options.min_edge_angle_deg) return result;
  if (result.relative_residual > options.max_relative_residual) return result;
  if (result.edge_width_px > std::max(shape.half_width, 1.0)) return result;
  const double noise_var = cost / std::max(n - kNumParams, 1);
  const double var = 0.5 * noise_var * cov_unscaled.trace();
  if (!(var >= 0.0) || !std::isfinite(var)) return result;
  result.ok = true;
  result.pixel = pixel;
  result.sigma_px = std::sqrt(var);
  return result;
}

}  // namespace rigcal
