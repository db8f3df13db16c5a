// Conversions between rigcal::Camera and OpenCV's camera matrix + distortion
// coefficients. The only camera header that includes OpenCV; link
// rigcal_camera_opencv to use it.
//
// OpenCV layouts:
//  - camera_matrix K = [fx 0 cx; 0 fy cy; 0 0 1] (no skew), pixels.
//  - pinhole-radtan: distCoeffs for cv::projectPoints, 1x4 (k1, k2, p1, p2);
//    pinhole-radtan5 1x5 (+ k3), pinhole-rational 1x8 (+ k3, k4, k5, k6).
//  - pinhole-equi:   D for cv::fisheye::projectPoints, 1x4 (k1, k2, k3, k4).
// These models use OpenCV's pixel convention, so no offset is applied. The
// wide-angle models (omni, ds, eucm) have no OpenCV form.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "rigcal/camera/camera.h"

namespace rigcal {

struct OpenCvIntrinsics {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  // 1x4 CV_64F, order as above for the model.
  cv::Mat dist_coeffs;
};

// Converts `camera` to OpenCV form. Throws CheckError when the parameter
// vector does not have the model's size or the model is not a pinhole one.
OpenCvIntrinsics ToOpenCv(const Camera& camera);

// Builds a Camera of `model_id` and the given size (pixels) from OpenCV
// intrinsics. `dist_coeffs` is any continuous CV_32F/CV_64F vector
// (1xN or Nx1). The radtan family accepts N in {4, 5, 8, 12, 14}: missing
// coefficients are 0, and those the model lacks (pinhole-radtan: k3 on;
// radtan5: k4 on; rational: s1 on) must be zero; pinhole-equi needs N = 4;
// the wide-angle models are refused. Throws InputError (file `file`, field
// "camera_matrix" or "dist_coeffs") for a skewed or malformed K, other sizes
// or non-zero extra coefficients; the result is then Check()ed.
Camera FromOpenCv(CameraModelId model_id, int width, int height, const cv::Matx33d& camera_matrix,
                  const cv::Mat& dist_coeffs, const std::string& file = "");

}  // namespace rigcal
