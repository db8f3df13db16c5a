# Tests of the estimation module. The paper's Section V data come from the simulation module
# (rigcal/simulation/paper_scenario.h); monte_carlo_stats.cc accumulates the tests' errors.
add_library(rigcal_estimation_testing STATIC monte_carlo_stats.cc)
target_link_libraries(rigcal_estimation_testing PUBLIC rigcal_estimation rigcal_simulation
  rigcal_testing)
target_include_directories(rigcal_estimation_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

rigcal_add_test(estimation model_ax_xb_test SRCS model_ax_xb_test.cc
  DEPS rigcal_estimation_testing)
rigcal_add_test(estimation cost_functions_test SRCS cost_functions_test.cc
  DEPS rigcal_estimation_testing)
rigcal_add_test(estimation solvers_test SRCS solvers_test.cc DEPS rigcal_estimation_testing)
rigcal_add_test(estimation model_ax_b_test SRCS model_ax_b_test.cc DEPS rigcal_estimation_testing)
rigcal_add_test(estimation model_ax_yb_test SRCS model_ax_yb_test.cc DEPS rigcal_estimation_testing)
rigcal_add_test(estimation measurements_test SRCS measurements_test.cc
  DEPS rigcal_estimation_testing)
rigcal_add_test(estimation correlated_motions_test SRCS correlated_motions_test.cc
  DEPS rigcal_estimation_testing)
rigcal_add_test(estimation model_c_scale_test SRCS model_c_scale_test.cc
  DEPS rigcal_estimation_testing)
