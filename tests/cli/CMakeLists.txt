rigcal_add_test(cli commands_test SRCS commands_test.cc DEPS rigcal_cli rigcal_io)
# The installed binary itself: --help lists the commands, exit codes hold.
add_test(NAME cli/rigcal_help COMMAND rigcal --help)
set_tests_properties(cli/rigcal_help PROPERTIES
  PASS_REGULAR_EXPRESSION "calibrate.*detect.*render.*simulate")
add_test(NAME cli/rigcal_unknown_command COMMAND rigcal frobnicate)
set_tests_properties(cli/rigcal_unknown_command PROPERTIES WILL_FAIL TRUE)
