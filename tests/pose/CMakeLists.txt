# Tests of the pose module. pose_test_util.cc makes synthetic board views.
add_library(rigcal_pose_testing STATIC pose_test_util.cc)
target_link_libraries(rigcal_pose_testing PUBLIC rigcal_pose rigcal_board rigcal_testing)
target_include_directories(rigcal_pose_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rigcal_pose_testing PRIVATE
  RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}"
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}")

rigcal_add_test(pose reprojection_error_test SRCS reprojection_error_test.cc
  DEPS rigcal_pose_testing)
rigcal_add_test(pose board_pose_test SRCS board_pose_test.cc DEPS rigcal_pose_testing)
rigcal_add_test(pose intrinsics_calibration_test SRCS intrinsics_calibration_test.cc
  DEPS rigcal_pose_testing rigcal_detection ${OpenCV_LIBS})
rigcal_add_test(pose board_odometry_test SRCS board_odometry_test.cc DEPS rigcal_pose_testing)
rigcal_add_test(pose test_images_test SRCS test_images_test.cc
  DEPS rigcal_pose_testing rigcal_render rigcal_detection rigcal_estimation rigcal_io)
rigcal_add_test(pose intrinsics_propagation_test SRCS intrinsics_propagation_test.cc
  DEPS rigcal_pose_testing)
rigcal_add_test(pose model_selection_test SRCS model_selection_test.cc
  DEPS rigcal_pose rigcal_render)
target_compile_definitions(pose_model_selection_test PRIVATE RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
