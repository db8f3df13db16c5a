// Bridges camchain.yaml intrinsics and run-time cameras: Kalibr's layouts
// (model parameters before fu, fv, pu, pv) and the opencv_distortion_coeffs
// extension on one side, rigcal's storage order (camera_models.h) on the other.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "rigcal/camera/camera.h"
#include "rigcal/io/camchain_yaml.h"

namespace rigcal {
namespace {

// The radtan (k1, k2, p1, p2) distortion closest to `camera`'s (a pinhole
// model) in the least-squares sense over a 21 x 21 grid of pixels spanning
// the image: radtan is linear in its coefficients given the undistorted
// points. `*max_px` is the largest pixel distance between the two models
// over the grid (-1 when the camera cannot be sampled).
std::vector<double> RadtanApproximation(const Camera& camera, double* max_px) {
  constexpr int kSteps = 21;
  std::vector<Eigen::Vector2d> undistorted, distorted;
  for (int j = 0; j < kSteps; ++j) {
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Vector2d pixel((camera.width - 1.0) * i / (kSteps - 1),
                                  (camera.height - 1.0) * j / (kSteps - 1));
      Eigen::Vector2d normalized;
      if (!camera.UnprojectToNormalized(pixel, &normalized)) continue;
      undistorted.push_back(normalized);
      distorted.emplace_back((pixel.x() - camera.cx()) / camera.fx(),
                             (pixel.y() - camera.cy()) / camera.fy());
    }
  }
  *max_px = -1.0;
  if (undistorted.size() < 8) return {0.0, 0.0, 0.0, 0.0};
  Eigen::MatrixXd a(2 * undistorted.size(), 4);
  Eigen::VectorXd b(2 * undistorted.size());
  for (size_t n = 0; n < undistorted.size(); ++n) {
    const double x = undistorted[n].x(), y = undistorted[n].y();
    const double r2 = x * x + y * y;
    // Rows in pixels, so that fx and fy weigh the two coordinates as the image does.
    a.row(2 * n) << camera.fx() * x * r2, camera.fx() * x * r2 * r2, camera.fx() * 2 * x * y,
        camera.fx() * (r2 + 2 * x * x);
    a.row(2 * n + 1) << camera.fy() * y * r2, camera.fy() * y * r2 * r2,
        camera.fy() * (r2 + 2 * y * y), camera.fy() * 2 * x * y;
    b(2 * n) = camera.fx() * (distorted[n].x() - x);
    b(2 * n + 1) = camera.fy() * (distorted[n].y() - y);
  }
  const Eigen::Vector4d k = a.colPivHouseholderQr().solve(b);
  Camera radtan{CameraModelId::kPinholeRadtan, camera.width, camera.height,
                {camera.fx(), camera.fy(), camera.cx(), camera.cy(), k[0], k[1], k[2], k[3]}};
  double worst = 0.0;
  for (size_t n = 0; n < undistorted.size(); ++n) {
    const Eigen::Vector2d pixel(camera.fx() * distorted[n].x() + camera.cx(),
                                camera.fy() * distorted[n].y() + camera.cy());
    const Eigen::Vector2d approx = radtan.Project(undistorted[n].homogeneous());
    worst = std::max(worst, (approx - pixel).norm());
  }
  *max_px = worst;
  return {k[0], k[1], k[2], k[3]};
}

}  // namespace

Camera ToCamera(const CameraIntrinsics& intrinsics, const std::string& file) {
  Camera camera;
  camera.model_id =
      ParseKalibrCameraModel(intrinsics.camera_model, intrinsics.distortion_model, file);
  const size_t opencv = intrinsics.opencv_distortion_coeffs.size();
  if (opencv == 5) camera.model_id = CameraModelId::kPinholeRadtan5;
  if (opencv == 8) camera.model_id = CameraModelId::kPinholeRational;
  camera.width = intrinsics.width;
  camera.height = intrinsics.height;
  const size_t lead = static_cast<size_t>(KalibrLeadingParams(camera.model_id));
  if (intrinsics.intrinsics.size() != lead + 4) {
    throw InputError(file, "intrinsics",
                     "has " + std::to_string(intrinsics.intrinsics.size()) + " values; expected " +
                         std::to_string(lead + 4) + " for camera_model " + intrinsics.camera_model);
  }
  camera.params.assign(intrinsics.intrinsics.begin() + lead, intrinsics.intrinsics.end());
  camera.params.insert(camera.params.end(), intrinsics.intrinsics.begin(),
                       intrinsics.intrinsics.begin() + lead);
  const std::vector<double>& distortion =
      opencv > 0 ? intrinsics.opencv_distortion_coeffs : intrinsics.distortion_coeffs;
  camera.params.insert(camera.params.end(), distortion.begin(), distortion.end());
  // pinhole + none is radtan with zero coefficients.
  camera.params.resize(CameraModelNumParams(camera.model_id), 0.0);
  camera.Check(file);
  return camera;
}

CameraIntrinsics FromCamera(const Camera& camera) {
  CameraIntrinsics out;
  out.camera_model = KalibrCameraModelName(camera.model_id);
  out.distortion_model = KalibrDistortionModelName(camera.model_id);
  const int lead = KalibrLeadingParams(camera.model_id);
  out.intrinsics.assign(camera.params.begin() + 4, camera.params.begin() + 4 + lead);
  out.intrinsics.insert(out.intrinsics.end(), camera.params.begin(), camera.params.begin() + 4);
  out.distortion_coeffs.assign(camera.params.begin() + 4 + lead, camera.params.end());
  if (camera.model_id == CameraModelId::kPinholeRadtan5 ||
      camera.model_id == CameraModelId::kPinholeRational) {
    out.opencv_distortion_coeffs = out.distortion_coeffs;
    out.distortion_coeffs = RadtanApproximation(camera, &out.radtan_approximation_px);
  }
  out.width = camera.width;
  out.height = camera.height;
  return out;
}

}  // namespace rigcal
