# Tests of the detection module (and of `rigcal detect`).
add_library(rigcal_detection_testing STATIC synthetic_board.cc detection_test_util.cc)
target_include_directories(rigcal_detection_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigcal_detection_testing PUBLIC rigcal_detection rigcal_board Eigen3::Eigen
  ${OpenCV_LIBS} PRIVATE apriltag::apriltag)
target_compile_definitions(rigcal_detection_testing PRIVATE
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}"
  RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}")
rigcal_set_warnings(rigcal_detection_testing)

rigcal_add_test(detection corner_refinement_test SRCS corner_refinement_test.cc
  DEPS rigcal_detection)
rigcal_add_test(detection aprilgrid_detector_test SRCS aprilgrid_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing rigcal_io)
rigcal_add_test(detection checkerboard_detector_test SRCS checkerboard_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing rigcal_io)
rigcal_add_test(detection observation_io_test SRCS observation_io_test.cc DEPS rigcal_detection)
rigcal_add_test(detection board_detector_test SRCS board_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing)

# `rigcal detect`, called as the binary calls it.
rigcal_add_test(detection detect_command_test SRCS detect_command_test.cc
  DEPS rigcal_cli rigcal_detection rigcal_detection_testing rigcal_io)
