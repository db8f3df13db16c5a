// Number formatting shared by the console and HTML reporters (private).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "rigcal/geometry/rigid3.h"
#include "rigcal/calibration/calibration_report.h"

namespace rigcal::internal {

constexpr double kRadToDeg = 180.0 / M_PI;

// printf-style formatting into a std::string.
template <typename... Args>
std::string Format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

// "12.345" or "-" for non-finite values.
inline std::string Num(double x, const char* fmt = "%.3f") {
  return std::isfinite(x) ? Format(fmt, x) : std::string("-");
}

// One model's figures in user units (T_cn_cnm1: mm, deg).
struct ModelFigures {
  Eigen::Vector3d t_mm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d rot_deg = Eigen::Vector3d::Constant(NAN);  // rotation vector, deg
  double angle_deg = NAN;
  Eigen::Vector3d sigma_t_mm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d sigma_rot_deg = Eigen::Vector3d::Constant(NAN);
  double xi_mm = NAN;
  double sigma_xi_est_mm = NAN;
  double sigma_xi_pred_mm = NAN;
  double chi2_per_dof = NAN;
};
ModelFigures FiguresOf(const ModelReport& m);

// A rig camera's figures in user units: its position in the reference camera's frame (the
// translation of T_ref_cam, mm) with sqrt(trace) of that position's covariance (mm), and
// sqrt(trace) of its rotation covariance (deg).
struct RigCameraFigures {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  double sigma_position_mm = 0.0;
  double sigma_rot_deg = 0.0;
};
RigCameraFigures FiguresOf(const RigCameraPose& c);

}  // namespace rigcal::internal
