rigcal_add_library(io
  SRCS yaml_util.cc target_yaml.cc camchain_yaml.cc camera_intrinsics.cc dataset.cc
  DEPS rigcal_board rigcal_camera rigcal_geometry rigcal_util
  PRIVATE_DEPS yaml-cpp)
