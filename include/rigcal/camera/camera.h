// Run-time camera: a model id, the image size and the model's parameter
// vector, with projection (and its Jacobians), unprojection, validation and
// model-name parsing. The models themselves are in camera_models.h; OpenCV
// conversions are in opencv_conversion.h (this header is OpenCV-free).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rigcal/camera/camera_models.h"

namespace rigcal {

// Number of parameters of `model_id` (8 for both current models).
int CameraModelNumParams(CameraModelId model_id);
// Comma-separated parameter names in storage order, e.g. "fx, fy, cx, cy, k1, k2, p1, p2".
std::string CameraModelParamsInfo(CameraModelId model_id);
// The same names as a list: {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"}.
std::vector<std::string> CameraModelParamNames(CameraModelId model_id);
// rigcal / CLI name of the model: "pinhole-radtan" or "pinhole-equi".
std::string CameraModelName(CameraModelId model_id);
// Kalibr camchain.yaml `distortion_model` of the model: "radtan" or "equidistant".
// (The Kalibr `camera_model` is "pinhole" for both.)
std::string KalibrDistortionModelName(CameraModelId model_id);

// Parses a CLI model name (`--models`): "pinhole-radtan", "pinhole-equi" or
// "pinhole-equidistant" (case-sensitive, as Kalibr). Throws InputError naming
// `file` and `field` (either may be empty) and listing
// the accepted names when `name` is none of them.
CameraModelId ParseCameraModelName(const std::string& name, const std::string& file = "",
                                   const std::string& field = "camera model");

// Parses Kalibr's camchain.yaml pair `camera_model` ("pinhole") and
// `distortion_model` ("radtan" or "equidistant"). Throws InputError naming
// `file` and the offending key, listing the accepted values, for anything else.
CameraModelId ParseKalibrCameraModel(const std::string& camera_model,
                                     const std::string& distortion_model,
                                     const std::string& file = "");

struct Camera {
  CameraModelId model_id = CameraModelId::kPinholeRadtan;
  // Image size, pixels.
  int width = 0;
  int height = 0;
  // Model parameters in the storage order of the model (camera_models.h),
  // e.g. [fx, fy, cx, cy, k1, k2, p1, p2] for pinhole-radtan.
  std::vector<double> params;

  // Validates the camera: width and height > 0; params has the model's size;
  // every parameter finite; fx, fy > 0. Throws InputError whose file is
  // `file` (where the camera came from, may be empty) and whose field names
  // the offending entry ("resolution", "params", "fx", "k1", ...) with its
  // value and the expectation. Does not require the principal point to lie
  // inside the image.
  void Check(const std::string& file = "") const;

  // Projects `point_in_cam` (metres, camera frame) to `*pixel` (pixels,
  // OpenCV convention, see camera_models.h). Optionally fills the 2x3
  // Jacobian d pixel / d point_in_cam and the 2xN Jacobian d pixel / d params
  // (N = params.size(), storage order), both by automatic differentiation.
  // Returns false, leaving the outputs untouched, when the point is not in
  // front of the camera (z <= 0). The pixel may lie outside the image.
  // Requires params.size() == CameraModelNumParams(model_id) (CheckError).
  bool Project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_params = nullptr) const;

  // Convenience: the projected pixel; throws CheckError when z <= 0.
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_cam) const;

  // Unprojects `pixel` to the unit-norm viewing ray `*ray_in_cam` (z > 0).
  // Returns false, leaving the output untouched, when the model cannot be
  // inverted there (Newton iteration did not converge, or the pixel lies
  // outside the image of the front hemisphere / beyond the radtan fold).
  bool Unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_in_cam) const;

  // As Unproject, but returns the undistorted normalised point (x/z, y/z).
  bool UnprojectToNormalized(const Eigen::Vector2d& pixel, Eigen::Vector2d* normalized) const;

  // Parameter accessors (pixels); require a checked camera.
  double fx() const { return params[0]; }
  double fy() const { return params[1]; }
  double cx() const { return params[2]; }
  double cy() const { return params[3]; }
  // The distortion coefficients, params[4..], in storage order.
  std::vector<double> DistortionCoeffs() const;

  // True when `pixel` lies in the image, u in [-0.5, width - 0.5) and v in
  // [-0.5, height - 0.5) (OpenCV pixel centres at integers).
  bool IsInImage(const Eigen::Vector2d& pixel) const;
};

}  // namespace rigcal
