#include "rigcal/camera/opencv_conversion.h"

#include <sstream>

namespace rigcal {

OpenCvIntrinsics ToOpenCv(const Camera& camera) {
  RIGCAL_CHECK_EQ(static_cast<int>(camera.params.size()), CameraModelNumParams(camera.model_id));
  RIGCAL_CHECK(CameraModelIsPinhole(camera.model_id))
      << CameraModelName(camera.model_id) << " has no OpenCV (pinhole or fisheye) form";
  OpenCvIntrinsics out;
  out.camera_matrix =
      cv::Matx33d(camera.fx(), 0.0, camera.cx(), 0.0, camera.fy(), camera.cy(), 0.0, 0.0, 1.0);
  const std::vector<double> coeffs = camera.DistortionCoeffs();
  out.dist_coeffs = cv::Mat(1, static_cast<int>(coeffs.size()), CV_64F);
  for (size_t i = 0; i < coeffs.size(); ++i)
    out.dist_coeffs.at<double>(static_cast<int>(i)) = coeffs[i];
  return out;
}

Camera FromOpenCv(CameraModelId model_id, int width, int height, const cv::Matx33d& camera_matrix,
                  const cv::Mat& dist_coeffs, const std::string& file) {
  const cv::Matx33d& k = camera_matrix;
  if (k(0, 1) != 0.0 || k(1, 0) != 0.0 || k(2, 0) != 0.0 || k(2, 1) != 0.0 || k(2, 2) != 1.0) {
    std::ostringstream matrix;
    matrix << cv::Mat(k);
    throw InputError(file, "camera_matrix",
                     "expected [fx 0 cx; 0 fy cy; 0 0 1] (no skew), got " + matrix.str());
  }
  const bool is_vector = !dist_coeffs.empty() && dist_coeffs.channels() == 1 &&
                         (dist_coeffs.rows == 1 || dist_coeffs.cols == 1) &&
                         (dist_coeffs.depth() == CV_64F || dist_coeffs.depth() == CV_32F);
  if (!is_vector) {
    throw InputError(file, "dist_coeffs", "expected a 1xN or Nx1 CV_64F or CV_32F vector");
  }
  cv::Mat coeffs;
  dist_coeffs.reshape(1, 1).convertTo(coeffs, CV_64F);
  const int n = coeffs.cols;
  const std::string name = CameraModelName(model_id);
  if (!CameraModelIsPinhole(model_id)) {
    throw InputError(file, "dist_coeffs", name + " has no OpenCV (pinhole or fisheye) form");
  }
  const int wanted = CameraModelNumParams(model_id) - 4;
  if (model_id == CameraModelId::kPinholeEquidistant && n != 4) {
    throw InputError(file, "dist_coeffs",
                     name + " expects 4 coefficients (k1, k2, k3, k4), got " + std::to_string(n));
  }
  if (model_id != CameraModelId::kPinholeEquidistant) {
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
      throw InputError(file, "dist_coeffs",
                       name + " expects OpenCV's 4, 5, 8, 12 or 14 coefficients, got " +
                           std::to_string(n));
    }
    for (int i = wanted; i < n; ++i) {
      if (coeffs.at<double>(i) != 0.0) {
        throw InputError(file, "dist_coeffs",
                         name + " has only " + CameraModelParamsInfo(model_id).substr(16) +
                             "; coefficient " + std::to_string(i) +
                             " (0-based, OpenCV order) must be 0, got " +
                             std::to_string(coeffs.at<double>(i)));
      }
    }
  }
  Camera camera;
  camera.model_id = model_id;
  camera.width = width;
  camera.height = height;
  camera.params = {k(0, 0), k(1, 1), k(0, 2), k(1, 2)};
  for (int i = 0; i < wanted; ++i) camera.params.push_back(i < n ? coeffs.at<double>(i) : 0.0);
  camera.Check(file);
  return camera;
}

}  // namespace rigcal
