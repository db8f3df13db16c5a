# Extrinsic estimators for Models A, B and C. No OpenCV here: estimation works on
# poses and covariances only (README, "Source layout").
rigcal_add_library(estimation
  SRCS
    estimation_result.cc
    extrinsic_model.cc
    marginal_covariance.cc
    estimator_options.cc
    nuisance_problem.cc
    observability.cc
    run_estimator.cc
    solver_termination.cc
    model_ax_b.cc
    model_ax_yb.cc
    model_ax_xb.cc
    model_ax_xb_scaled.cc
    solvers/kronecker_rotation.cc
    solvers/solve_ax_b.cc
    solvers/solve_ax_yb_shah.cc
    solvers/solve_ax_xb_park_martin.cc
    solvers/solve_ax_xb_scaled.cc
  DEPS rigcal_data rigcal_geometry rigcal_util Eigen3::Eigen Ceres::ceres)
target_include_directories(rigcal_estimation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
