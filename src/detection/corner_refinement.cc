#include "rigcal/detection/corner_refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Dense>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

#if defined(__GNUC__)
#define RIGCAL_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define RIGCAL_ALWAYS_INLINE inline
#endif

constexpr int kNumParams = 7;
constexpr double kMaxSharpness = 2.75;  // cx, cy (relative to the window centre), t1, t2, a, b, k
using Params = Eigen::Matrix<double, kNumParams, 1>;

// The window's pixels and, per pixel, the model's terms at the last
// evaluated parameters (kept so that an accepted Levenberg-Marquardt step
// builds its normal equations without evaluating the profiles again).
struct Window {
  std::vector<double> dx, dy, value;  // pixel offsets from the centre, grey levels
  // Scratch, Size() each: profiles f1, f2, their derivatives g1, g2, the
  // distances d1, d2 along the normals and q1, q2 along the edges, residual r.
  std::vector<double> f1, f2, g1, g2, d1, d2, q1, q2, r;
  // Jacobian, column-major Size() x kNumParams.
  std::vector<double> jac;
  int Size() const { return static_cast<int>(value.size()); }
  void ResizeScratch() {
    const size_t n = value.size();
    for (auto* v : {&f1, &f2, &g1, &g2, &d1, &d2, &q1, &q2, &r}) v->resize(n);
    jac.resize(n * kNumParams);
  }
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
  window->ResizeScratch();
  return window->Size() >= 12 && window->Size() >= 0.6 * total;
}

// exp(x) for x <= 0 (inlined, branch-free; relative error below 1e-15):
// x = n ln2 + r with |r| <= ln2 / 2, exp(r) by its Taylor series to degree
// 13, 2^n from the exponent bits. Arguments below -700 give exp(-700).
RIGCAL_ALWAYS_INLINE double ExpNonPositive(double x) {
  // max(x, -700) without a branch (so that the loops calling this
  // vectorise); off by ~1e-13 at most, which exp turns into a relative 1e-13.
  x = 0.5 * ((x - 700.0) + std::fabs(x + 700.0));
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  // Round to nearest by the 1.5 * 2^52 trick (no libm call); n in [-1010, 0].
  constexpr double kShift = 6755399441055744.0;
  const double shifted = x * kLog2e + kShift;
  const double n = shifted - kShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double e = 1.0 / 6227020800.0;  // 1/13!
  e = e * r + 1.0 / 479001600.0;
  e = e * r + 1.0 / 39916800.0;
  e = e * r + 1.0 / 3628800.0;
  e = e * r + 1.0 / 362880.0;
  e = e * r + 1.0 / 40320.0;
  e = e * r + 1.0 / 5040.0;
  e = e * r + 1.0 / 720.0;
  e = e * r + 1.0 / 120.0;
  e = e * r + 1.0 / 24.0;
  e = e * r + 1.0 / 6.0;
  e = e * r + 0.5;
  e = e * r + 1.0;
  e = e * r + 1.0;
  uint64_t bits;
  std::memcpy(&bits, &shifted, sizeof bits);  // low bits: n in two's complement
  bits = (bits + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return e * scale;
}

RIGCAL_ALWAYS_INLINE double FastTanh(double t) {
  const double e = ExpNonPositive(-2.0 * std::fabs(t));
  return std::copysign((1.0 - e) / (1.0 + e), t);
}

// Profile and its derivative with respect to its argument.
RIGCAL_ALWAYS_INLINE void Profile(CornerModel model, double t, double* s, double* ds) {
  const double th = FastTanh(t);
  if (model == CornerModel::kXJunction) {
    *s = th;
    *ds = 1.0 - th * th;
  } else {
    *s = 0.5 * (1.0 + th);
    *ds = 0.5 * (1.0 - th * th);
  }
}

// Profiles for every pixel (restrict-qualified parameters, so that the loop
// vectorises without alias checks).
template <CornerModel kModel>
void ProfilesKernel(int n, double cx, double cy, double c1, double s1, double c2, double s2, double k,
                    const double* __restrict dx, const double* __restrict dy, double* __restrict f1,
                    double* __restrict f2, double* __restrict g1, double* __restrict g2,
                    double* __restrict d1, double* __restrict d2, double* __restrict q1,
                    double* __restrict q2) {
  for (int i = 0; i < n; ++i) {
    const double ex = dx[i] - cx, ey = dy[i] - cy;
    const double e1 = c1 * ex + s1 * ey, e2 = c2 * ex + s2 * ey;
    d1[i] = e1;
    d2[i] = e2;
    q1[i] = -s1 * ex + c1 * ey;
    q2[i] = -s2 * ex + c2 * ey;
    Profile(kModel, k * e1, &f1[i], &g1[i]);
    Profile(kModel, k * e2, &f2[i], &g2[i]);
  }
}

// Profiles at p for every pixel of the window (into its scratch).
template <CornerModel kModel>
void Profiles(Window* w, const Params& p) {
  ProfilesKernel<kModel>(w->Size(), p[0], p[1], std::cos(p[2]), std::sin(p[2]), std::cos(p[3]),
                         std::sin(p[3]), p[6], w->dx.data(), w->dy.data(), w->f1.data(), w->f2.data(),
                         w->g1.data(), w->g2.data(), w->d1.data(), w->d2.data(), w->q1.data(),
                         w->q2.data());
}

// Sum of squared residuals at p; leaves the per-pixel terms in w's scratch.
double Cost(CornerModel model, Window* w, const Params& p) {
  if (model == CornerModel::kXJunction) {
    Profiles<CornerModel::kXJunction>(w, p);
  } else {
    Profiles<CornerModel::kLCorner>(w, p);
  }
  const double a = p[4], b = p[5];
  const int n = w->Size();
  const double* __restrict f1 = w->f1.data();
  const double* __restrict f2 = w->f2.data();
  const double* __restrict value = w->value.data();
  double* __restrict res = w->r.data();
  for (int i = 0; i < n; ++i) res[i] = a + b * f1[i] * f2[i] - value[i];
  double cost = 0.0;
  for (int i = 0; i < n; ++i) cost += res[i] * res[i];
  return cost;
}

// Jacobian columns j0..j6 (n each, consecutive in `jac`) from the per-pixel terms.
void JacobianKernel(int n, double c1, double s1, double c2, double s2, double b, double k,
                    const double* __restrict f1, const double* __restrict f2,
                    const double* __restrict g1, const double* __restrict g2,
                    const double* __restrict d1, const double* __restrict d2,
                    const double* __restrict q1, const double* __restrict q2,
                    double* __restrict j0, double* __restrict j1, double* __restrict j2,
                    double* __restrict j3, double* __restrict j4, double* __restrict j5,
                    double* __restrict j6) {
  for (int i = 0; i < n; ++i) {
    const double bf2g1 = b * f2[i] * g1[i], bf1g2 = b * f1[i] * g2[i];
    j0[i] = -k * (bf2g1 * c1 + bf1g2 * c2);
    j1[i] = -k * (bf2g1 * s1 + bf1g2 * s2);
    j2[i] = k * bf2g1 * q1[i];
    j3[i] = k * bf1g2 * q2[i];
    j4[i] = 1.0;
    j5[i] = f1[i] * f2[i];
    j6[i] = bf2g1 * d1[i] + bf1g2 * d2[i];
  }
}

// Normal equations J^T J and J^T r at the parameters of the last Cost().
void NormalEquations(Window* w, const Params& p, Eigen::Matrix<double, kNumParams, kNumParams>* jtj,
                     Params* jtr) {
  const int n = w->Size();
  JacobianKernel(n, std::cos(p[2]), std::sin(p[2]), std::cos(p[3]), std::sin(p[3]), p[5], p[6],
                 w->f1.data(), w->f2.data(), w->g1.data(), w->g2.data(), w->d1.data(), w->d2.data(),
                 w->q1.data(), w->q2.data(), &w->jac[0], &w->jac[n], &w->jac[2 * n], &w->jac[3 * n],
                 &w->jac[4 * n], &w->jac[5 * n], &w->jac[6 * n]);
  const double* j0 = w->jac.data();
  // The upper triangle by column dot products (Eigen's vectorised reductions;
  // a general matrix product costs more at these sizes), mirrored.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kNumParams>> jm(j0, n, kNumParams);
  const Eigen::Map<const Eigen::VectorXd> rm(w->r.data(), n);
  for (int u = 0; u < kNumParams; ++u) {
    (*jtr)[u] = jm.col(u).dot(rm);
    for (int v = u; v < kNumParams; ++v) {
      const double x = jm.col(u).dot(jm.col(v));
      (*jtj)(u, v) = x;
      (*jtj)(v, u) = x;
    }
  }
}

// Linear least squares for a, b with the other parameters fixed.
void FitAmplitude(CornerModel model, Window* w, Params* p) {
  if (model == CornerModel::kXJunction) {
    Profiles<CornerModel::kXJunction>(w, *p);
  } else {
    Profiles<CornerModel::kLCorner>(w, *p);
  }
  double n = 0, sf = 0, sff = 0, sv = 0, sfv = 0;
  for (int i = 0; i < w->Size(); ++i) {
    const double f = w->f1[i] * w->f2[i];
    n += 1;
    sf += f;
    sff += f * f;
    sv += w->value[i];
    sfv += f * w->value[i];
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
//
// `coarse`: stop once a step moves the corner less than 0.02 px (used before
// re-centring the window, whose fit then converges fully).
double Solve(CornerModel model, Window* w, int max_iterations, bool coarse, Params* p,
             Eigen::Matrix2d* cov_unscaled, bool* ok) {
  const double move_tol = coarse ? 2e-2 : 2e-3, rel_tol = coarse ? 1e-2 : 1e-4;
  Eigen::Matrix<double, kNumParams, kNumParams> jtj;
  Params jtr;
  double cost = Cost(model, w, *p);
  NormalEquations(w, *p, &jtj, &jtr);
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
      // The normal equations only for an accepted step.
      const double new_cost = Cost(model, w, candidate);
      if (new_cost < cost) {
        const double moved = step.head<2>().norm();
        const double rel = (cost - new_cost) / std::max(cost, 1e-12);
        *p = candidate;
        cost = new_cost;
        lambda = std::max(lambda / 3.0, 1e-7);
        improved = true;
        if (moved < move_tol && rel < rel_tol) {
          // Converged: the normal equations of the previous point (at most
          // move_tol away) serve for the covariance.
          it = max_iterations;
        } else {
          NormalEquations(w, *p, &jtj, &jtr);
        }
      } else {
        lambda *= 5.0;
      }
    }
    if (!improved) break;
  }
  if (coarse) return cost;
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
  // Pass 0 fits coarsely around the initial estimate; when the corner moved
  // more than recenter_threshold_px the window is re-centred on it and pass 1
  // fits to convergence there, else pass 0's fit converges in place.
  for (int pass = 0; pass < 2; ++pass) {
    if (!CollectWindow(gray, centre, shape, &window)) return result;
    FitAmplitude(options.model, &window, &p);
    cost = Solve(options.model, &window, options.max_iterations, pass == 0, &p, &cov_unscaled, &ok);
    if (!ok || !p.allFinite()) return result;
    if (pass == 1) break;
    const Eigen::Vector2d shift(p[0], p[1]);
    if (shift.norm() <= options.recenter_threshold_px || (centre + shift - initial).norm() > max_shift) {
      cost = Solve(options.model, &window, options.max_iterations, false, &p, &cov_unscaled, &ok);
      if (!ok || !p.allFinite()) return result;
      break;
    }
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
