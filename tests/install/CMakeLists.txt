# `cmake --install` and a consumer project built against the installed tree alone.
add_test(NAME install/consumer_project
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/test_tmp/install
          -DDATASET=${RIGCAL_TEST_IMAGES_DIR}/stereo_aprilgrid
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.cmake)
# The shipped stereo set's truth is |t| = 110.077 mm (README's example); Model A lands
# within 0.02 mm of it.
set_tests_properties(install/consumer_project PROPERTIES
  PASS_REGULAR_EXPRESSION "cam0 -> cam1: recommended A, baseline_mm 110\\.0[6-9][0-9]"
  TIMEOUT 600)
