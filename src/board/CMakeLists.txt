rigcal_add_library(board
  SRCS board.cc
  DEPS rigcal_util Eigen3::Eigen)
