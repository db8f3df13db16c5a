#include "rigcal/camera/camera.h"

#include <ceres/jet.h>

#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

namespace rigcal {
namespace {

constexpr CameraModelId kAllModels[] = {
    CameraModelId::kPinholeRadtan, CameraModelId::kPinholeRadtan5,
    CameraModelId::kPinholeRational, CameraModelId::kPinholeEquidistant,
    CameraModelId::kOmniRadtan, CameraModelId::kOmni,
    CameraModelId::kDoubleSphere, CameraModelId::kExtendedUnified};

std::string AcceptedCliNames() {
  std::string names;
  for (CameraModelId id : kAllModels) names += (names.empty() ? "" : ", ") + CameraModelName(id);
  return names + " (pinhole-equidistant is pinhole-equi)";
}

std::string ToString(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Projection and both Jacobians by forward-mode automatic differentiation
// over the 3 point coordinates followed by the model's parameters.
template <typename Model>
bool ProjectWithJacobians(const std::vector<double>& params, const Eigen::Vector3d& point_in_cam,
                          Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                          Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_params) {
  constexpr int kN = Model::kNumParams;
  using JetT = ceres::Jet<double, 3 + kN>;
  JetT point[3];
  for (int i = 0; i < 3; ++i) point[i] = JetT(point_in_cam[i], i);
  JetT jet_params[kN];
  for (int i = 0; i < kN; ++i) jet_params[i] = JetT(params[i], 3 + i);
  JetT jet_pixel[2];
  if (!Model::Project(jet_params, point, jet_pixel)) return false;
  for (int r = 0; r < 2; ++r) {
    (*pixel)[r] = jet_pixel[r].a;
    if (d_pixel_d_point != nullptr) {
      for (int c = 0; c < 3; ++c) (*d_pixel_d_point)(r, c) = jet_pixel[r].v[c];
    }
  }
  if (d_pixel_d_params != nullptr) {
    d_pixel_d_params->resize(2, kN);
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < kN; ++c) (*d_pixel_d_params)(r, c) = jet_pixel[r].v[3 + c];
    }
  }
  return true;
}

}  // namespace

std::vector<CameraModelId> AllCameraModels() {
  return std::vector<CameraModelId>(std::begin(kAllModels), std::end(kAllModels));
}

bool CameraModelIsPinhole(CameraModelId model_id) {
  return VisitCameraModel(model_id, [](auto model) { return decltype(model)::kIsPinhole; });
}

void CameraModelBounds(CameraModelId model_id, std::vector<double>* lower,
                       std::vector<double>* upper) {
  const int n = CameraModelNumParams(model_id);
  lower->assign(n, -std::numeric_limits<double>::infinity());
  upper->assign(n, std::numeric_limits<double>::infinity());
  switch (model_id) {
    case CameraModelId::kOmniRadtan:
    case CameraModelId::kOmni:
      (*lower)[4] = 0.0;  // xi
      break;
    case CameraModelId::kDoubleSphere:
      (*lower)[4] = -0.999;  // xi
      (*upper)[4] = 0.999;
      (*lower)[5] = 0.0;  // alpha
      (*upper)[5] = 1.0;
      break;
    case CameraModelId::kExtendedUnified:
      (*lower)[4] = 0.0;  // alpha
      (*upper)[4] = 1.0;
      (*lower)[5] = 1e-6;  // beta
      break;
    default:
      break;
  }
}

int CameraModelNumParams(CameraModelId model_id) {
  return VisitCameraModel(model_id, [](auto model) { return decltype(model)::kNumParams; });
}

std::vector<std::string> CameraModelParamNames(CameraModelId model_id) {
  std::vector<std::string> names;
  std::stringstream info(CameraModelParamsInfo(model_id));
  std::string name;
  while (std::getline(info, name, ',')) {
    names.push_back(name.substr(name.find_first_not_of(' ')));
  }
  return names;
}

std::string CameraModelParamsInfo(CameraModelId model_id) {
  return VisitCameraModel(model_id,
                          [](auto model) { return std::string(decltype(model)::kParamsInfo); });
}

std::string CameraModelName(CameraModelId model_id) {
  return VisitCameraModel(model_id, [](auto model) { return std::string(decltype(model)::kName); });
}

std::string KalibrCameraModelName(CameraModelId model_id) {
  switch (model_id) {
    case CameraModelId::kOmniRadtan:
    case CameraModelId::kOmni:
      return "omni";
    case CameraModelId::kDoubleSphere:
      return "ds";
    case CameraModelId::kExtendedUnified:
      return "eucm";
    default:
      return "pinhole";
  }
}

std::string KalibrDistortionModelName(CameraModelId model_id) {
  switch (model_id) {
    case CameraModelId::kPinholeEquidistant:
      return "equidistant";
    case CameraModelId::kOmni:
    case CameraModelId::kDoubleSphere:
    case CameraModelId::kExtendedUnified:
      return "none";
    default:
      return "radtan";
  }
}

int KalibrLeadingParams(CameraModelId model_id) {
  switch (model_id) {
    case CameraModelId::kOmniRadtan:
    case CameraModelId::kOmni:
      return 1;  // xi
    case CameraModelId::kDoubleSphere:
    case CameraModelId::kExtendedUnified:
      return 2;  // xi, alpha / alpha, beta
    default:
      return 0;
  }
}

CameraModelId ParseCameraModelName(const std::string& name, const std::string& file,
                                   const std::string& field) {
  for (CameraModelId id : kAllModels) {
    if (name == CameraModelName(id)) return id;
  }
  if (name == "pinhole-equidistant") return CameraModelId::kPinholeEquidistant;
  throw InputError(file, field,
                   "unknown camera model '" + name + "'; accepted: " + AcceptedCliNames());
}

CameraModelId ParseKalibrCameraModel(const std::string& camera_model,
                                     const std::string& distortion_model, const std::string& file) {
  static const char* kPairs =
      "pinhole with radtan, equidistant or none; omni with radtan or none; ds with none; eucm "
      "with none";
  if (camera_model == "pinhole") {
    if (distortion_model == "radtan" || distortion_model == "none") {
      return CameraModelId::kPinholeRadtan;
    }
    if (distortion_model == "equidistant") return CameraModelId::kPinholeEquidistant;
  } else if (camera_model == "omni") {
    if (distortion_model == "radtan") return CameraModelId::kOmniRadtan;
    if (distortion_model == "none") return CameraModelId::kOmni;
  } else if (camera_model == "ds" || camera_model == "eucm") {
    if (distortion_model == "none") {
      return camera_model == "ds" ? CameraModelId::kDoubleSphere
                                  : CameraModelId::kExtendedUnified;
    }
  } else {
    throw InputError(file, "camera_model",
                     "unsupported camera_model '" + camera_model +
                         "'; accepted: pinhole, omni, ds, eucm (" + kPairs + ")");
  }
  throw InputError(file, "distortion_model",
                   "unsupported distortion_model '" + distortion_model + "' for camera_model " +
                       camera_model + "; accepted: " + kPairs);
}

void Camera::Check(const std::string& file) const {
  if (width <= 0 || height <= 0) {
    throw InputError(file, "resolution",
                     "image size must be positive, got [" + std::to_string(width) + ", " +
                         std::to_string(height) + "]");
  }
  const int num_params = CameraModelNumParams(model_id);
  if (static_cast<int>(params.size()) != num_params) {
    throw InputError(file, "params",
                     CameraModelName(model_id) + " expects " + std::to_string(num_params) +
                         " parameters [" + CameraModelParamsInfo(model_id) + "], got " +
                         std::to_string(params.size()));
  }
  const std::vector<std::string> names = CameraModelParamNames(model_id);
  for (int i = 0; i < num_params; ++i) {
    if (!std::isfinite(params[i])) {
      throw InputError(file, names[i], "must be a finite number, got " + ToString(params[i]));
    }
  }
  for (int i = 0; i < 2; ++i) {
    if (!(params[i] > 0.0)) {
      throw InputError(file, names[i],
                       "focal length must be positive (pixels), got " + ToString(params[i]));
    }
  }
  std::vector<double> lower, upper;
  CameraModelBounds(model_id, &lower, &upper);
  for (int i = 4; i < num_params; ++i) {
    if (params[i] < lower[i] || params[i] > upper[i]) {
      throw InputError(file, names[i],
                       "is " + ToString(params[i]) + "; " + CameraModelName(model_id) +
                           " accepts " + names[i] + " in [" + ToString(lower[i]) + ", " +
                           ToString(upper[i]) + "]");
    }
  }
}

bool Camera::Project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel,
                     Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                     Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_params) const {
  RIGCAL_CHECK(pixel != nullptr);
  RIGCAL_CHECK_EQ(static_cast<int>(params.size()), CameraModelNumParams(model_id));
  return VisitCameraModel(model_id, [&](auto model) {
    using Model = decltype(model);
    if (d_pixel_d_point == nullptr && d_pixel_d_params == nullptr) {
      return Model::Project(params.data(), point_in_cam.data(), pixel->data());
    }
    return ProjectWithJacobians<Model>(params, point_in_cam, pixel, d_pixel_d_point,
                                       d_pixel_d_params);
  });
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& point_in_cam) const {
  Eigen::Vector2d pixel;
  RIGCAL_CHECK(Project(point_in_cam, &pixel))
      << "point not in front of the camera: " << point_in_cam.transpose();
  return pixel;
}

bool Camera::Unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_in_cam) const {
  RIGCAL_CHECK(ray_in_cam != nullptr);
  RIGCAL_CHECK_EQ(static_cast<int>(params.size()), CameraModelNumParams(model_id));
  return VisitCameraModel(model_id, [&](auto model) {
    return decltype(model)::Unproject(params.data(), pixel.data(), ray_in_cam->data());
  });
}

bool Camera::UnprojectToNormalized(const Eigen::Vector2d& pixel,
                                   Eigen::Vector2d* normalized) const {
  RIGCAL_CHECK(normalized != nullptr);
  RIGCAL_CHECK_EQ(static_cast<int>(params.size()), CameraModelNumParams(model_id));
  const double distorted[2] = {(pixel[0] - params[2]) / params[0],
                               (pixel[1] - params[3]) / params[1]};
  return VisitCameraModel(model_id, [&](auto model) {
    using Model = decltype(model);
    if constexpr (Model::kIsPinhole) {
      return Model::Undistort(params.data(), distorted, normalized->data());
    } else {
      // Wide-angle models: through the ray; rays at or beyond 90 degrees off
      // axis have no point on z = 1.
      double ray[3];
      if (!Model::Unproject(params.data(), pixel.data(), ray) || !(ray[2] > 1e-9)) return false;
      (*normalized)[0] = ray[0] / ray[2];
      (*normalized)[1] = ray[1] / ray[2];
      return true;
    }
  });
}

std::vector<double> Camera::DistortionCoeffs() const {
  RIGCAL_CHECK_GE(params.size(), 4u);
  return std::vector<double>(params.begin() + 4, params.end());
}

bool Camera::IsInImage(const Eigen::Vector2d& pixel) const {
  return pixel[0] >= -0.5 && pixel[0] < width - 0.5 && pixel[1] >= -0.5 && pixel[1] < height - 0.5;
}

}  // namespace rigcal
