#include "rigcal/detection/corner_refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include <Eigen/Dense>

#include "lane_math.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using internal::ExpNonPositive;
using internal::kLanes;
using internal::UseAvx2;

// Parameters: cx, cy (relative to the window centre), t1, t2, a, b, k.
constexpr int kNumParams = 7;
constexpr double kMaxSharpness = 2.75;
using Params = Eigen::Matrix<double, kNumParams, 1>;
using Matrix7 = Eigen::Matrix<double, kNumParams, kNumParams>;


// The window's pixels, padded with zero-mask pixels to a multiple of kLanes.
struct Window {
  std::vector<float> dx, dy, value, mask;  // offsets from the centre (pixels), grey levels, 1 / 0
  int size = 0;                            // pixels with mask 1
  int Padded() const { return static_cast<int>(mask.size()); }
};

// Window shape: a disc of `radius` (axes empty) or the parallelogram
// |a|, |b| <= 1 in p - centre = a * axis1 + b * axis2.
struct WindowShape {
  double radius = 0.0;
  bool parallelogram = false;
  Eigen::Matrix2d to_ab = Eigen::Matrix2d::Identity();  // (p - centre) -> (a, b)
  double half_extent = 0.0;  // bounding half-size, pixels
  double half_width = 0.0;   // smaller half-width, pixels
  // Parallelogram only, when in (0, 1): keep the cross |a| <= cross or |b| <= cross.
  double cross = 0.0;
};

// Pixels of the window around `centre` (clipped to the image); false when
// fewer than 60% of it lie on the image or fewer than 12 pixels remain.
bool CollectWindow(const cv::Mat& gray, const Eigen::Vector2d& centre, const WindowShape& shape,
                   Window* window) {
  const double r = shape.half_extent;
  window->dx.clear();
  window->dy.clear();
  window->value.clear();
  window->mask.clear();
  int total = 0;
  const int fx0 = static_cast<int>(std::floor(centre.x() - r)), fx1 = static_cast<int>(std::ceil(centre.x() + r));
  const int fy0 = static_cast<int>(std::floor(centre.y() - r)), fy1 = static_cast<int>(std::ceil(centre.y() + r));
  const double r2 = shape.radius * shape.radius;
  const double m00 = shape.to_ab(0, 0), m01 = shape.to_ab(0, 1), m10 = shape.to_ab(1, 0), m11 = shape.to_ab(1, 1);
  for (int y = fy0; y <= fy1; ++y) {
    const double ddy = y - centre.y();
    // The row's span of the shape, [lo, hi] in x - centre.x().
    double lo = -r - 1, hi = r + 1;
    if (!shape.parallelogram) {
      const double h2 = r2 - ddy * ddy;
      if (h2 < 0) continue;
      hi = std::sqrt(h2);
      lo = -hi;
    } else {
      // |m00 dx + m01 dy| <= 1 and |m10 dx + m11 dy| <= 1.
      for (const auto& [mx, my] : {std::pair<double, double>{m00, m01}, {m10, m11}}) {
        const double c = my * ddy;
        if (std::abs(mx) < 1e-12) {
          if (std::abs(c) > 1.0) lo = hi + 1;
          continue;
        }
        const double a = (-1.0 - c) / mx, b = (1.0 - c) / mx;
        lo = std::max(lo, std::min(a, b));
        hi = std::min(hi, std::max(a, b));
      }
    }
    const int x0 = std::max(fx0, static_cast<int>(std::ceil(centre.x() + lo)));
    const int x1 = std::min(fx1, static_cast<int>(std::floor(centre.x() + hi)));
    if (x1 < x0) continue;
    const bool cross = shape.parallelogram && shape.cross > 0.0 && shape.cross < 1.0;
    auto in_cross = [&](int x) {
      const double ddx = x - centre.x();
      return std::abs(m00 * ddx + m01 * ddy) <= shape.cross ||
             std::abs(m10 * ddx + m11 * ddy) <= shape.cross;
    };
    if (!cross) {
      total += x1 - x0 + 1;
    } else {
      for (int x = x0; x <= x1; ++x) total += in_cross(x);
    }
    if (y < 0 || y >= gray.rows) continue;
    const uint8_t* row = gray.ptr<uint8_t>(y);
    for (int x = std::max(x0, 0); x <= std::min(x1, gray.cols - 1); ++x) {
      if (cross && !in_cross(x)) continue;
      window->dx.push_back(static_cast<float>(x - centre.x()));
      window->dy.push_back(static_cast<float>(ddy));
      window->value.push_back(row[x]);
    }
  }
  window->size = static_cast<int>(window->value.size());
  window->mask.assign(window->size, 1.0f);
  while (window->mask.size() % kLanes != 0) {
    window->dx.push_back(0.0f);
    window->dy.push_back(0.0f);
    window->value.push_back(0.0f);
    window->mask.push_back(0.0f);
  }
  return window->size >= 12 && window->size >= 0.6 * total;
}


// Edge profile (tanh for the X-junction, (1 + tanh) / 2 for the L-corner)
// and its derivative.
template <CornerModel kModel>
RIGCAL_ALWAYS_INLINE void Profile(float t, float* s, float* ds) {
  const float e = ExpNonPositive(-2.0f * std::fabs(t));
  const float th = std::copysign((1.0f - e) / (1.0f + e), t);
  if (kModel == CornerModel::kXJunction) {
    *s = th;
    *ds = 1.0f - th * th;
  } else {
    *s = 0.5f * (1.0f + th);
    *ds = 0.5f * (1.0f - th * th);
  }
}

// Cost, J^T r and J^T J (upper triangle) at one parameter vector.
struct Normal {
  double cost = 0.0;
  Params jtr = Params::Zero();
  Matrix7 jtj = Matrix7::Zero();
};

// Indices of the 28 upper-triangle entries of J^T J in the accumulators.
constexpr int kNumSums = 1 + kNumParams + kNumParams * (kNumParams + 1) / 2;

// One pass over the window: residuals r = a + b f1 f2 - value, the Jacobian
// rows (d r / d params) and their sums, per lane.
template <CornerModel kModel>
RIGCAL_ALWAYS_INLINE void EvaluateBody(const Window& w, const Params& p, Normal* out) {
  const float cx = static_cast<float>(p[0]), cy = static_cast<float>(p[1]);
  const float c1 = static_cast<float>(std::cos(p[2])), s1 = static_cast<float>(std::sin(p[2]));
  const float c2 = static_cast<float>(std::cos(p[3])), s2 = static_cast<float>(std::sin(p[3]));
  const float a = static_cast<float>(p[4]), b = static_cast<float>(p[5]), k = static_cast<float>(p[6]);
  alignas(32) float acc[kNumSums][kLanes] = {};
  const int n = w.Padded();
  const float* __restrict dx = w.dx.data();
  const float* __restrict dy = w.dy.data();
  const float* __restrict value = w.value.data();
  const float* __restrict mask = w.mask.data();
  for (int i = 0; i < n; i += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      const float m = mask[i + l];
      const float ex = dx[i + l] - cx, ey = dy[i + l] - cy;
      const float d1 = c1 * ex + s1 * ey, d2 = c2 * ex + s2 * ey;
      const float q1 = c1 * ey - s1 * ex, q2 = c2 * ey - s2 * ex;
      float f1, g1, f2, g2;
      Profile<kModel>(k * d1, &f1, &g1);
      Profile<kModel>(k * d2, &f2, &g2);
      const float f12 = f1 * f2;
      const float r = m * (a + b * f12 - value[i + l]);
      const float bg1 = m * b * f2 * g1, bg2 = m * b * f1 * g2;
      const float j0 = -k * (bg1 * c1 + bg2 * c2);
      const float j1 = -k * (bg1 * s1 + bg2 * s2);
      const float j2 = k * bg1 * q1;
      const float j3 = k * bg2 * q2;
      const float j4 = m;
      const float j5 = m * f12;
      const float j6 = bg1 * d1 + bg2 * d2;
      // Written out so that the lane loop vectorises: cost, J^T r, then
      // the upper triangle of J^T J row by row.
      acc[0][l] += r * r;
      acc[1][l] += j0 * r;
      acc[2][l] += j1 * r;
      acc[3][l] += j2 * r;
      acc[4][l] += j3 * r;
      acc[5][l] += j4 * r;
      acc[6][l] += j5 * r;
      acc[7][l] += j6 * r;
      acc[8][l] += j0 * j0; acc[9][l] += j0 * j1; acc[10][l] += j0 * j2; acc[11][l] += j0 * j3;
      acc[12][l] += j0 * j4; acc[13][l] += j0 * j5; acc[14][l] += j0 * j6;
      acc[15][l] += j1 * j1; acc[16][l] += j1 * j2; acc[17][l] += j1 * j3; acc[18][l] += j1 * j4;
      acc[19][l] += j1 * j5; acc[20][l] += j1 * j6;
      acc[21][l] += j2 * j2; acc[22][l] += j2 * j3; acc[23][l] += j2 * j4; acc[24][l] += j2 * j5;
      acc[25][l] += j2 * j6;
      acc[26][l] += j3 * j3; acc[27][l] += j3 * j4; acc[28][l] += j3 * j5; acc[29][l] += j3 * j6;
      acc[30][l] += j4 * j4; acc[31][l] += j4 * j5; acc[32][l] += j4 * j6;
      acc[33][l] += j5 * j5; acc[34][l] += j5 * j6;
      acc[35][l] += j6 * j6;
    }
  }
  double sums[kNumSums];
  for (int s = 0; s < kNumSums; ++s) {
    double t = 0.0;
    for (int l = 0; l < kLanes; ++l) t += acc[s][l];
    sums[s] = t;
  }
  out->cost = sums[0];
  int s = 1;
  for (int u = 0; u < kNumParams; ++u) out->jtr[u] = sums[s++];
  for (int u = 0; u < kNumParams; ++u) {
    for (int v = u; v < kNumParams; ++v) {
      out->jtj(u, v) = sums[s];
      out->jtj(v, u) = sums[s++];
    }
  }
}


template <CornerModel kModel>
void EvaluateBaseline(const Window& w, const Params& p, Normal* out) {
  EvaluateBody<kModel>(w, p, out);
}

#ifdef RIGCAL_AVX2_DISPATCH
template <CornerModel kModel>
__attribute__((target("avx2"))) void EvaluateAvx2(const Window& w, const Params& p, Normal* out) {
  EvaluateBody<kModel>(w, p, out);
}
#endif

void Evaluate(CornerModel model, const Window& w, const Params& p, Normal* out) {
#ifdef RIGCAL_AVX2_DISPATCH
  if (UseAvx2()) {
    if (model == CornerModel::kXJunction) {
      EvaluateAvx2<CornerModel::kXJunction>(w, p, out);
    } else {
      EvaluateAvx2<CornerModel::kLCorner>(w, p, out);
    }
    return;
  }
#endif
  if (model == CornerModel::kXJunction) {
    EvaluateBaseline<CornerModel::kXJunction>(w, p, out);
  } else {
    EvaluateBaseline<CornerModel::kLCorner>(w, p, out);
  }
}

// Linear least squares for a, b with the other parameters fixed, from the
// sums at p (residuals r = a + b f - v, with j4 = 1 and j5 = f).
void FitAmplitude(const Normal& nq, Params* p) {
  const double n = nq.jtj(4, 4), sf = nq.jtj(4, 5), sff = nq.jtj(5, 5);
  const double a = (*p)[4], b = (*p)[5];
  // sum v = a n + b sf - sum r, sum f v = a sf + b sff - sum f r.
  const double sv = a * n + b * sf - nq.jtr[4], sfv = a * sf + b * sff - nq.jtr[5];
  const double det = n * sff - sf * sf;
  if (std::abs(det) < 1e-9) {
    (*p)[4] = sv / std::max(n, 1.0);
    (*p)[5] = 0.0;
    return;
  }
  (*p)[5] = (n * sfv - sf * sv) / det;
  (*p)[4] = (sv - (*p)[5] * sf) / n;
}

// Solves (A) x = rhs for a symmetric positive definite 7x7 A by Cholesky;
// false when A is not positive definite.
bool SolveSpd(const Matrix7& a, const Params& rhs, Params* x, Matrix7* l_out = nullptr) {
  Matrix7 l = Matrix7::Zero();
  for (int j = 0; j < kNumParams; ++j) {
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 1e-300)) return false;
    const double ljj = std::sqrt(d);
    l(j, j) = ljj;
    for (int i = j + 1; i < kNumParams; ++i) {
      double s = a(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / ljj;
    }
  }
  Params y;
  for (int i = 0; i < kNumParams; ++i) {
    double s = rhs[i];
    for (int k = 0; k < i; ++k) s -= l(i, k) * y[k];
    y[i] = s / l(i, i);
  }
  for (int i = kNumParams - 1; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < kNumParams; ++k) s -= l(k, i) * (*x)[k];
    (*x)[i] = s / l(i, i);
  }
  if (l_out) *l_out = l;
  return x->allFinite();
}

// Levenberg-Marquardt on one window from p with its sums `nq` (updated to
// the final parameters); returns false when a step fails numerically.
//
// `coarse`: stop once a step moves the corner less than 0.02 px (used before
// re-centring the window, whose fit then converges fully).
bool Solve(CornerModel model, const Window& w, int max_iterations, bool coarse, Params* p, Normal* nq) {
  const double move_tol = coarse ? 2e-2 : 2e-3, rel_tol = coarse ? 1e-2 : 1e-4;
  double lambda = 1e-3;
  Normal trial;
  for (int it = 0; it < max_iterations; ++it) {
    bool improved = false, converged = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Matrix7 a = nq->jtj;
      a.diagonal() += lambda * nq->jtj.diagonal().cwiseMax(1e-9);
      Params step;
      if (!SolveSpd(a, -nq->jtr, &step)) {
        lambda *= 5.0;
        continue;
      }
      Params candidate = *p + step;
      // Edge sharpness bounds: an edge is never sharper than the pixel's own
      // footprint (a box, std 1/sqrt(12) px across the edge at any
      // orientation; tanh(k d) matches that Gaussian for k = 0.8 / 0.29).
      // Without the bound a sharp axis-aligned edge leaves k and the
      // position confounded (one row of mixed pixels).
      candidate[6] = std::clamp(candidate[6], 0.05, kMaxSharpness);
      Evaluate(model, w, candidate, &trial);
      const double moved = step.head<2>().norm();
      if (trial.cost < nq->cost) {
        const double rel = (nq->cost - trial.cost) / std::max(nq->cost, 1e-12);
        *p = candidate;
        *nq = trial;
        lambda = std::max(lambda / 3.0, 1e-7);
        improved = true;
        converged = moved < move_tol && rel < rel_tol;
      } else if (moved < move_tol) {
        // A step this small that does not lower the cost: at the minimum, to
        // the precision of the single-precision sums.
        converged = true;
        break;
      } else {
        lambda *= 5.0;
      }
    }
    if (!improved || converged) break;
  }
  return p->allFinite();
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
  if (!(cross_half_width >= 0.0 && cross_half_width <= 0.5)) {
    fail("cross_half_width", cross_half_width, "in [0, 0.5]");
  }
}

CornerRefinementResult RefineCorner(const cv::Mat& gray, const Eigen::Vector2d& initial,
                                    const Eigen::Vector2d& edge_dir1,
                                    const Eigen::Vector2d& edge_dir2,
                                    const CornerRefinementOptions& options) {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "RefineCorner needs an 8-bit grey image";
  CornerRefinementResult result;
  result.pixel = initial;
  if (!initial.allFinite() || !edge_dir1.allFinite() || !edge_dir2.allFinite() ||
      edge_dir1.norm() < 1e-9 || edge_dir2.norm() < 1e-9) {
    return result;
  }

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
    if (options.cross_half_width > 0.0) {
      shape.cross = options.cross_half_width * edge_dir1.norm() / a1.norm();
    }
  }
  const double max_shift = options.max_shift_fraction * std::max(shape.half_width, 0.75);
  Eigen::Vector2d centre = initial;
  thread_local Window window;  // reused: no allocation per corner
  Normal nq;
  // Pass 0 fits coarsely around the initial estimate; when the corner moved
  // more than recenter_threshold_px the window is re-centred on it and pass 1
  // fits to convergence there, else pass 0's fit converges in place.
  for (int pass = 0; pass < 2; ++pass) {
    if (!CollectWindow(gray, centre, shape, &window)) return result;
    if (pass == 0) {
      // a, b by linear least squares, from the sums at a = 0, b = 1; then the
      // sums afresh (the update of the sums would cancel badly from there).
      p[4] = 0.0;
      p[5] = 1.0;
      Evaluate(options.model, window, p, &nq);
      FitAmplitude(nq, &p);
    }
    Evaluate(options.model, window, p, &nq);
    if (!Solve(options.model, window, options.max_iterations, pass == 0, &p, &nq)) return result;
    if (pass == 1) break;
    const Eigen::Vector2d shift(p[0], p[1]);
    if (shift.norm() <= options.recenter_threshold_px || (centre + shift - initial).norm() > max_shift) {
      if (!Solve(options.model, window, options.max_iterations, false, &p, &nq)) return result;
      break;
    }
    centre += shift;
    p[0] = 0.0;
    p[1] = 0.0;
  }
  const double cost = nq.cost;
  Matrix7 l;
  Params unused;
  if (!SolveSpd(nq.jtj, Params::Zero(), &unused, &l)) return result;
  // (J^T J)^-1's top-left 2x2 from the Cholesky factor: columns 0, 1 of L^-T L^-1.
  Eigen::Matrix2d cov_unscaled;
  {
    const Matrix7 linv = l.triangularView<Eigen::Lower>().solve(Matrix7::Identity());
    const Matrix7 inv = linv.transpose() * linv;
    cov_unscaled = inv.topLeftCorner<2, 2>();
  }
  if (!cov_unscaled.allFinite()) return result;
  const Eigen::Vector2d pixel = centre + Eigen::Vector2d(p[0], p[1]);
  const int n = window.size;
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
