# Benchmark programs (not tests).
# bench_estimators: rigcal's Model A/B/C estimators against OpenCV's hand-eye solvers on the
# paper's Section V setup, with the simulation module's scenario (rigcal/simulation/paper_scenario.h).
add_executable(bench_estimators bench_estimators.cc)
target_link_libraries(bench_estimators PRIVATE rigcal_estimation rigcal_simulation ${OpenCV_LIBS})
rigcal_set_warnings(bench_estimators)
set_target_properties(bench_estimators PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_detection: rigcal's detectors against OpenCV aruco, apriltag 3 and
# findChessboardCornersSB on rendered images (tests/detection's renderer).
add_executable(bench_detection
  ${PROJECT_SOURCE_DIR}/tools/bench/bench_detection.cc
  ${PROJECT_SOURCE_DIR}/tests/detection/synthetic_board.cc
  ${PROJECT_SOURCE_DIR}/tests/detection/detection_test_util.cc)
target_include_directories(bench_detection PRIVATE ${PROJECT_SOURCE_DIR}/tests/detection)
target_link_libraries(bench_detection PRIVATE rigcal_detection rigcal_render apriltag::apriltag ${OpenCV_LIBS})
target_compile_definitions(bench_detection PRIVATE RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}"
  RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}" RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rigcal_set_warnings(bench_detection)
set_target_properties(bench_detection PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_simulate: `rigcal simulate`'s default sweep (19 theta x 1000 trials x 3 models) and the
# same trials through OpenCV's hand-eye solvers (rigcal_simulation_opencv).
add_executable(bench_simulate bench_simulate.cc)
target_link_libraries(bench_simulate PRIVATE rigcal_simulation rigcal_simulation_opencv)
rigcal_set_warnings(bench_simulate)
set_target_properties(bench_simulate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_rig: rigcal's rig bundle adjustment (pixel-level Model A) against cv::stereoCalibrate on
# the same detections (synthetic, sourishg webcam stereo, EuRoC AprilGrid CSV). Reuses the
# tests' helpers (tests/rig, tests/pose).
add_executable(bench_rig
  bench_rig.cc
  ${PROJECT_SOURCE_DIR}/tests/rig/opencv_stereo.cc
  ${PROJECT_SOURCE_DIR}/tests/rig/rig_test_util.cc
  ${PROJECT_SOURCE_DIR}/tests/pose/pose_test_util.cc)
target_include_directories(bench_rig PRIVATE ${PROJECT_SOURCE_DIR}/tests/rig
                           ${PROJECT_SOURCE_DIR}/tests/pose)
target_link_libraries(bench_rig PRIVATE rigcal_pose rigcal_rig rigcal_detection rigcal_io ${OpenCV_LIBS})
target_compile_definitions(bench_rig PRIVATE RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}"
                           RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}")
rigcal_set_warnings(bench_rig)
set_target_properties(bench_rig PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_gates: the trust gates' false-alarm rate over N seeded renders of a well-posed
# stereo scene, detected and calibrated as `rigcal calibrate` does.
add_executable(bench_gates bench_gates.cc)
target_link_libraries(bench_gates PRIVATE rigcal_calibration rigcal_render rigcal_detection rigcal_io)
target_compile_definitions(bench_gates PRIVATE RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}"
                           RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
rigcal_set_warnings(bench_gates)
set_target_properties(bench_gates PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_scale: Calibrate's time, peak RSS and error over the first 50 ... 1,500 frames of a long
# smooth stereo AprilGrid sequence (tools/bench/scenes/scale_stereo.yaml), side by side with
# cv::stereoCalibrate on the same corners; prints each column's growth exponent.
add_executable(bench_scale
  bench_scale.cc
  ${PROJECT_SOURCE_DIR}/tests/rig/opencv_stereo.cc)
target_include_directories(bench_scale PRIVATE ${PROJECT_SOURCE_DIR}/tests/rig)
target_link_libraries(bench_scale PRIVATE rigcal_calibration rigcal_render rigcal_io ${OpenCV_LIBS})
target_compile_definitions(bench_scale PRIVATE RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_scale rigcal)
rigcal_set_warnings(bench_scale)
set_target_properties(bench_scale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_multicam: the joint N-camera calibration against two-camera calibrations composed along
# the folder order, on the shipped multi-camera scenes (accuracy, NEES), and the time of
# 4 cameras x 200 frames.
add_executable(bench_multicam bench_multicam.cc)
target_link_libraries(bench_multicam PRIVATE rigcal_calibration rigcal_render rigcal_report)
target_compile_definitions(bench_multicam PRIVATE RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rigcal_set_warnings(bench_multicam)
set_target_properties(bench_multicam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_lens_models: rigcal's camera models against cv::calibrateCamera (rational and default),
# cv::fisheye::calibrate, cv::omnidir::calibrate and mrcal (LENSMODEL_OPENCV8) on the same
# corners of three lenses (tools/bench/scenes/lens_models_checkerboard.yaml).
add_executable(bench_lens_models bench_lens_models.cc)
target_link_libraries(bench_lens_models PRIVATE rigcal_pose rigcal_render rigcal_io ${OpenCV_LIBS}
  opencv_ccalib)
target_compile_definitions(bench_lens_models PRIVATE RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
rigcal_set_warnings(bench_lens_models)
set_target_properties(bench_lens_models PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
