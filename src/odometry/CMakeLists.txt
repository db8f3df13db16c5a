# Monocular visual odometry for Model C (a camera that sees no board). Sees
# OpenCV (KLT from the video module, essential matrix and PnP from calib3d)
# only in its .cc files and private headers; the public header is OpenCV-free.
# Links rigcal_pose for CameraMotions / MotionsFromBoardPoses (board_odometry.h).
rigcal_add_library(odometry
  SRCS
    bundle_adjustment.cc
    feature_tracker.cc
    pipeline.cc
    two_view.cc
    visual_odometry.cc
    vo_geometry.cc
    vo_map.cc
  DEPS rigcal_pose rigcal_detection rigcal_estimation rigcal_data rigcal_camera rigcal_geometry rigcal_util
       Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS ${OpenCV_LIBS} opencv_video)
