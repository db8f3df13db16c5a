# Planar targets and the tag36h11 code book (apriltag's family table, read once).
rigcal_add_library(board
  SRCS board.cc tag36h11.cc
  DEPS rigcal_util Eigen3::Eigen
  PRIVATE_DEPS apriltag::apriltag)
