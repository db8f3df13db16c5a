# `rigcal calibrate` end to end (reads test_images/ and ../shared/data).
rigcal_add_test(calibration calibrate_command_test
  SRCS calibrate_command_test.cc ${PROJECT_SOURCE_DIR}/tests/pose/pose_test_util.cc
  DEPS rigcal_cli rigcal_calibration nlohmann_json::nlohmann_json)
add_dependencies(calibration_calibrate_command_test rigcal)
target_include_directories(calibration_calibrate_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose)
target_compile_definitions(calibration_calibrate_command_test PRIVATE
  RIGCAL_RENDERED_DIR="${RIGCAL_RENDERED_DIR}")
set_tests_properties(calibration/calibrate_command_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_aprilgrid;rendered_stereo_checkerboard;rendered_nonoverlap_aprilgrid")
