# Scale (issue 16): Model C's frame budget, the sparse intrinsics covariance, thread-count
# invariance and the wrong-target probe. Times are measured by tools/bench/bench_scale.
rigcal_add_test(scale scale_test SRCS scale_test.cc
  DEPS rigcal_robustness_testing rigcal_calibration rigcal_render rigcal_pose rigcal_cli
       rigcal_detection Ceres::ceres)
target_include_directories(scale_scale_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/robustness)
target_compile_definitions(scale_scale_test PRIVATE RIGCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
