# Tests of the rig module. rig_test_util.cc makes synthetic rigs (on pose's test helpers).
add_library(rigcal_rig_testing STATIC rig_test_util.cc)
target_link_libraries(rigcal_rig_testing PUBLIC rigcal_rig rigcal_pose_testing)
target_include_directories(rigcal_rig_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

rigcal_add_test(rig rig_reprojection_error_test SRCS rig_reprojection_error_test.cc
  DEPS rigcal_rig_testing)
rigcal_add_test(rig rig_bundle_adjustment_test SRCS rig_bundle_adjustment_test.cc
  DEPS rigcal_rig_testing)

# cv::stereoCalibrate on rigcal observations (reference for the real-data test and bench_rig).
add_library(rigcal_rig_opencv STATIC opencv_stereo.cc)
target_link_libraries(rigcal_rig_opencv PUBLIC rigcal_camera rigcal_detection ${OpenCV_LIBS})
target_include_directories(rigcal_rig_opencv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

rigcal_add_test(rig rig_real_data_test SRCS rig_real_data_test.cc
  DEPS rigcal_rig_testing rigcal_rig_opencv rigcal_render rigcal_io)
