rigcal_add_library(cli
  SRCS command.cc inspect_command.cc board_command.cc render_command.cc detect_command.cc
       calibrate_command.cc config_file.cc simulate_command.cc
  DEPS rigcal_calibration rigcal_simulation rigcal_simulation_opencv rigcal_render
       rigcal_detection rigcal_report rigcal_io rigcal_board rigcal_util CLI11::CLI11
  PRIVATE_DEPS ${OpenCV_LIBS})
