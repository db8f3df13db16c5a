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

// Every model, in the order the CLI lists them.
std::vector<CameraModelId> AllCameraModels();
// Number of parameters of `model_id` (camera_models.h gives each storage order).
int CameraModelNumParams(CameraModelId model_id);
// True for the pinhole models (projection through the z = 1 plane).
bool CameraModelIsPinhole(CameraModelId model_id);
// Per-parameter bounds of the model (storage order; +-infinity where free):
// omni xi >= 0; ds xi in [-0.999, 0.999], alpha in [0, 1]; eucm alpha in
// [0, 1], beta >= 1e-6. Camera::Check enforces them and the adjustments keep
// the parameters inside.
void CameraModelBounds(CameraModelId model_id, std::vector<double>* lower,
                       std::vector<double>* upper);
// Comma-separated parameter names in storage order, e.g. "fx, fy, cx, cy, k1, k2, p1, p2".
std::string CameraModelParamsInfo(CameraModelId model_id);
// The same names as a list: {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"}.
std::vector<std::string> CameraModelParamNames(CameraModelId model_id);
// rigcal / CLI name of the model: "pinhole-radtan", "pinhole-radtan5",
// "pinhole-rational", "pinhole-equi", "omni-radtan", "omni-none", "ds-none"
// or "eucm-none" (Kalibr's CLI names where Kalibr has the model).
std::string CameraModelName(CameraModelId model_id);
// Kalibr camchain.yaml `camera_model` of the model: pinhole, omni, ds or eucm.
std::string KalibrCameraModelName(CameraModelId model_id);
// Kalibr camchain.yaml `distortion_model`: "radtan", "equidistant" or "none".
// pinhole-radtan5 and pinhole-rational are "radtan" (Kalibr has no name for
// them; camchain.yaml adds opencv_distortion_coeffs, io/camchain_yaml.h).
std::string KalibrDistortionModelName(CameraModelId model_id);
// How many of the model's own parameters Kalibr's `intrinsics` list puts
// before [fu, fv, pu, pv]: omni 1 (xi), ds 2 (xi, alpha), eucm 2 (alpha,
// beta), pinhole 0. rigcal stores them after cx, cy.
int KalibrLeadingParams(CameraModelId model_id);

// Parses a CLI model name (`--models`): one of CameraModelName's names or
// "pinhole-equidistant" (case-sensitive, as Kalibr). Throws InputError naming
// `file` and `field` (either may be empty) and listing
// the accepted names when `name` is none of them.
CameraModelId ParseCameraModelName(const std::string& name, const std::string& file = "",
                                   const std::string& field = "camera model");

// Parses Kalibr's camchain.yaml pair `camera_model` and `distortion_model`:
// pinhole + radtan (or none: radtan with zero coefficients) or equidistant;
// omni + radtan or none; ds + none; eucm + none. Throws InputError naming
// `file` and the offending key, listing the accepted pairs, for anything else
// (Kalibr's fov distortion is not supported).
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
  // every parameter finite; fx, fy > 0; the model's own parameters within
  // CameraModelBounds. Throws InputError whose file is
  // `file` (where the camera came from, may be empty) and whose field names
  // the offending entry ("resolution", "params", "fx", "k1", ...) with its
  // value and the expectation. Does not require the principal point to lie
  // inside the image.
  void Check(const std::string& file = "") const;

  // Projects `point_in_cam` (metres, camera frame) to `*pixel` (pixels,
  // OpenCV convention, see camera_models.h). Optionally fills the 2x3
  // Jacobian d pixel / d point_in_cam and the 2xN Jacobian d pixel / d params
  // (N = params.size(), storage order), both by automatic differentiation.
  // Returns false, leaving the outputs untouched, when the model does not
  // project the point (pinhole models: z <= 0; wide-angle models: outside
  // their valid cone, camera_models.h). The pixel may lie outside the image.
  // Requires params.size() == CameraModelNumParams(model_id) (CheckError).
  bool Project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point = nullptr,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_params = nullptr) const;

  // Convenience: the projected pixel; throws CheckError when the model does not project it.
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_cam) const;

  // Unprojects `pixel` to the unit-norm viewing ray `*ray_in_cam` (z > 0).
  // Returns false, leaving the output untouched, when the model cannot be
  // inverted there (Newton iteration did not converge, or the pixel lies
  // outside the image of the front hemisphere / beyond the radtan fold).
  bool Unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_in_cam) const;

  // As Unproject, but returns the undistorted normalised point (x/z, y/z);
  // false also for rays at or beyond 90 degrees off axis (wide-angle models).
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
