# Intrinsics calibration, board poses with covariance, board odometry and frame
# synchronisation. Sees OpenCV (planar PnP, initCameraMatrix2D) only in its .cc files.
# Links rigcal_estimation for the measurement types it produces (measurements.h).
rigcal_add_library(pose
  SRCS
    board_odometry.cc
    board_pose.cc
    frame_sync.cc
    intrinsics_calibration.cc
    marginal_covariance.cc
    planar_pnp.cc
  DEPS rigcal_camera rigcal_detection rigcal_estimation rigcal_io rigcal_geometry rigcal_util
       Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS ${OpenCV_LIBS})
