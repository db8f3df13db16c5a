# Tests of the odometry module. textured_room.cc renders textured-room image
# sequences (ray casting through rigcal's Camera); vo_test_util.cc compares
# motions with ground truth. bundle_adjustment_test includes the module's
# private headers (src/odometry) to test the adjustment and its covariance alone.
add_library(rigcal_odometry_testing STATIC textured_room.cc vo_test_util.cc)
target_link_libraries(rigcal_odometry_testing PUBLIC rigcal_odometry rigcal_testing ${OpenCV_LIBS})
target_include_directories(rigcal_odometry_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
rigcal_set_test_flags(rigcal_odometry_testing)

rigcal_add_test(odometry visual_odometry_test SRCS visual_odometry_test.cc
  DEPS rigcal_odometry_testing)
rigcal_add_test(odometry feature_tracker_test SRCS feature_tracker_test.cc
  DEPS rigcal_odometry_testing)
target_include_directories(odometry_feature_tracker_test PRIVATE ${PROJECT_SOURCE_DIR}/src/odometry)
rigcal_add_test(odometry bundle_adjustment_test SRCS bundle_adjustment_test.cc
  DEPS rigcal_odometry_testing)
target_include_directories(odometry_bundle_adjustment_test PRIVATE ${PROJECT_SOURCE_DIR}/src/odometry)
rigcal_add_test(odometry vo_diagnosis_test SRCS vo_diagnosis_test.cc DEPS rigcal_odometry_testing)
