# Intrinsics calibration, board poses with covariance, board odometry, and the pose-level
# start of the rig bundle adjustment (rig_initialization.h). Sees OpenCV (planar PnP,
# initCameraMatrix2D) only in its .cc files.
rigcal_add_library(pose
  SRCS
    board_odometry.cc
    board_pose.cc
    intrinsics_calibration.cc
    model_selection.cc
    rig_initialization.cc
    planar_pnp.cc
  DEPS rigcal_rig rigcal_estimation rigcal_board rigcal_camera rigcal_data rigcal_geometry
       rigcal_util Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS ${OpenCV_LIBS})
