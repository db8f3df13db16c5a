# Camera models (OpenCV-free) and, separately, their OpenCV conversions.
rigcal_add_library(camera
  SRCS camera.cc
  DEPS rigcal_util rigcal_geometry Eigen3::Eigen Ceres::ceres)

# opencv_conversion.h exposes cv:: types, so OpenCV is a public dependency here.
rigcal_add_library(camera_opencv
  SRCS opencv_conversion.cc
  DEPS rigcal_camera ${OpenCV_LIBS})
