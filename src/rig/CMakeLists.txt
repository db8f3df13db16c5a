# Rig bundle adjustment: pixel-level maximum likelihood of the extrinsics of N cameras (with
# board poses, optional intrinsics and board-to-board transforms). No OpenCV.
rigcal_add_library(rig
  SRCS
    rig_bundle_adjustment.cc
    rig_information.cc
    rig_result.cc
  DEPS rigcal_estimation rigcal_data rigcal_camera rigcal_board rigcal_geometry
       rigcal_util Eigen3::Eigen Ceres::ceres)
target_include_directories(rigcal_rig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
