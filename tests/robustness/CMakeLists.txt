# Robustness (issue 10): bad input, full disks and wrong detections, through
# `rigcal calibrate` as the binary calls it. Damaged datasets are made in the
# build tree from copies of test_images/.
add_library(rigcal_robustness_testing STATIC robustness_util.cc)
target_link_libraries(rigcal_robustness_testing PUBLIC rigcal_cli rigcal_util rigcal_testing
  nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(rigcal_robustness_testing PRIVATE
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}")
rigcal_set_test_flags(rigcal_robustness_testing)

rigcal_add_test(robustness bad_input_test SRCS bad_input_test.cc
  DEPS rigcal_robustness_testing rigcal_io ${OpenCV_LIBS})
rigcal_add_test(robustness disk_full_test SRCS disk_full_test.cc DEPS rigcal_robustness_testing)
rigcal_add_test(robustness outlier_test SRCS outlier_test.cc
  DEPS rigcal_robustness_testing rigcal_cli rigcal_detection rigcal_io)
target_compile_definitions(robustness_outlier_test PRIVATE RIGCAL_RENDERED_DIR="${RIGCAL_RENDERED_DIR}")
set_tests_properties(robustness/outlier_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_aprilgrid;rendered_stereo_checkerboard")
# Round two (issue 18): the defects of the second robustness review, one test each.
rigcal_add_test(robustness round_two_test SRCS round_two_test.cc
  DEPS rigcal_robustness_testing rigcal_cli rigcal_detection rigcal_io ${OpenCV_LIBS})
