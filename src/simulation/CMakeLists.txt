# The paper's Monte Carlo (scenario generator, lean ML solver, theta sweep). No OpenCV in
# rigcal_simulation; the OpenCV hand-eye comparison is the separate adapter library
# rigcal_simulation_opencv (the one place above detection/pose/render that sees OpenCV).
rigcal_add_library(simulation
  SRCS paper_scenario.cc fast_ml.cc monte_carlo.cc
  DEPS rigcal_uncertainty rigcal_estimation rigcal_geometry rigcal_util Eigen3::Eigen
       Threads::Threads)

rigcal_add_library(simulation_opencv
  SRCS opencv_hand_eye.cc
  DEPS rigcal_simulation
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(rigcal_simulation_opencv PRIVATE ${OpenCV_INCLUDE_DIRS})
