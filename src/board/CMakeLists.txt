# Planar targets, the tag36h11 code book (apriltag's family table, read once) and OpenCV's
# ArUco dictionaries (for ChArUco boards; OpenCV stays out of the public headers).
rigcal_add_library(board
  SRCS board.cc tag36h11.cc aruco_dictionary.cc
  DEPS rigcal_util Eigen3::Eigen
  PRIVATE_DEPS apriltag::apriltag opencv_aruco opencv_core)
