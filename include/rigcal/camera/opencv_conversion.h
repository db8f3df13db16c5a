// Conversions between rigcal::Camera and OpenCV's camera matrix + distortion
// coefficients. The only camera header that includes OpenCV; link
// rigcal_camera_opencv to use it.
//
// OpenCV layouts:
//  - camera_matrix K = [fx 0 cx; 0 fy cy; 0 0 1] (no skew), pixels.
//  - pinhole-radtan: distCoeffs for cv::projectPoints, 1x4 (k1, k2, p1, p2).
//  - pinhole-equi:   D for cv::fisheye::projectPoints, 1x4 (k1, k2, k3, k4).
// Both models use OpenCV's pixel convention, so no offset is applied.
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
// vector does not have the model's size.
OpenCvIntrinsics ToOpenCv(const Camera& camera);

// Builds a Camera of `model_id` and the given size (pixels) from OpenCV
// intrinsics. `dist_coeffs` is any continuous CV_32F/CV_64F vector
// (1xN or Nx1). pinhole-radtan accepts N = 4, or N in {5, 8, 12, 14} when
// every coefficient after p2 (k3, k4..k6, s1..s4, taux, tauy) is zero;
// pinhole-equi needs N = 4. Throws InputError (file `file`, field
// "camera_matrix" or "dist_coeffs") for a skewed or malformed K, other sizes
// or non-zero extra coefficients; the result is then Check()ed.
Camera FromOpenCv(CameraModelId model_id, int width, int height, const cv::Matx33d& camera_matrix,
                  const cv::Mat& dist_coeffs, const std::string& file = "");

}  // namespace rigcal
