add_library(rigcal_testing STATIC testing/test_main.cc testing/test_util.cc)
target_include_directories(rigcal_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rigcal_testing PUBLIC rigcal_geometry GTest::gtest GTest::gmock)
target_compile_definitions(rigcal_testing PRIVATE RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
rigcal_set_test_flags(rigcal_testing)

# Full-length renders of the shipped scenes (test_images ships only their
# first frames), made once per test run into the build tree by the product's
# own renderer; tests that need them declare FIXTURES_REQUIRED rendered_<set>.
set(RIGCAL_RENDERED_DIR "${PROJECT_BINARY_DIR}/rendered")
# The renderer the fixtures run: this build's rigcal, unless RIGCAL_RENDERER
# names another one (tools/sanitize.sh passes the Release build's, since a
# full render under ASan takes minutes per set; the renderer's own tests still
# run under the sanitizers). The output is the same: the renderer is deterministic.
set(RIGCAL_RENDERER "" CACHE FILEPATH "rigcal binary the render fixtures run (default: this build's)")
if(RIGCAL_RENDERER)
  set(RIGCAL_RENDER_COMMAND "${RIGCAL_RENDERER}")
else()
  set(RIGCAL_RENDER_COMMAND rigcal)
endif()
foreach(set stereo_aprilgrid stereo_checkerboard nonoverlap_aprilgrid nonoverlap_board_and_scene
            surround_aprilgrid line_mixed rig_board_and_scene)
  add_test(NAME render/full_${set}
    COMMAND ${RIGCAL_RENDER_COMMAND} render ${RIGCAL_TEST_IMAGES_DIR}/${set}/scene.yaml
            --out ${RIGCAL_RENDERED_DIR}/${set} --force)
  set_tests_properties(render/full_${set} PROPERTIES FIXTURES_SETUP rendered_${set})
endforeach()
# Renders of boards people own (issue 20), scenes kept with the calibration tests: ChArUco
# and circle-grid stereo sets, a 3-camera symmetric circle-grid rig; and of lens models
# (issue 19): four cameras of four models, a 200-degree fisheye pair.
foreach(scene stereo_charuco stereo_acircles trinocular_circles lens_models fisheye_stereo)
  add_test(NAME render/${scene}
    COMMAND ${RIGCAL_RENDER_COMMAND} render
            ${PROJECT_SOURCE_DIR}/tests/calibration/scenes/${scene}.yaml
            --out ${RIGCAL_RENDERED_DIR}/${scene} --force)
  set_tests_properties(render/${scene} PROPERTIES FIXTURES_SETUP rendered_${scene})
endforeach()

add_subdirectory(layering)
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(camera)
add_subdirectory(board)
add_subdirectory(io)
add_subdirectory(estimation)
add_subdirectory(uncertainty)
add_subdirectory(render)
add_subdirectory(detection)
add_subdirectory(pose)
add_subdirectory(odometry)
add_subdirectory(rig)
add_subdirectory(simulation)
add_subdirectory(report)
add_subdirectory(calibration)
add_subdirectory(cli)
add_subdirectory(robustness)
add_subdirectory(scale)
add_subdirectory(install)
