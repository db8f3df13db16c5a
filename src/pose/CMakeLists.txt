# Intrinsics calibration, board poses with covariance and board odometry. Sees OpenCV (planar PnP, initCameraMatrix2D) only in its .cc files.
rigcal_add_library(pose
  SRCS
    board_odometry.cc
    board_pose.cc
    intrinsics_calibration.cc
    marginal_covariance.cc
    planar_pnp.cc
  DEPS rigcal_camera rigcal_data rigcal_geometry rigcal_util
       Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS ${OpenCV_LIBS})
