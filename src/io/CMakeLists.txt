rigcal_add_library(io
  SRCS yaml_reader.cc target_yaml.cc camchain_yaml.cc camera_intrinsics.cc dataset.cc
    observation_io.cc
  DEPS rigcal_data rigcal_board rigcal_camera rigcal_geometry rigcal_util
       yaml-cpp)  # public: yaml_reader.h is rigcal's strict YAML reader for every module
