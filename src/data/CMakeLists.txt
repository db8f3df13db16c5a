# Plain data shared by every layer above: observations, measurements, board
# poses, a dataset's cameras and frames, frame ids and their order, frame
# synchronisation. No OpenCV, no YAML, no solver.
rigcal_add_library(data
  SRCS observation.cc measurements.cc board_pose.cc dataset.cc frame_sync.cc
  DEPS rigcal_geometry rigcal_util Eigen3::Eigen)
