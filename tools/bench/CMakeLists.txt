# Benchmark programs (not tests).
# bench_estimators: rigcal's Model A/B/C estimators against OpenCV's hand-eye solvers on the
# paper's Section V setup. Reuses the tests' data protocol (tests/estimation/paper_setup.cc).
add_executable(bench_estimators
  bench_estimators.cc
  ${PROJECT_SOURCE_DIR}/tests/estimation/paper_setup.cc)
target_include_directories(bench_estimators PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimation)
target_link_libraries(bench_estimators PRIVATE rigcal_estimation ${OpenCV_LIBS})
rigcal_set_warnings(bench_estimators)
set_target_properties(bench_estimators PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# bench_detection: rigcal's detectors against OpenCV aruco, apriltag 3 and
# findChessboardCornersSB on rendered images (tests/detection's renderer).
add_executable(bench_detection
  ${PROJECT_SOURCE_DIR}/tools/bench/bench_detection.cc
  ${PROJECT_SOURCE_DIR}/tests/detection/synthetic_board.cc)
target_include_directories(bench_detection PRIVATE ${PROJECT_SOURCE_DIR}/tests/detection)
target_link_libraries(bench_detection PRIVATE rigcal_detection apriltag::apriltag ${OpenCV_LIBS})
target_compile_definitions(bench_detection PRIVATE RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}")
rigcal_set_warnings(bench_detection)
set_target_properties(bench_detection PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
