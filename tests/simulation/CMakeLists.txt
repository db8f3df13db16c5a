# Tests of the simulation module (and of `rigcal simulate`).
rigcal_add_test(simulation fast_ml_test SRCS fast_ml_test.cc DEPS rigcal_simulation)
rigcal_add_test(simulation monte_carlo_test SRCS monte_carlo_test.cc DEPS rigcal_simulation)

# `rigcal simulate`, called as the binary calls it.
rigcal_add_test(simulation simulate_command_test SRCS simulate_command_test.cc
  DEPS rigcal_cli rigcal_simulation)
