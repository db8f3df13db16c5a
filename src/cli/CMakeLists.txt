rigcal_add_library(cli
  SRCS command.cc inspect_command.cc board_command.cc render_command.cc
  DEPS rigcal_render rigcal_io rigcal_board rigcal_util
  PRIVATE_DEPS CLI11::CLI11)
