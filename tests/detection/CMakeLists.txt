# Tests of the detection module (and of `rigcal detect`).
add_library(rigcal_detection_testing STATIC synthetic_board.cc detection_test_util.cc)
target_include_directories(rigcal_detection_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rigcal_detection_testing PUBLIC rigcal_detection rigcal_board Eigen3::Eigen
  ${OpenCV_LIBS} PRIVATE apriltag::apriltag)
target_compile_definitions(rigcal_detection_testing PRIVATE
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}"
  RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}")
rigcal_set_test_flags(rigcal_detection_testing)

rigcal_add_test(detection corner_refinement_test SRCS corner_refinement_test.cc
  DEPS rigcal_detection)
rigcal_add_test(detection aprilgrid_detector_test SRCS aprilgrid_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing rigcal_io)
rigcal_add_test(detection checkerboard_detector_test SRCS checkerboard_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing rigcal_io)
rigcal_add_test(detection observation_io_test SRCS observation_io_test.cc DEPS rigcal_io)
rigcal_add_test(detection board_detector_test SRCS board_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing)

# ChArUco boards and circle grids against the truth and OpenCV's pipelines (issue 20), on
# the renders of tests/calibration/scenes/stereo_{charuco,acircles}.yaml.
rigcal_add_test(detection owned_boards_detector_test SRCS owned_boards_detector_test.cc
  DEPS rigcal_detection rigcal_detection_testing rigcal_io opencv_aruco)
target_compile_definitions(detection_owned_boards_detector_test PRIVATE
  RIGCAL_RENDERED_DIR="${RIGCAL_RENDERED_DIR}")
set_tests_properties(detection/owned_boards_detector_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_charuco;rendered_stereo_acircles")

# `rigcal detect`, called as the binary calls it.
rigcal_add_test(detection detect_command_test SRCS detect_command_test.cc
  DEPS rigcal_cli rigcal_detection rigcal_detection_testing rigcal_io)

# Full renders the AprilGrid test measures on (test_images ships only the
# first frames of each set): the shared fixtures of tests/CMakeLists.txt for
# the stereo and non-overlapping sets, and, made here, the fisheye and
# degenerate-translation sets and two grids of 1-bit-border tags
# (scenes/aprilgrid_1bit_*.yaml, clean and noisy).
foreach(set fisheye_aprilgrid degenerate_translation)
  add_test(NAME detection/render_${set}
    COMMAND ${RIGCAL_RENDER_COMMAND} render ${RIGCAL_TEST_IMAGES_DIR}/${set}/scene.yaml
            --out ${RIGCAL_RENDERED_DIR}/detection_${set} --force)
  set_tests_properties(detection/render_${set} PROPERTIES FIXTURES_SETUP detection_rendered_${set})
endforeach()
foreach(scene aprilgrid_1bit_clean aprilgrid_1bit_noisy)
  add_test(NAME detection/render_${scene}
    COMMAND ${RIGCAL_RENDER_COMMAND} render ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${scene}.yaml
            --out ${RIGCAL_RENDERED_DIR}/detection_${scene} --force)
  set_tests_properties(detection/render_${scene} PROPERTIES FIXTURES_SETUP detection_rendered_${scene})
endforeach()
set_tests_properties(detection/aprilgrid_detector_test PROPERTIES FIXTURES_REQUIRED
  "rendered_stereo_aprilgrid;rendered_nonoverlap_aprilgrid;detection_rendered_fisheye_aprilgrid;detection_rendered_degenerate_translation;detection_rendered_aprilgrid_1bit_clean;detection_rendered_aprilgrid_1bit_noisy")
