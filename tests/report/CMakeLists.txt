rigcal_add_test(report report_test SRCS report_test.cc DEPS rigcal_report nlohmann_json::nlohmann_json ${OpenCV_LIBS})
# The written report opened in headless Chromium: loads, every image decodes.
add_test(NAME report/report_in_chromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_in_chromium_test.sh $<TARGET_FILE:rigcal>
          ${RIGCAL_TEST_IMAGES_DIR}/stereo_aprilgrid ${PROJECT_BINARY_DIR}/test_tmp/report_chromium)
set_tests_properties(report/report_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
