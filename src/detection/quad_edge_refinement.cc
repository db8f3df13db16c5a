// RefineQuadByEdges (corner_refinement.h): a tag's four corners from
// straight-edge fits of its sides.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include <Eigen/Dense>

#include "lane_math.h"
#include "rigcal/detection/corner_refinement.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

using internal::ExpNonPositive;
using internal::kLanes;
using internal::UseAvx2;

constexpr int kEdgeParams = 6;  // t0, t1, t2, A, B, blur
using EdgeParams = Eigen::Matrix<double, kEdgeParams, 1>;
using EdgeMatrix = Eigen::Matrix<double, kEdgeParams, kEdgeParams>;

// min(a, b) for a, b >= 0 on the bit patterns (unsigned order = float
// order for non-negative floats; an integer comparison vectorises).
RIGCAL_ALWAYS_INLINE float MinNonNegative(float a, float b) {
  uint32_t ia, ib;
  std::memcpy(&ia, &a, sizeof ia);
  std::memcpy(&ib, &b, sizeof ib);
  const uint32_t m = ia < ib ? ia : ib;
  float out;
  std::memcpy(&out, &m, sizeof out);
  return out;
}

// The first and second antiderivatives of the standard normal CDF at x,
// branch-free in single precision: Psi1(x) = x Phi(x) + phi(x),
// Psi2(x) = ((x^2 + 1) Phi(x) + x phi(x)) / 2. For x > 0 from x's mirror
// image (Psi1(x) = x + Psi1(-x), Psi2(x) = (x^2 + 1) / 2 - Psi2(-x)), so
// that the approximated parts stay small. Phi by Abramowitz & Stegun
// 26.2.17 (absolute error < 7.5e-8); |x| capped at 12.6 inside the
// exponential (phi(12.6) ~ 1e-35, no denormals).
RIGCAL_ALWAYS_INLINE void NormalAntiderivatives(float x, float* psi1, float* psi2) {
  const float ax = std::fabs(x), y = -ax;
  const float axc = MinNonNegative(ax, 12.6f);
  const float phi = 0.39894228f * ExpNonPositive(-0.5f * axc * axc);
  const float t = 1.0f / (1.0f + 0.2316419f * ax);
  const float cdf =
      phi * t * (0.319381530f + t * (-0.356563782f + t * (1.781477937f + t * (-1.821255978f + t * 1.330274429f))));
  const float p1 = y * cdf + phi;
  const float p2 = 0.5f * ((ax * ax + 1.0f) * cdf + y * phi);
  const float pos = 0.5f * (x + ax);               // max(x, 0), exact
  const float up = 0.5f + std::copysign(0.5f, x);  // 1 for x >= +0, else 0
  *psi1 = p1 + pos;
  *psi2 = p2 + up * (0.5f * (x * x + 1.0f) - 2.0f * p2);
}

// The strip's pixels, padded with zero-mask pixels to a multiple of kLanes.
struct EdgeStrip {
  std::vector<float> s, t, value, mask;  // along the side from its start, across (inwards), grey, 1 / 0
  int size = 0;
  void Clear() {
    s.clear();
    t.clear();
    value.clear();
    mask.clear();
    size = 0;
  }
  void Add(double ps, double pt, double v, float m = 1.0f) {
    s.push_back(static_cast<float>(ps));
    t.push_back(static_cast<float>(pt));
    value.push_back(static_cast<float>(v));
    mask.push_back(m);
  }
  void Pad() {
    size = static_cast<int>(mask.size());
    while (mask.size() % kLanes != 0) Add(0, 0, 0, 0.0f);
  }
};

struct EdgeFit {
  bool ok = false;
  EdgeParams q = EdgeParams::Zero();
  EdgeMatrix cov = EdgeMatrix::Zero();  // of q, noise variance included
};

constexpr int kEdgeSums = 1 + kEdgeParams + kEdgeParams * (kEdgeParams + 1) / 2;

// Residuals r = A + B P(d) - value with d = t - t0 - t1 s - t2 s^2 / L, P
// the step seen through a square pixel (its footprint across the edge: the
// sum of uniform widths wa = |n_x|, wb = |n_y|) and a Gaussian of std
// sigma, i.e. sigma^2 / (wa wb) times the fourth difference of Psi2 at
// (d +- (wa +- wb) / 2) / sigma; its Jacobian and sums, per lane as Evaluate.
RIGCAL_ALWAYS_INLINE double EdgeNormalBody(const EdgeStrip& w, double length, double wa, double wb,
                                           const EdgeParams& q, EdgeMatrix* jtj, EdgeParams* jtr) {
  const float t0 = static_cast<float>(q[0]), t1 = static_cast<float>(q[1]), t2 = static_cast<float>(q[2]);
  const float a = static_cast<float>(q[3]), b = static_cast<float>(q[4]), sigma = static_cast<float>(q[5]);
  const float inv_len = static_cast<float>(1.0 / length), inv_sigma = 1.0f / sigma;
  const float c0 = static_cast<float>(0.5 * (wa + wb)), c1 = static_cast<float>(0.5 * (wa - wb));
  const float norm = static_cast<float>(1.0 / (wa * wb));
  alignas(32) float acc[kEdgeSums][kLanes] = {};
  const int n = static_cast<int>(w.mask.size());
  const float* __restrict ps = w.s.data();
  const float* __restrict pt = w.t.data();
  const float* __restrict value = w.value.data();
  const float* __restrict mask = w.mask.data();
  for (int i = 0; i < n; i += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      const float m = mask[i + l], s = ps[i + l], s2 = s * s * inv_len;
      const float d = pt[i + l] - t0 - t1 * s - t2 * s2;
      const float x0 = (d + c0) * inv_sigma, x1 = (d + c1) * inv_sigma;
      const float x2 = (d - c1) * inv_sigma, x3 = (d - c0) * inv_sigma;
      float a0, b0, a1, b1, a2, b2, a3, b3;
      NormalAntiderivatives(x0, &a0, &b0);
      NormalAntiderivatives(x1, &a1, &b1);
      NormalAntiderivatives(x2, &a2, &b2);
      NormalAntiderivatives(x3, &a3, &b3);
      const float sum1 = a0 - a1 - a2 + a3, sum2 = b0 - b1 - b2 + b3;
      const float sumx1 = x0 * a0 - x1 * a1 - x2 * a2 + x3 * a3;
      const float p = sigma * sigma * norm * sum2;
      const float dp = sigma * norm * sum1;
      const float dps = sigma * norm * (2.0f * sum2 - sumx1);
      const float r = m * (a + b * p - value[i + l]);
      const float bdp = m * b * dp;
      const float j0 = -bdp, j1 = -bdp * s, j2 = -bdp * s2, j3 = m, j4 = m * p, j5 = m * b * dps;
      acc[0][l] += r * r;
      acc[1][l] += j0 * r;
      acc[2][l] += j1 * r;
      acc[3][l] += j2 * r;
      acc[4][l] += j3 * r;
      acc[5][l] += j4 * r;
      acc[6][l] += j5 * r;
      acc[7][l] += j0 * j0; acc[8][l] += j0 * j1; acc[9][l] += j0 * j2; acc[10][l] += j0 * j3;
      acc[11][l] += j0 * j4; acc[12][l] += j0 * j5;
      acc[13][l] += j1 * j1; acc[14][l] += j1 * j2; acc[15][l] += j1 * j3; acc[16][l] += j1 * j4;
      acc[17][l] += j1 * j5;
      acc[18][l] += j2 * j2; acc[19][l] += j2 * j3; acc[20][l] += j2 * j4; acc[21][l] += j2 * j5;
      acc[22][l] += j3 * j3; acc[23][l] += j3 * j4; acc[24][l] += j3 * j5;
      acc[25][l] += j4 * j4; acc[26][l] += j4 * j5;
      acc[27][l] += j5 * j5;
    }
  }
  double sums[kEdgeSums];
  for (int k = 0; k < kEdgeSums; ++k) {
    double t = 0.0;
    for (int l = 0; l < kLanes; ++l) t += acc[k][l];
    sums[k] = t;
  }
  int k = 1;
  for (int u = 0; u < kEdgeParams; ++u) (*jtr)[u] = sums[k++];
  for (int u = 0; u < kEdgeParams; ++u) {
    for (int v = u; v < kEdgeParams; ++v) {
      (*jtj)(u, v) = sums[k];
      (*jtj)(v, u) = sums[k++];
    }
  }
  return sums[0];
}

double EdgeNormalBaseline(const EdgeStrip& w, double length, double wa, double wb, const EdgeParams& q,
                          EdgeMatrix* jtj, EdgeParams* jtr) {
  return EdgeNormalBody(w, length, wa, wb, q, jtj, jtr);
}

#ifdef RIGCAL_AVX2_DISPATCH
__attribute__((target("avx2"))) double EdgeNormalAvx2(const EdgeStrip& w, double length, double wa, double wb,
                                                      const EdgeParams& q, EdgeMatrix* jtj, EdgeParams* jtr) {
  return EdgeNormalBody(w, length, wa, wb, q, jtj, jtr);
}
#endif

double EdgeNormal(const EdgeStrip& w, double length, double wa, double wb, const EdgeParams& q, EdgeMatrix* jtj,
                  EdgeParams* jtr) {
#ifdef RIGCAL_AVX2_DISPATCH
  if (UseAvx2()) return EdgeNormalAvx2(w, length, wa, wb, q, jtj, jtr);
#endif
  return EdgeNormalBaseline(w, length, wa, wb, q, jtj, jtr);
}

EdgeFit FitEdge(const EdgeStrip& strip, double length, const Eigen::Vector2d& normal, const QuadEdgeRefinementOptions& o) {
  EdgeFit fit;
  const int n = strip.size;
  if (n < 3 * kEdgeParams) return fit;
  const double wa = std::max(std::abs(normal.x()), 0.1), wb = std::max(std::abs(normal.y()), 0.1);
  EdgeParams q;
  q << 0.0, 0.0, 0.0, 0.0, 1.0, 0.7;
  EdgeMatrix jtj, trial_jtj;
  EdgeParams jtr, trial_jtr;
  // A, B by linear least squares at the initial line, from the sums at
  // A = 0, B = 1 (sum r = sum P - sum v, sum P r = sum P^2 - sum P v).
  {
    EdgeNormal(strip, length, wa, wb, q, &jtj, &jtr);
    const double sp = jtj(3, 4), spp = jtj(4, 4);
    const double sv = sp - jtr[3], spv = spp - jtr[4];
    const double det = n * spp - sp * sp;
    if (!(std::abs(det) > 1e-9)) return fit;
    q[4] = (n * spv - sp * sv) / det;
    q[3] = (sv - q[4] * sp) / n;
  }
  double cost = EdgeNormal(strip, length, wa, wb, q, &jtj, &jtr);
  double lambda = 1e-3;
  for (int it = 0; it < o.max_iterations; ++it) {
    bool improved = false, converged = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      EdgeMatrix a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-9);
      const EdgeParams step = a.ldlt().solve(-jtr);
      if (!step.allFinite()) return fit;
      EdgeParams candidate = q + step;
      candidate[5] = std::clamp(candidate[5], 0.05, 3.0);
      const double new_cost = EdgeNormal(strip, length, wa, wb, candidate, &trial_jtj, &trial_jtr);
      const bool tiny = std::abs(step[0]) < 1e-3 && std::abs(step[1]) * length < 1e-3 &&
                        std::abs(step[2]) * length < 1e-3;
      if (new_cost < cost) {
        converged = tiny;
        q = candidate;
        cost = new_cost;
        jtj = trial_jtj;
        jtr = trial_jtr;
        lambda = std::max(lambda / 3.0, 1e-7);
        improved = true;
      } else if (tiny) {
        converged = true;  // at the minimum to the sums' precision
        break;
      } else {
        lambda *= 5.0;
      }
    }
    if (!improved || converged) break;
  }
  if (!q.allFinite() || std::abs(q[4]) < o.min_contrast) return fit;
  const EdgeMatrix inv = jtj.ldlt().solve(EdgeMatrix::Identity());
  if (!inv.allFinite()) return fit;
  fit.cov = inv * (cost / std::max(n - kEdgeParams, 1));
  fit.q = q;
  fit.ok = true;
  return fit;
}

}  // namespace

void QuadEdgeRefinementOptions::Check() const {
  auto fail = [](const char* name, double value, const char* what) {
    std::ostringstream s;
    s << "is " << value << "; must be " << what;
    throw InputError("", std::string("quad_edge_refinement.") + name, s.str());
  };
  if (!(border_fraction > 0.0 && border_fraction < 0.5)) fail("border_fraction", border_fraction, "in (0, 0.5)");
  if (!(min_half_width_px >= 0.5)) fail("min_half_width_px", min_half_width_px, ">= 0.5");
  if (max_iterations < 1) fail("max_iterations", max_iterations, ">= 1");
  if (!(min_contrast >= 0.0)) fail("min_contrast", min_contrast, ">= 0");
  if (!(max_shift_px > 0.0)) fail("max_shift_px", max_shift_px, "> 0");
}

QuadEdgeRefinementResult RefineQuadByEdges(const cv::Mat& gray, const std::array<Eigen::Vector2d, 4>& corners,
                                           const QuadEdgeRefinementOptions& options) {
  RIGCAL_CHECK(gray.type() == CV_8UC1) << "RefineQuadByEdges needs an 8-bit grey image";
  QuadEdgeRefinementResult result;
  result.corners = corners;
  for (const auto& c : corners)
    if (!c.allFinite()) return result;
  const Eigen::Vector2d centroid = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  // Side k runs from corner k to corner k + 1; per side its frame (origin,
  // unit direction u, unit normal n into the quadrilateral) and fit.
  std::array<Eigen::Vector2d, 4> origin, u, nrm;
  std::array<double, 4> length;
  std::array<EdgeFit, 4> fits;
  EdgeStrip strip;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = corners[k], b = corners[(k + 1) % 4];
    length[k] = (b - a).norm();
    if (!(length[k] > 1.0)) return result;
    origin[k] = a;
    u[k] = (b - a) / length[k];
    nrm[k] = Eigen::Vector2d(-u[k].y(), u[k].x());
    if (nrm[k].dot(centroid - a) < 0) nrm[k] = -nrm[k];
  }
  for (int k = 0; k < 4; ++k) {
    // The dark border's width across side k, from the neighbouring sides.
    const Eigen::Vector2d prev = corners[(k + 3) % 4] - corners[k];
    const Eigen::Vector2d next = corners[(k + 2) % 4] - corners[(k + 1) % 4];
    const double across = std::min(std::abs(nrm[k].dot(prev)), std::abs(nrm[k].dot(next)));
    const double w = std::max(options.min_half_width_px, 0.5 * options.border_fraction * across);
    const double margin = w + 1.5;
    const double s0 = margin, s1 = length[k] - margin;
    if (s1 - s0 < 4.0) continue;
    strip.Clear();
    const Eigen::Vector2d p0 = origin[k] + s0 * u[k], p1 = origin[k] + s1 * u[k];
    const int x0 = static_cast<int>(std::floor(std::min(p0.x(), p1.x()) - w - 1));
    const int x1 = static_cast<int>(std::ceil(std::max(p0.x(), p1.x()) + w + 1));
    const int y0 = static_cast<int>(std::floor(std::min(p0.y(), p1.y()) - w - 1));
    const int y1 = static_cast<int>(std::ceil(std::max(p0.y(), p1.y()) + w + 1));
    if (x0 < 0 || y0 < 0 || x1 >= gray.cols || y1 >= gray.rows) continue;
    for (int y = y0; y <= y1; ++y) {
      const uint8_t* row = gray.ptr<uint8_t>(y);
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d d(x - origin[k].x(), y - origin[k].y());
        const double s = d.dot(u[k]), t = d.dot(nrm[k]);
        if (s < s0 || s > s1 || std::abs(t) > w) continue;
        strip.Add(s, t, row[x]);
      }
    }
    strip.Pad();
    fits[k] = FitEdge(strip, length[k], nrm[k], options);
  }
  // Corner k: where side k - 1 (at its end) meets side k (at its start).
  // Each side's curve near a corner is replaced by its tangent there; the
  // tangent points are refined twice at the intersection's abscissae.
  for (int k = 0; k < 4; ++k) {
    const int a = (k + 3) % 4, b = k;
    if (!fits[a].ok || !fits[b].ok) continue;
    double sa = length[a], sb = 0.0;
    Eigen::Vector2d x = corners[k];
    Eigen::Matrix2d nmat;
    Eigen::Vector2d off;
    Eigen::Matrix<double, 1, kEdgeParams> ga, gb;
    bool ok = true;
    for (int iter = 0; iter < 3 && ok; ++iter) {
      auto line = [&](int side, double s, Eigen::Vector2d* normal, double* offset,
                      Eigen::Matrix<double, 1, kEdgeParams>* grad) {
        const EdgeParams& q = fits[side].q;
        const double l = length[side];
        const double t = q[0] + q[1] * s + q[2] * s * s / l, slope = q[1] + 2.0 * q[2] * s / l;
        const Eigen::Vector2d point = origin[side] + s * u[side] + t * nrm[side];
        const Eigen::Vector2d dir = (u[side] + slope * nrm[side]).normalized();
        *normal = Eigen::Vector2d(-dir.y(), dir.x());
        *offset = normal->dot(point);
        // d offset / d (t0, t1, t2) at fixed s (the line moves along nrm).
        const double dn = normal->dot(nrm[side]);
        *grad << dn, dn * s, dn * s * s / l, 0.0, 0.0, 0.0;
      };
      Eigen::Vector2d na, nb;
      double oa, ob;
      line(a, sa, &na, &oa, &ga);
      line(b, sb, &nb, &ob, &gb);
      nmat.row(0) = na.transpose();
      nmat.row(1) = nb.transpose();
      off << oa, ob;
      if (std::abs(nmat.determinant()) < 0.05) {
        ok = false;
        break;
      }
      x = nmat.inverse() * off;
      sa = (x - origin[a]).dot(u[a]);
      sb = (x - origin[b]).dot(u[b]);
    }
    if (!ok || !x.allFinite() || (x - corners[k]).norm() > options.max_shift_px) continue;
    const double va = (ga * fits[a].cov * ga.transpose())(0, 0), vb = (gb * fits[b].cov * gb.transpose())(0, 0);
    const Eigen::Matrix2d ninv = nmat.inverse();
    const Eigen::Matrix2d cov = ninv * Eigen::Vector2d(va, vb).asDiagonal() * ninv.transpose();
    const double var = 0.5 * cov.trace();
    if (!(var >= 0.0) || !std::isfinite(var)) continue;
    result.ok[k] = true;
    result.corners[k] = x;
    result.sigma_px[k] = std::sqrt(var);
  }
  return result;
}

}  // namespace rigcal
