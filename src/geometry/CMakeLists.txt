rigcal_add_library(geometry
  SRCS rotation.cc rigid3.cc covariance_propagation.cc se3_manifold.cc
  DEPS rigcal_util Eigen3::Eigen Ceres::ceres)
