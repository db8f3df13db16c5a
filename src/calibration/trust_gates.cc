#include "trust_gates.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rigcal::internal {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Thresholds of the intrinsics gate. A relative sigma is sigma_f / f for focal lengths and
// sigma_c / image size for the principal point.
constexpr double kUnobservableRelSigmaF = 0.05;
constexpr double kUnobservableRelSigmaC = 0.05;
constexpr double kWeakRelSigmaF = 0.01;
constexpr double kWeakRelSigmaC = 0.02;
// One board orientation: the board normal spans less than this about both image axes.
constexpr double kOneOrientationDeg = 3.0;
// Tilts spread over less than this about one axis leave some parameters weak.
constexpr double kWeakTiltRangeDeg = 10.0;
constexpr double kWeakCoverage = 0.3;
constexpr double kWeakRmsOverExpected = 10.0;
constexpr int kCoverageCols = 8, kCoverageRows = 6;

template <typename... Args>
std::string Fmt(const char* format, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), format, args...);
  return buf;
}

double UpperTailNormal(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

// z with P(Z > z) = alpha, by bisection (alpha in (0, 0.5]).
double NormalQuantile(double alpha) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (UpperTailNormal(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void AddUnique(std::vector<std::string>* v, const std::string& s) {
  if (std::find(v->begin(), v->end(), s) == v->end()) v->push_back(s);
}

}  // namespace

double ChiSquareQuantile(int dof, double alpha) {
  if (dof <= 0) return 0.0;
  const double k = dof;
  const double z = NormalQuantile(alpha);
  const double c = 2.0 / (9.0 * k);
  const double q = k * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
  return std::max(q, 0.0);
}

double RmsOverExpected(const CameraObservations& observations, const CameraBoardPoses& poses) {
  std::vector<double> sigmas;
  for (const FrameObservations& f : observations.frames) {
    for (const BoardObservation& b : f.result.boards) {
      const BoardPose* pose = poses.Find(f.frame_id, b.board_id);
      if (pose == nullptr || !pose->IsUsable()) continue;
      for (const CornerObservation& c : b.corners) sigmas.push_back(c.sigma_px);
    }
  }
  if (sigmas.empty()) return 0.0;
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  const double expected = std::sqrt(2.0) * sigmas[sigmas.size() / 2];
  return expected > 0.0 ? poses.RmsPx() / expected : 0.0;
}

namespace {

// What the checks of AssessIntrinsics found, beyond the reasons they write.
struct IntrinsicsVerdict {
  bool unobservable = false, weak = false;
  bool want_tilt = false, want_coverage = false, want_views = false;  // what advice to give
};

// The covariance: relative sigmas of fx, fy, cx, cy against their limits.
void CheckIntrinsicsCovariance(const Camera& camera, const Eigen::MatrixXd& cov,
                               IntrinsicsAssessment* a, IntrinsicsVerdict* v) {
  const double w = camera.width, h = camera.height;
  const bool have_cov = cov.rows() >= 4 && cov.cols() == cov.rows() && cov.allFinite();
  if (have_cov) {
    a->rel_sigma_fx = std::sqrt(std::max(cov(0, 0), 0.0)) / std::abs(camera.fx());
    a->rel_sigma_fy = std::sqrt(std::max(cov(1, 1), 0.0)) / std::abs(camera.fy());
    a->rel_sigma_cx = std::sqrt(std::max(cov(2, 2), 0.0)) / w;
    a->rel_sigma_cy = std::sqrt(std::max(cov(3, 3), 0.0)) / h;
    const double rel[4] = {a->rel_sigma_fx, a->rel_sigma_fy, a->rel_sigma_cx, a->rel_sigma_cy};
    const char* names[4] = {"fx", "fy", "cx", "cy"};
    for (int i = 0; i < 4; ++i) {
      const bool focal = i < 2;
      const double bad = focal ? kUnobservableRelSigmaF : kUnobservableRelSigmaC;
      const double poor = focal ? kWeakRelSigmaF : kWeakRelSigmaC;
      if (!(rel[i] <= poor)) {
        AddUnique(&a->weak_parameters, names[i]);
        const bool is_bad = !(rel[i] <= bad);
        (is_bad ? v->unobservable : v->weak) = true;
        char buf[128];
        std::snprintf(buf, sizeof(buf),
                      focal ? "sigma of %s is %.2g%% of its value (limit %.0f%%)"
                            : "sigma of %s is %.2g%% of the image size (limit %.0f%%)",
                      names[i], 100.0 * rel[i], 100.0 * (is_bad ? bad : poor));
        a->reasons.push_back(buf);
        v->want_views = true;
      }
    }
  } else {
    a->rel_sigma_fx = a->rel_sigma_fy = a->rel_sigma_cx = a->rel_sigma_cy =
        std::numeric_limits<double>::quiet_NaN();
    v->unobservable = true;
    a->weak_parameters = {"fx", "fy", "cx", "cy"};
    a->reasons.push_back(
        "the intrinsics' covariance is singular or unavailable: some "
        "parameter is not determined by the views");
    v->want_views = v->want_tilt = true;
  }
}

// Plausibility of the values: principal point, focal lengths, pixel aspect.
void CheckIntrinsicsValues(const Camera& camera, IntrinsicsAssessment* a, IntrinsicsVerdict* v) {
  const double w = camera.width, h = camera.height;
  if (!(camera.cx() >= 0.0 && camera.cx() <= w && camera.cy() >= 0.0 && camera.cy() <= h)) {
    v->unobservable = true;
    AddUnique(&a->weak_parameters, "cx");
    AddUnique(&a->weak_parameters, "cy");
    a->reasons.push_back(
        Fmt("the principal point (%.1f, %.1f) lies outside the image", camera.cx(), camera.cy()));
    v->want_tilt = true;
  }
  const double size = std::max(w, h);
  for (int i = 0; i < 2; ++i) {
    const double f = i == 0 ? camera.fx() : camera.fy();
    if (!(f > 0.1 * size && f < 100.0 * size)) {
      v->unobservable = true;
      AddUnique(&a->weak_parameters, i == 0 ? "fx" : "fy");
      a->reasons.push_back(Fmt(i == 0 ? "fx = %.1f px is implausible for a %.0f px wide image"
                                      : "fy = %.1f px is implausible for a %.0f px wide image",
                               f, size));
      v->want_tilt = true;
    }
  }
  const double aspect = camera.fx() / camera.fy();
  if (std::isfinite(aspect) && (aspect < 1.0 / 1.5 || aspect > 1.5)) {
    v->unobservable = true;
    AddUnique(&a->weak_parameters, "fx");
    AddUnique(&a->weak_parameters, "fy");
    a->reasons.push_back(
        Fmt("fx / fy = %.3f: pixels that far from square are implausible", aspect));
    v->want_tilt = true;
  } else if (std::isfinite(aspect) && std::abs(aspect - 1.0) > 0.1 &&
             !(a->rel_sigma_fx < 0.002 && a->rel_sigma_fy < 0.002)) {
    v->weak = true;
    a->reasons.push_back(
        Fmt("fx / fy = %.3f is far from 1 and the data do not pin it down", aspect));
    v->want_tilt = true;
  }
}

// Geometry of the views: board tilts about the image axes, and image coverage.
void CheckViewGeometry(const Camera& camera, const CameraObservations& observations,
                       const CameraBoardPoses& poses, IntrinsicsAssessment* a,
                       IntrinsicsVerdict* v) {
  const double w = camera.width, h = camera.height;
  double min_tx = 1e9, max_tx = -1e9, min_ty = 1e9, max_ty = -1e9;
  std::vector<bool> cell(kCoverageCols * kCoverageRows, false);
  int used = 0;
  for (const FrameObservations& f : observations.frames) {
    for (const BoardObservation& b : f.result.boards) {
      const BoardPose* pose = poses.Find(f.frame_id, b.board_id);
      if (pose == nullptr || !pose->IsUsable()) continue;
      ++used;
      const Eigen::Vector3d n = pose->T_cam_board.RotationMatrix().col(2);
      const double tx = std::atan2(n.y(), std::abs(n.z())) * kRadToDeg;
      const double ty = std::atan2(n.x(), std::abs(n.z())) * kRadToDeg;
      min_tx = std::min(min_tx, tx), max_tx = std::max(max_tx, tx);
      min_ty = std::min(min_ty, ty), max_ty = std::max(max_ty, ty);
      for (const CornerObservation& c : b.corners) {
        const double x = c.pixel.x() / w * kCoverageCols, y = c.pixel.y() / h * kCoverageRows;
        if (!(x >= 0.0 && x < kCoverageCols && y >= 0.0 && y < kCoverageRows)) continue;
        cell[static_cast<int>(y) * kCoverageCols + static_cast<int>(x)] = true;
      }
    }
  }
  if (used > 0) {
    a->tilt_range_x_deg = max_tx - min_tx;
    a->tilt_range_y_deg = max_ty - min_ty;
  }
  a->coverage = static_cast<double>(std::count(cell.begin(), cell.end(), true)) / cell.size();
  const double lo = std::min(a->tilt_range_x_deg, a->tilt_range_y_deg);
  const double hi = std::max(a->tilt_range_x_deg, a->tilt_range_y_deg);
  if (used == 0) {
    // No board pose to measure tilts from: saying "one orientation" would misdiagnose it.
    v->unobservable = true;
    for (const char* p : {"fx", "fy", "cx", "cy"}) AddUnique(&a->weak_parameters, p);
    a->reasons.push_back(
        Fmt("no view gave a usable board pose with these intrinsics (fx = %.1f "
            "px): the closed-form start failed, or the views are degenerate "
            "(corners nearly on one line, such as glimpses of one tag row at "
            "the image edge)",
            camera.fx()));
    v->want_views = true;
  } else if (hi < kOneOrientationDeg) {
    v->unobservable = true;
    for (const char* p : {"fx", "fy", "cx", "cy"}) AddUnique(&a->weak_parameters, p);
    a->reasons.push_back(
        Fmt("the board is seen under one orientation only (tilt ranges %.1f "
            "and %.1f deg about the image x and y axes): focal length and "
            "distance cannot be told apart",
            a->tilt_range_x_deg, a->tilt_range_y_deg));
    v->want_tilt = true;
  } else if (lo < kWeakTiltRangeDeg) {
    v->weak = true;
    a->reasons.push_back(
        Fmt("board tilts span %.1f deg about the image x axis and %.1f deg "
            "about the y axis: one axis is poorly varied",
            a->tilt_range_x_deg, a->tilt_range_y_deg));
    v->want_tilt = true;
  }
  if (used > 0 && a->coverage < kWeakCoverage) {  // coverage of no pose says nothing
    v->weak = true;
    a->reasons.push_back(
        Fmt("the corners cover %.0f%% of the image (8 x 6 cells): distortion "
            "is extrapolated elsewhere",
            100.0 * a->coverage));
    v->want_coverage = true;
    AddUnique(&a->weak_parameters, "distortion");
  }
}

// Residuals against what the detector's corner sigmas predict.
void CheckResiduals(const CameraObservations& observations, const CameraBoardPoses& poses,
                    IntrinsicsAssessment* a, IntrinsicsVerdict* v) {
  a->rms_over_expected = RmsOverExpected(observations, poses);
  if (a->rms_over_expected > kWeakRmsOverExpected) {
    v->weak = true;
    a->reasons.push_back(
        Fmt("reprojection RMS %.3f px is %.1f x what the detector's corner "
            "sigma predicts: the camera model does not fit (wrong lens model, "
            "a bent board or mis-detected corners)",
            poses.RmsPx(), a->rms_over_expected));
  }
}

// One sentence of advice from what the checks want, e.g. "Tilt the board ...; cover ...".
std::string IntrinsicsAdvice(const IntrinsicsVerdict& v) {
  std::string advice;
  if (v.want_tilt) {
    advice =
        "tilt the board by 30 degrees or more about two axes (left-right and up-down) "
        "across the views";
  }
  if (v.want_coverage) {
    advice += std::string(advice.empty() ? "" : "; ") + "cover the image corners and edges";
  }
  if (v.want_views && !v.want_tilt) {
    advice += std::string(advice.empty() ? "" : "; ") + "add views at varied tilts and distances";
  }
  if (!advice.empty()) {
    advice[0] = static_cast<char>(std::toupper(advice[0]));
    return advice + ".";
  }
  return "";
}

}  // namespace

IntrinsicsAssessment AssessIntrinsics(const Camera& camera, const Eigen::MatrixXd& cov,
                                      const CameraObservations& observations,
                                      const CameraBoardPoses& poses) {
  IntrinsicsAssessment a;
  IntrinsicsVerdict v;
  CheckIntrinsicsCovariance(camera, cov, &a, &v);
  CheckIntrinsicsValues(camera, &a, &v);
  CheckViewGeometry(camera, observations, poses, &a, &v);
  CheckResiduals(observations, poses, &a, &v);
  a.status = v.unobservable ? IntrinsicsStatus::kUnobservable
             : v.weak       ? IntrinsicsStatus::kWeak
                            : IntrinsicsStatus::kOk;
  a.advice = IntrinsicsAdvice(v);
  return a;
}

void ApplyConsistencyGate(const CalibrateOptions& options, ModelReport* m) {
  const EstimationResult& e = m->estimate;
  ConsistencyTest& t = m->consistency;
  if (!e.IsUsable() || e.dof <= 0 || !std::isfinite(e.chi2)) return;
  const double alpha = options.consistency_alpha;
  t.evaluated = true;
  t.chi2 = e.chi2;
  t.dof = e.dof;
  t.alpha = alpha;
  t.max_variance_factor = options.consistency_max_variance_factor;
  t.threshold = ChiSquareQuantile(e.dof, alpha);
  t.num_rejected = static_cast<int>(e.rejected.size());
  t.num_measurements = static_cast<int>(e.used.size() + e.rejected.size());
  t.passed = t.chi2 <= t.threshold;
  const double factor = t.chi2 / t.dof;
  const bool gross = !t.passed && factor > t.max_variance_factor;
  const bool too_many_rejected =
      t.num_measurements >= 4 && 2 * t.num_rejected > t.num_measurements;
  t.noise_underestimated = !t.passed && !gross;
  if (!(gross || too_many_rejected) || m->status != ModelStatus::kOk) return;
  m->status = ModelStatus::kInconsistent;
  char buf[400];
  if (gross) {
    std::snprintf(buf, sizeof(buf),
                  "the residuals reject the noise model: chi2 %.4g on %d dof (chi2/dof %.3g) "
                  "exceeds %.1f, the chi-square test at level %g, by more than the variance "
                  "factor %.0f that unmodelled per-view errors explain",
                  t.chi2, t.dof, factor, t.threshold, alpha, t.max_variance_factor);
  } else {
    std::snprintf(buf, sizeof(buf),
                  "%d of %d measurements were rejected as outliers: the data disagree with "
                  "each other, not with a few bad frames",
                  t.num_rejected, t.num_measurements);
  }
  m->reason = buf;
}

}  // namespace rigcal::internal
