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
// Both have 8 parameters; the storage order is written on each model.
#pragma once

#include <algorithm>
#include <cmath>

#include "rigcal/util/error.h"

namespace rigcal {

enum class CameraModelId : int {
  kPinholeRadtan = 0,
  kPinholeEquidistant = 1,
};

// Pinhole with radial-tangential (Brown-Conrady, 2 radial + 2 tangential) distortion.
// Params storage order: [fx, fy, cx, cy, k1, k2, p1, p2]
//   (fx, fy, cx, cy in pixels; k1, k2, p1, p2 unitless), i.e. Kalibr's
//   intrinsics [fu, fv, pu, pv] followed by distortion_coeffs [k1, k2, r1, r2].
// Distortion of the normalised point (a, b), r2 = a^2 + b^2:
//   a_d = a (1 + k1 r2 + k2 r2^2) + 2 p1 a b + p2 (r2 + 2 a^2)
//   b_d = b (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 b^2) + 2 p2 a b
struct PinholeRadtanModel {
  static constexpr CameraModelId kId = CameraModelId::kPinholeRadtan;
  static constexpr int kNumParams = 8;
  static constexpr const char* kName = "pinhole-radtan";
  static constexpr const char* kParamsInfo = "fx, fy, cx, cy, k1, k2, p1, p2";

  // Applies the distortion above to the normalised point `undistorted` (a, b),
  // writing (a_d, b_d) to `distorted`. Never fails (the radtan polynomial is
  // defined everywhere, although it folds over far outside a usual field of view).
  template <typename T>
  static void Distort(const T* params, const T* undistorted, T* distorted) {
    const T& k1 = params[4];
    const T& k2 = params[5];
    const T& p1 = params[6];
    const T& p2 = params[7];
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

  // Projects `point_in_cam` (x, y, z, metres) to `pixel` (u, v), pixels.
  // Returns false, leaving `pixel` untouched, when z <= 0 (or NaN): the point
  // is not in front of the camera.
  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    if (!(point_in_cam[2] > T(0))) return false;
    const T normalised[2] = {point_in_cam[0] / point_in_cam[2], point_in_cam[1] / point_in_cam[2]};
    T distorted[2];
    Distort(params, normalised, distorted);
    pixel[0] = params[0] * distorted[0] + params[2];
    pixel[1] = params[1] * distorted[1] + params[3];
    return true;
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

  // Unprojects `pixel` (u, v) to the unit-norm viewing ray `ray_in_cam`
  // (x, y, z) with z > 0. Fails (returns false, `ray_in_cam` untouched) as
  // Undistort does.
  static bool Unproject(const double* params, const double* pixel, double* ray_in_cam) {
    const double distorted[2] = {(pixel[0] - params[2]) / params[0],
                                 (pixel[1] - params[3]) / params[1]};
    double normalised[2];
    if (!Undistort(params, distorted, normalised)) return false;
    const double norm =
        std::sqrt(normalised[0] * normalised[0] + normalised[1] * normalised[1] + 1.0);
    ray_in_cam[0] = normalised[0] / norm;
    ray_in_cam[1] = normalised[1] / norm;
    ray_in_cam[2] = 1.0 / norm;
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
struct PinholeEquidistantModel {
  static constexpr CameraModelId kId = CameraModelId::kPinholeEquidistant;
  static constexpr int kNumParams = 8;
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

  // Projects `point_in_cam` (x, y, z, metres) to `pixel` (u, v), pixels.
  // Returns false, leaving `pixel` untouched, when z <= 0 (or NaN).
  template <typename T>
  static bool Project(const T* params, const T* point_in_cam, T* pixel) {
    if (!(point_in_cam[2] > T(0))) return false;
    const T normalised[2] = {point_in_cam[0] / point_in_cam[2], point_in_cam[1] / point_in_cam[2]};
    T distorted[2];
    Distort(params, normalised, distorted);
    pixel[0] = params[0] * distorted[0] + params[2];
    pixel[1] = params[1] * distorted[1] + params[3];
    return true;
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
  }
  RIGCAL_CHECK(false) << "unknown CameraModelId " << static_cast<int>(model_id);
  return visitor(PinholeRadtanModel());  // not reached
}

}  // namespace rigcal
