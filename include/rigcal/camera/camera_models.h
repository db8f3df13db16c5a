// Camera models, header-only and templated on the scalar T so that Ceres can
// differentiate through them (T = double or ceres::Jet). The one
// implementation of distortion in rigcal: cost functions call these.
//
// Frames and conventions:
//  - `point_in_cam` = (x, y, z), metres, in the camera frame: x right, y down,
//    z forward along the optical axis.
//  - Normalised point (a, b) = (x / z, y / z) on the plane z = 1 (unitless).
//  - Pixel (u, v) in the OpenCV convention: the centre of the top-left pixel is
//    (0, 0), so an image of width W covers u in [-0.5, W - 0.5].
//    u = fx * a_d + cx, v = fy * b_d + cy for the distorted normalised point.
//
// Models (names as Kalibr's camchain.yaml and the rigcal CLI write them):
//  - PinholeRadtanModel, "pinhole-radtan": Kalibr `pinhole` + `radtan`,
//    OpenCV cv::projectPoints with distCoeffs (k1, k2, p1, p2).
//  - PinholeEquidistantModel, "pinhole-equi": Kalibr `pinhole` + `equidistant`,
//    OpenCV cv::fisheye with D = (k1, k2, k3, k4).
//  - PinholeRadtan5Model, "pinhole-radtan5": OpenCV's default 5 coefficients
//    (k1, k2, p1, p2, k3); PinholeRationalModel, "pinhole-rational": OpenCV's
//    CALIB_RATIONAL_MODEL (k1, k2, p1, p2, k3, k4, k5, k6). Kalibr has no name
//    for either (camchain.yaml carries them in an extension, README).
//  - OmniRadtanModel, "omni-radtan", and OmniModel, "omni-none": Kalibr `omni`
//    (Mei's unified model) with and without radtan distortion.
//  - DoubleSphereModel, "ds-none": Kalibr `ds` (Usenko et al. 2018).
//  - ExtendedUnifiedModel, "eucm-none": Kalibr `eucm` (Khomutenko et al. 2016).
// Every model stores [fx, fy, cx, cy] first, then its own parameters; the
// storage order is written on each model (Kalibr's omni/ds/eucm files put the
// model's parameters before fu, fv, pu, pv: io/camera_intrinsics.cc maps them).
// Pinhole models (kIsPinhole) also have Distort/Undistort on the z = 1 plane;
// the wide-angle ones represent rays up to and beyond 90 degrees off axis.
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>

#include "rigcal/util/error.h"

namespace rigcal {

enum class CameraModelId : int {
  kPinholeRadtan = 0,
  kPinholeEquidistant = 1,
  kPinholeRadtan5 = 2,
  kPinholeRational = 3,
  kOmniRadtan = 4,
  kOmni = 5,
  kDoubleSphere = 6,
  kExtendedUnified = 7,
};

namespace internal {

// Radial-tangential distortion with coefficients k = [k1, k2, p1, p2] of the
// normalised point (a, b) (formula on PinholeRadtanModel).
template <typename T>
void RadtanDistort(const T* k, const T* undistorted, T* distorted) {
  const T& k1 = k[0];
  const T& k2 = k[1];
  const T& p1 = k[2];
  const T& p2 = k[3];
  const T& a = undistorted[0];
  const T& b = undistorted[1];
  const T a2 = a * a;
  const T b2 = b * b;
  const T ab = a * b;
  const T r2 = a2 + b2;
  const T radial = T(1) + r2 * (k1 + k2 * r2);
  distorted[0] = a * radial + T(2) * p1 * ab + p2 * (r2 + T(2) * a2);
  distorted[1] = b * radial + p1 * (r2 + T(2) * b2) + T(2) * p2 * ab;
}

// Inverts a distortion of the z = 1 plane by Newton's method with the
// Jacobian from automatic differentiation: `distort(point, out)` is called
// with T = ceres::Jet<double, 2>. Starts from the distorted point, at most 50
// iterations. Fails (false, output untouched) when the iteration does not
// converge to |distort(x) - distorted| <= 1e-12, the Jacobian is singular, or
// the solution lies beyond a fold (Jacobian determinant <= 0 there).
template <typename DistortFn>
bool UndistortByNewton(const DistortFn& distort, const double* distorted, double* undistorted) {
  using Jet2 = ceres::Jet<double, 2>;
  double a = distorted[0], b = distorted[1];
  double det = 1.0, residual = 0.0;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Jet2 point[2] = {Jet2(a, 0), Jet2(b, 1)};
    Jet2 current[2];
    distort(point, current);
    const double j00 = current[0].v[0], j01 = current[0].v[1];
    const double j10 = current[1].v[0], j11 = current[1].v[1];
    det = j00 * j11 - j01 * j10;
    if (!(std::abs(det) > 1e-12)) return false;
    const double f0 = current[0].a - distorted[0];
    const double f1 = current[1].a - distorted[1];
    residual = std::hypot(f0, f1);
    const double step_a = (j11 * f0 - j01 * f1) / det;
    const double step_b = (-j10 * f0 + j00 * f1) / det;
    a -= step_a;
    b -= step_b;
    if (!std::isfinite(a) || !std::isfinite(b)) return false;
    const double scale = std::max(1.0, std::sqrt(a * a + b * b));
    if (std::sqrt(step_a * step_a + step_b * step_b) <= 1e-15 * scale) break;
  }
  const Jet2 point[2] = {Jet2(a, 0), Jet2(b, 1)};
  Jet2 check[2];
  distort(point, check);
  det = check[0].v[0] * check[1].v[1] - check[0].v[1] * check[1].v[0];
  residual = std::hypot(check[0].a - distorted[0], check[1].a - distorted[1]);
  if (!(residual <= 1e-12 * std::max(1.0, std::hypot(a, b))) || !(det > 0.0)) return false;
  undistorted[0] = a;
  undistorted[1] = b;
  return true;
}

// The unit ray of a point (a, b) on the unified model's normalised plane
// (Mei / Geyer: the point seen from (0, 0, -xi) through the unit sphere).
// Fails when 1 + (1 - xi^2) r^2 < 0 (outside the image of the sphere).
inline bool UnifiedLift(double xi, double a, double b, double* ray) {
  const double r2 = a * a + b * b;
  const double disc = 1.0 + (1.0 - xi * xi) * r2;
  if (!(disc >= 0.0)) return false;
  const double factor = (xi + std::sqrt(disc)) / (1.0 + r2);
  ray[0] = factor * a;
  ray[1] = factor * b;
  ray[2] = factor - xi;
  const double norm = std::sqrt(ray[0] * ray[0] + ray[1] * ray[1] + ray[2] * ray[2]);
  if (!(norm > 0.0)) return false;
  for (int i = 0; i < 3; ++i) ray[i] /= norm;
  return true;
}

// Pixel -> (a, b) on the plane of the focal lengths and principal point.
inline void PixelToPlane(const double* params, const double* pixel, double* plane) {
  plane[0] = (pixel[0] - params[2]) / params[0];
  plane[1] = (pixel[1] - params[3]) / params[1];
}

}  // namespace internal

namespace internal {

// OpenCV's pinhole distortion with coefficients k = [k1, k2, p1, p2, k3] (5)
// or [k1, k2, p1, p2, k3, k4, k5, k6] (8), as cv::projectPoints applies them:
//   radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
//   a_d = a radial + 2 p1 a b + p2 (r2 + 2 a^2), b_d = b radial + p1 (r2 + 2 b^2) + 2 p2 a b
template <int kCoeffs, typename T>
void OpenCvDistort(const T* k, const T* undistorted, T* distorted) {
  static_assert(kCoeffs == 5 || kCoeffs == 8, "OpenCV distortion has 5 or 8 coefficients here");
  const T& a = undistorted[0];
  const T& b = undistorted[1];
  const T a2 = a * a;
  const T b2 = b * b;
  const T ab = a * b;
  const T r2 = a2 + b2;
  T radial = T(1) + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  if constexpr (kCoeffs == 8) radial = radial / (T(1) + r2 * (k[5] + r2 * (k[6] + r2 * k[7])));
  distorted[0] = a * radial + T(2) * k[2] * ab + k[3] * (r2 + T(2) * a2);
  distorted[1] = b * radial + k[2] * (r2 + T(2) * b2) + T(2) * k[3] * ab;
}

// Projection, undistortion and unprojection shared by the pinhole models
// whose distortion Derived::Distort(params, undistorted, distorted) is given.
// A model may define its own Undistort (radtan-4's has an analytic Jacobian)
// or Unproject (equidistant's goes through the angle); Unproject calls
// Derived::Undistort.
template <typename Derived, int kParams>
struct PinholeBase {
  static constexpr int kNumParams = kParams;
  static constexpr bool kIsPinhole = true;

  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    if (!(point_in_cam[2] > T(0))) return false;
    const T normalised[2] = {point_in_cam[0] / point_in_cam[2], point_in_cam[1] / point_in_cam[2]};
    T distorted[2];
    Derived::Distort(params, normalised, distorted);
    pixel[0] = params[0] * distorted[0] + params[2];
    pixel[1] = params[1] * distorted[1] + params[3];
    return true;
  }

  // Newton inversion of Distort (internal::UndistortByNewton), restricted to
  // Derived::InDomain.
  static bool Undistort(const double* params, const double* distorted, double* undistorted) {
    using Jet2 = ceres::Jet<double, 2>;
    Jet2 jet_params[kParams];
    for (int i = 0; i < kParams; ++i) jet_params[i] = Jet2(params[i]);
    double solution[2];
    const bool ok = UndistortByNewton(
        [&](const Jet2* in, Jet2* out) { Derived::Distort(jet_params, in, out); }, distorted,
        solution);
    if (!ok || !Derived::InDomain(params, solution)) return false;
    undistorted[0] = solution[0];
    undistorted[1] = solution[1];
    return true;
  }

  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    double distorted[2], normalised[2];
    PixelToPlane(params, pixel, distorted);
    if (!Derived::Undistort(params, distorted, normalised)) return false;
    const double norm =
        std::sqrt(normalised[0] * normalised[0] + normalised[1] * normalised[1] + 1.0);
    ray_in_cam[0] = normalised[0] / norm;
    ray_in_cam[1] = normalised[1] / norm;
    ray_in_cam[2] = 1.0 / norm;
    return true;
  }
};

}  // namespace internal

// Pinhole with radial-tangential (Brown-Conrady, 2 radial + 2 tangential) distortion.
// Params storage order: [fx, fy, cx, cy, k1, k2, p1, p2]
//   (fx, fy, cx, cy in pixels; k1, k2, p1, p2 unitless), i.e. Kalibr's
//   intrinsics [fu, fv, pu, pv] followed by distortion_coeffs [k1, k2, r1, r2].
// Distortion of the normalised point (a, b), r2 = a^2 + b^2:
//   a_d = a (1 + k1 r2 + k2 r2^2) + 2 p1 a b + p2 (r2 + 2 a^2)
//   b_d = b (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 b^2) + 2 p2 a b
struct PinholeRadtanModel : internal::PinholeBase<PinholeRadtanModel, 8> {
  static constexpr CameraModelId kId = CameraModelId::kPinholeRadtan;
  static constexpr const char* kName = "pinhole-radtan";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, k1, k2, p1, p2";

  // Applies the distortion above to the normalised point `undistorted` (a, b),
  // writing (a_d, b_d) to `distorted`. Never fails (the radtan polynomial is
  // defined everywhere, although it folds over far outside a usual field of view).
  template <typename T>
  static void Distort(const T* params, const T* undistorted, T* distorted) {
    internal::RadtanDistort(params + 4, undistorted, distorted);
  }

  // Inverts Distort by Newton's method (double only): finds the normalised
  // point `undistorted` whose distortion is `distorted`. Starts from the
  // distorted point, at most 50 iterations. Returns false when the iteration
  // does not converge (final |Distort(undistorted) - distorted| > 1e-12), when
  // the 2x2 Jacobian becomes singular, or when the solution lies beyond the
  // fold of the polynomial (Jacobian determinant <= 0 there), i.e. `distorted`
  // is outside the region where the model is invertible.
  static bool Undistort(const double* params, const double* distorted, double* undistorted) {
    const double k1 = params[4], k2 = params[5], p1 = params[6], p2 = params[7];
    double a = distorted[0], b = distorted[1];
    double det = 1.0;
    for (int iteration = 0; iteration < 50; ++iteration) {
      const double r2 = a * a + b * b;
      const double radial = 1.0 + r2 * (k1 + k2 * r2);
      const double d_radial_d_r2 = k1 + 2.0 * k2 * r2;
      // J = d(a_d, b_d) / d(a, b).
      const double j00 = radial + 2.0 * a * a * d_radial_d_r2 + 2.0 * p1 * b + 6.0 * p2 * a;
      const double j01 = 2.0 * a * b * d_radial_d_r2 + 2.0 * p1 * a + 2.0 * p2 * b;
      const double j10 = 2.0 * a * b * d_radial_d_r2 + 2.0 * p1 * a + 2.0 * p2 * b;
      const double j11 = radial + 2.0 * b * b * d_radial_d_r2 + 6.0 * p1 * b + 2.0 * p2 * a;
      det = j00 * j11 - j01 * j10;
      if (!(std::abs(det) > 1e-12)) return false;
      const double point[2] = {a, b};
      double current[2];
      Distort(params, point, current);
      const double f0 = current[0] - distorted[0];
      const double f1 = current[1] - distorted[1];
      const double step_a = (j11 * f0 - j01 * f1) / det;
      const double step_b = (-j10 * f0 + j00 * f1) / det;
      a -= step_a;
      b -= step_b;
      if (!std::isfinite(a) || !std::isfinite(b)) return false;
      const double scale = std::max(1.0, std::sqrt(a * a + b * b));
      if (std::sqrt(step_a * step_a + step_b * step_b) <= 1e-15 * scale) break;
    }
    const double point[2] = {a, b};
    double check[2];
    Distort(params, point, check);
    const double residual = std::hypot(check[0] - distorted[0], check[1] - distorted[1]);
    if (!(residual <= 1e-12 * std::max(1.0, std::hypot(a, b))) || !(det > 0.0)) return false;
    undistorted[0] = a;
    undistorted[1] = b;
    return true;
  }

};

// Pinhole with equidistant (Kannala-Brandt, fisheye) distortion.
// Params storage order: [fx, fy, cx, cy, k1, k2, k3, k4]
//   (fx, fy, cx, cy in pixels; k1..k4 unitless), i.e. Kalibr's intrinsics
//   [fu, fv, pu, pv] followed by distortion_coeffs [k1, k2, k3, k4].
// Distortion of the normalised point (a, b), r = |(a, b)|, theta = atan(r)
// (the angle of the ray to the optical axis, radians):
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//   (a_d, b_d) = (theta_d / r) (a, b)
// Only rays in front of the camera (theta < pi/2) are represented, as in
// Kalibr and OpenCV.
struct PinholeEquidistantModel : internal::PinholeBase<PinholeEquidistantModel, 8> {
  static constexpr CameraModelId kId = CameraModelId::kPinholeEquidistant;
  static constexpr const char* kName = "pinhole-equi";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, k1, k2, k3, k4";

  // Below r^2 = kSmallRadius2 the factor theta_d / r is evaluated by its
  // series 1 + (k1 - 1/3) r^2 (exact to double precision there), so that
  // values and derivatives stay finite on the optical axis.
  static constexpr double kSmallRadius2 = 1e-14;

  // Polynomial theta_d(theta) above.
  template <typename T>
  static T DistortAngle(const T* params, const T& theta) {
    const T theta2 = theta * theta;
    return theta *
           (T(1) + theta2 * (params[4] +
                             theta2 * (params[5] + theta2 * (params[6] + theta2 * params[7]))));
  }

  // Applies the distortion above to the normalised point `undistorted`
  // (a, b), writing (a_d, b_d) to `distorted`. Never fails.
  template <typename T>
  static void Distort(const T* params, const T* undistorted, T* distorted) {
    using std::atan;
    using std::sqrt;
    const T r2 = undistorted[0] * undistorted[0] + undistorted[1] * undistorted[1];
    T scale;
    if (r2 > T(kSmallRadius2)) {
      const T r = sqrt(r2);
      scale = DistortAngle(params, atan(r)) / r;
    } else {
      scale = T(1) + (params[4] - T(1.0 / 3.0)) * r2;
    }
    distorted[0] = scale * undistorted[0];
    distorted[1] = scale * undistorted[1];
  }

  // Inverts theta_d(theta) by Newton's method (double only), starting from
  // theta = theta_d, at most 50 iterations. Writes theta (radians) and
  // returns true when it converged (|theta_d(theta) - theta_d| <= 1e-12) to
  // a theta in [0, pi/2) on the increasing branch of the polynomial
  // (d theta_d / d theta > 0). Returns false otherwise: the distorted radius
  // is then outside the image of the front hemisphere.
  static bool UndistortAngle(const double* params, double theta_d, double* theta_out) {
    const double k1 = params[4], k2 = params[5], k3 = params[6], k4 = params[7];
    double theta = theta_d;
    double slope = 1.0;
    for (int iteration = 0; iteration < 50; ++iteration) {
      const double t2 = theta * theta;
      slope = 1.0 + t2 * (3.0 * k1 + t2 * (5.0 * k2 + t2 * (7.0 * k3 + t2 * 9.0 * k4)));
      if (!(std::abs(slope) > 1e-12)) return false;
      const double step = (DistortAngle(params, theta) - theta_d) / slope;
      theta -= step;
      if (!std::isfinite(theta)) return false;
      if (std::abs(step) <= 1e-15 * std::max(1.0, std::abs(theta))) break;
    }
    const double residual = std::abs(DistortAngle(params, theta) - theta_d);
    constexpr double kHalfPi = 1.57079632679489661923;
    if (!(residual <= 1e-12) || !(slope > 0.0) || theta < 0.0 || !(theta < kHalfPi)) return false;
    *theta_out = theta;
    return true;
  }

  // Inverts Distort: finds the normalised point `undistorted` whose
  // distortion is `distorted`. Fails as UndistortAngle does.
  static bool Undistort(const double* params, const double* distorted, double* undistorted) {
    const double theta_d = std::hypot(distorted[0], distorted[1]);
    double theta = 0.0;
    if (!UndistortAngle(params, theta_d, &theta)) return false;
    const double scale = theta_d > 1e-300 ? std::tan(theta) / theta_d : 1.0;
    undistorted[0] = scale * distorted[0];
    undistorted[1] = scale * distorted[1];
    return true;
  }

  // Unprojects `pixel` (u, v) to the unit-norm viewing ray `ray_in_cam`
  // (x, y, z), z > 0, computed from theta directly (accurate up to pi/2).
  // Fails (returns false, `ray_in_cam` untouched) as UndistortAngle does.
  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    const double a_d = (pixel[0] - params[2]) / params[0];
    const double b_d = (pixel[1] - params[3]) / params[1];
    const double theta_d = std::hypot(a_d, b_d);
    double theta = 0.0;
    if (!UndistortAngle(params, theta_d, &theta)) return false;
    // sin(theta) / theta_d -> 1 as theta_d -> 0 (theta_d = theta (1 + O(theta^2))).
    const double scale = theta_d > 1e-300 ? std::sin(theta) / theta_d : 1.0;
    ray_in_cam[0] = scale * a_d;
    ray_in_cam[1] = scale * b_d;
    ray_in_cam[2] = std::cos(theta);
    return true;
  }
};

// Pinhole with OpenCV's default 5-coefficient distortion (k3 added to radtan).
// Params storage order: [fx, fy, cx, cy, k1, k2, p1, p2, k3], i.e. OpenCV's
// camera matrix entries then distCoeffs in OpenCV's order.
struct PinholeRadtan5Model : internal::PinholeBase<PinholeRadtan5Model, 9> {
  static constexpr CameraModelId kId = CameraModelId::kPinholeRadtan5;
  static constexpr const char* kName = "pinhole-radtan5";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, k1, k2, p1, p2, k3";

  template <typename T>
  static void Distort(const T* params, const T* undistorted, T* distorted) {
    internal::OpenCvDistort<5>(params + 4, undistorted, distorted);
  }
  static bool InDomain(const double*, const double*) { return true; }
};

// Pinhole with OpenCV's rational distortion (CALIB_RATIONAL_MODEL).
// Params storage order: [fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6]
// (OpenCV's distCoeffs order). Undistortion also fails where the rational
// factor's denominator 1 + k4 r2 + k5 r2^2 + k6 r2^3 is not positive.
struct PinholeRationalModel : internal::PinholeBase<PinholeRationalModel, 12> {
  static constexpr CameraModelId kId = CameraModelId::kPinholeRational;
  static constexpr const char* kName = "pinhole-rational";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6";

  template <typename T>
  static void Distort(const T* params, const T* undistorted, T* distorted) {
    internal::OpenCvDistort<8>(params + 4, undistorted, distorted);
  }
  static bool InDomain(const double* params, const double* undistorted) {
    const double r2 = undistorted[0] * undistorted[0] + undistorted[1] * undistorted[1];
    return 1.0 + r2 * (params[9] + r2 * (params[10] + r2 * params[11])) > 0.0;
  }
};

// Mei's unified (omnidirectional) model, Kalibr `omni`: the point is put on
// the unit sphere, seen from (0, 0, -xi), then (optionally) radtan-distorted:
//   d = |p|, (a, b) = (x, y) / (z + xi d), then internal::RadtanDistort.
// Params storage order: [fx, fy, cx, cy, xi] (+ [k1, k2, p1, p2] with
// radtan). Kalibr writes intrinsics [xi, fu, fv, pu, pv]. xi >= 0 (unitless).
// Valid rays: z > -w d, w = xi for xi <= 1 and 1 / xi above (where the
// projection is one-to-one).
template <bool kWithRadtan>
struct OmniModelT {
  static constexpr CameraModelId kId =
      kWithRadtan ? CameraModelId::kOmniRadtan : CameraModelId::kOmni;
  static constexpr int kNumParams = kWithRadtan ? 9 : 5;
  static constexpr const char* kName = kWithRadtan ? "omni-radtan" : "omni-none";
  static constexpr const char* kParamsInfo =
      kWithRadtan ? "fx, fy, cx, cy, xi, k1, k2, p1, p2" : "fx, fy, cx, cy, xi";
  static constexpr bool kIsPinhole = false;

  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    using std::sqrt;
    const T& x = point_in_cam[0];
    const T& y = point_in_cam[1];
    const T& z = point_in_cam[2];
    const T& xi = params[4];
    const T d = sqrt(x * x + y * y + z * z);
    const T w = xi <= T(1) ? xi : T(1) / xi;
    if (!(z > -w * d)) return false;
    const T denominator = z + xi * d;
    if (!(denominator > T(0))) return false;
    const T plane[2] = {x / denominator, y / denominator};
    T distorted[2] = {plane[0], plane[1]};
    if constexpr (kWithRadtan) internal::RadtanDistort(params + 5, plane, distorted);
    pixel[0] = params[0] * distorted[0] + params[2];
    pixel[1] = params[1] * distorted[1] + params[3];
    return true;
  }

  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    double plane[2];
    internal::PixelToPlane(params, pixel, plane);
    double undistorted[2] = {plane[0], plane[1]};
    if constexpr (kWithRadtan) {
      using Jet2 = ceres::Jet<double, 2>;
      Jet2 k[4];
      for (int i = 0; i < 4; ++i) k[i] = Jet2(params[5 + i]);
      const auto distort = [&](const Jet2* in, Jet2* out) { internal::RadtanDistort(k, in, out); };
      if (!internal::UndistortByNewton(distort, plane, undistorted)) return false;
    }
    const double xi = params[4];
    double ray[3];
    if (!internal::UnifiedLift(xi, undistorted[0], undistorted[1], ray)) return false;
    const double w = xi <= 1.0 ? xi : 1.0 / xi;
    if (!(ray[2] > -w)) return false;
    for (int i = 0; i < 3; ++i) ray_in_cam[i] = ray[i];
    return true;
  }
};
using OmniRadtanModel = OmniModelT<true>;
using OmniModel = OmniModelT<false>;

// The w of the double sphere and extended unified models: rays with
// z > -w |p| (DS: through w2 below) are where the projection is one-to-one.
template <typename T>
T WideModelW(const T& alpha) {
  return alpha <= T(0.5) ? alpha / (T(1) - alpha) : (T(1) - alpha) / alpha;
}

// Double sphere model (Usenko, Demmel, Cremers 2018), Kalibr `ds`:
//   d1 = |p|, k = xi d1 + z, d2 = |(x, y, k)|,
//   (u, v) = (fx x, fy y) / (alpha d2 + (1 - alpha) k) + (cx, cy).
// Params storage order: [fx, fy, cx, cy, xi, alpha]; Kalibr writes intrinsics
// [xi, alpha, fu, fv, pu, pv]. xi in (-1, 1), alpha in [0, 1] (unitless).
// Valid rays: z > -w2 d1, w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1), w1 = WideModelW(alpha).
struct DoubleSphereModel {
  static constexpr CameraModelId kId = CameraModelId::kDoubleSphere;
  static constexpr int kNumParams = 6;
  static constexpr const char* kName = "ds-none";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, xi, alpha";
  static constexpr bool kIsPinhole = false;

  template <typename T>
  static T ValidityW(const T& xi, const T& alpha) {
    using std::sqrt;
    const T w1 = WideModelW(alpha);
    return (w1 + xi) / sqrt(T(2) * w1 * xi + xi * xi + T(1));
  }

  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    using std::sqrt;
    const T& x = point_in_cam[0];
    const T& y = point_in_cam[1];
    const T& z = point_in_cam[2];
    const T& xi = params[4];
    const T& alpha = params[5];
    const T xy2 = x * x + y * y;
    const T d1 = sqrt(xy2 + z * z);
    if (!(z > -ValidityW(xi, alpha) * d1)) return false;
    const T k = xi * d1 + z;
    const T d2 = sqrt(xy2 + k * k);
    const T denominator = alpha * d2 + (T(1) - alpha) * k;
    if (!(denominator > T(0))) return false;
    pixel[0] = params[0] * x / denominator + params[2];
    pixel[1] = params[1] * y / denominator + params[3];
    return true;
  }

  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    double m[2];
    internal::PixelToPlane(params, pixel, m);
    const double xi = params[4], alpha = params[5];
    const double r2 = m[0] * m[0] + m[1] * m[1];
    const double s = 1.0 - (2.0 * alpha - 1.0) * r2;
    if (!(s >= 0.0)) return false;
    const double mz = (1.0 - alpha * alpha * r2) / (alpha * std::sqrt(s) + 1.0 - alpha);
    const double disc = mz * mz + (1.0 - xi * xi) * r2;
    if (!(disc >= 0.0) || !(mz * mz + r2 > 0.0)) return false;
    const double k = (mz * xi + std::sqrt(disc)) / (mz * mz + r2);
    double ray[3] = {k * m[0], k * m[1], k * mz - xi};
    const double norm = std::sqrt(ray[0] * ray[0] + ray[1] * ray[1] + ray[2] * ray[2]);
    if (!(norm > 0.0)) return false;
    for (double& c : ray) c /= norm;
    if (!(ray[2] > -ValidityW(xi, alpha))) return false;
    for (int i = 0; i < 3; ++i) ray_in_cam[i] = ray[i];
    return true;
  }
};

// Extended unified camera model (Khomutenko, Garcia, Martinet 2016), Kalibr `eucm`:
//   rho = sqrt(beta (x^2 + y^2) + z^2),
//   (u, v) = (fx x, fy y) / (alpha rho + (1 - alpha) z) + (cx, cy).
// Params storage order: [fx, fy, cx, cy, alpha, beta]; Kalibr writes
// intrinsics [alpha, beta, fu, fv, pu, pv]. alpha in [0, 1], beta > 0.
// Valid rays: z > -w rho, w = WideModelW(alpha).
struct ExtendedUnifiedModel {
  static constexpr CameraModelId kId = CameraModelId::kExtendedUnified;
  static constexpr int kNumParams = 6;
  static constexpr const char* kName = "eucm-none";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, alpha, beta";
  static constexpr bool kIsPinhole = false;

  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    using std::sqrt;
    const T& x = point_in_cam[0];
    const T& y = point_in_cam[1];
    const T& z = point_in_cam[2];
    const T& alpha = params[4];
    const T& beta = params[5];
    const T rho = sqrt(beta * (x * x + y * y) + z * z);
    if (!(z > -WideModelW(alpha) * rho)) return false;
    const T denominator = alpha * rho + (T(1) - alpha) * z;
    if (!(denominator > T(0))) return false;
    pixel[0] = params[0] * x / denominator + params[2];
    pixel[1] = params[1] * y / denominator + params[3];
    return true;
  }

  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    double m[2];
    internal::PixelToPlane(params, pixel, m);
    const double alpha = params[4], beta = params[5];
    const double r2 = m[0] * m[0] + m[1] * m[1];
    const double s = 1.0 - (2.0 * alpha - 1.0) * beta * r2;
    if (!(s >= 0.0)) return false;
    const double mz = (1.0 - beta * alpha * alpha * r2) / (alpha * std::sqrt(s) + 1.0 - alpha);
    double ray[3] = {m[0], m[1], mz};
    const double norm = std::sqrt(r2 + mz * mz);
    if (!(norm > 0.0)) return false;
    for (double& c : ray) c /= norm;
    const double rho = std::sqrt(beta * (ray[0] * ray[0] + ray[1] * ray[1]) + ray[2] * ray[2]);
    if (!(ray[2] > -WideModelW(alpha) * rho)) return false;
    for (int i = 0; i < 3; ++i) ray_in_cam[i] = ray[i];
    return true;
  }
};

// Calls `visitor(Model())` with the model struct of `model_id` and returns its
// result, so that templated code (cost functors) can be instantiated for the
// model chosen at run time:
//   VisitCameraModel(id, [&](auto model) { using Model = decltype(model); ... });
// Throws CheckError for an id outside the enum.
template <typename Visitor>
decltype(auto) VisitCameraModel(CameraModelId model_id, Visitor&& visitor) {
  switch (model_id) {
    case CameraModelId::kPinholeRadtan:
      return visitor(PinholeRadtanModel());
    case CameraModelId::kPinholeEquidistant:
      return visitor(PinholeEquidistantModel());
    case CameraModelId::kPinholeRadtan5:
      return visitor(PinholeRadtan5Model());
    case CameraModelId::kPinholeRational:
      return visitor(PinholeRationalModel());
    case CameraModelId::kOmniRadtan:
      return visitor(OmniRadtanModel());
    case CameraModelId::kOmni:
      return visitor(OmniModel());
    case CameraModelId::kDoubleSphere:
      return visitor(DoubleSphereModel());
    case CameraModelId::kExtendedUnified:
      return visitor(ExtendedUnifiedModel());
  }
  RIGCAL_CHECK(false) << "unknown CameraModelId " << static_cast<int>(model_id);
  return visitor(PinholeRadtanModel());  // not reached
}

}  // namespace rigcal
