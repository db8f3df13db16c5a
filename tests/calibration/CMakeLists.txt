# `rigcal calibrate` end to end (reads test_images/ and ../shared/data).
add_library(calibrate_test_util STATIC calibrate_test_util.cc)
target_link_libraries(calibrate_test_util PUBLIC rigcal_cli rigcal_calibration
                      nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(calibrate_test_util PRIVATE
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}" RIGCAL_RENDERED_DIR="${RIGCAL_RENDERED_DIR}"
  RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
rigcal_set_test_flags(calibrate_test_util)

rigcal_add_test(calibration calibrate_command_test
  SRCS calibrate_command_test.cc ${PROJECT_SOURCE_DIR}/tests/pose/pose_test_util.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration nlohmann_json::nlohmann_json)
add_dependencies(calibration_calibrate_command_test rigcal)
target_include_directories(calibration_calibrate_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose)
target_compile_definitions(calibration_calibrate_command_test PRIVATE
  RIGCAL_RENDERED_DIR="${RIGCAL_RENDERED_DIR}")
set_tests_properties(calibration/calibrate_command_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_aprilgrid;rendered_stereo_checkerboard;rendered_nonoverlap_aprilgrid")

# results.json's provenance, OUTDIR/config.yaml and --config (issue 20).
rigcal_add_test(calibration provenance_test
  SRCS provenance_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration nlohmann_json::nlohmann_json)
add_dependencies(calibration_provenance_test rigcal)

# camchain.yaml against Kalibr's camchain reader (issue 20).
rigcal_add_test(calibration kalibr_interop_test
  SRCS kalibr_interop_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_io yaml-cpp)
set_tests_properties(calibration/kalibr_interop_test PROPERTIES
  FIXTURES_REQUIRED rendered_surround_aprilgrid)

# --observations without a target file (issue 20).
rigcal_add_test(calibration observations_test
  SRCS observations_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_io)
set_tests_properties(calibration/observations_test PROPERTIES
  FIXTURES_REQUIRED "rendered_line_mixed;rendered_trinocular_circles")

# ChArUco and asymmetric circle-grid stereo renders calibrate to the truth (issue 20).
rigcal_add_test(calibration owned_boards_test
  SRCS owned_boards_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration)
set_tests_properties(calibration/owned_boards_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_charuco;rendered_stereo_acircles")

# Model C with monocular visual odometry for a camera that sees no board (issue 9).
rigcal_add_test(calibration visual_odometry_calibrate_test
  SRCS visual_odometry_calibrate_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_render yaml-cpp)
add_dependencies(calibration_visual_odometry_calibrate_test rigcal)
set_tests_properties(calibration/visual_odometry_calibrate_test PROPERTIES
  FIXTURES_REQUIRED "rendered_nonoverlap_board_and_scene")

# Trust gates (issue 15): renders of the ways a calibration goes wrong
# (scenes/trust_*.yaml), made at test time into the build tree.
foreach(scene trust_translation_only trust_board_copies trust_moved_board trust_smooth_stereo)
  add_test(NAME render/${scene}
    COMMAND ${RIGCAL_RENDER_COMMAND} render ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${scene}.yaml
            --out ${RIGCAL_RENDERED_DIR}/${scene} --force)
  set_tests_properties(render/${scene} PROPERTIES FIXTURES_SETUP rendered_${scene})
endforeach()
rigcal_add_test(calibration trust_gates_test
  SRCS trust_gates_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_io nlohmann_json::nlohmann_json)
target_include_directories(calibration_trust_gates_test PRIVATE ${PROJECT_SOURCE_DIR}/src/calibration)
set_tests_properties(calibration/trust_gates_test PROPERTIES
  FIXTURES_REQUIRED "rendered_stereo_aprilgrid;rendered_trust_translation_only;rendered_trust_board_copies;rendered_trust_moved_board;rendered_trust_smooth_stereo")

# N-camera rigs (issue 17): the camera graph's pieces, and `rigcal calibrate` on the
# multi-camera renders (surround, mixed line, visual-odometry rear camera), one-camera sets.
rigcal_add_test(calibration rig_graph_test
  SRCS rig_graph_test.cc
  DEPS rigcal_calibration)
target_include_directories(calibration_rig_graph_test PRIVATE ${PROJECT_SOURCE_DIR}/src/calibration)
rigcal_add_test(calibration multicam_test
  SRCS multicam_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_render rigcal_io)
set_tests_properties(calibration/multicam_test PROPERTIES
  FIXTURES_REQUIRED "rendered_surround_aprilgrid;rendered_line_mixed;rendered_rig_board_and_scene")

# Camera models beyond radtan-4 (issue 19): renders of scenes/lens_models.yaml and
# scenes/fisheye_stereo.yaml through rigcal calibrate, and the detector on the fisheye pair.
rigcal_add_test(calibration lens_models_test
  SRCS lens_models_test.cc
  DEPS calibrate_test_util rigcal_cli rigcal_calibration rigcal_detection_testing rigcal_io)
set_tests_properties(calibration/lens_models_test PROPERTIES
  FIXTURES_REQUIRED "rendered_lens_models;rendered_fisheye_stereo")
