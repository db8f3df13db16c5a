# Tests of the board module.
rigcal_add_test(board board_test SRCS board_test.cc DEPS rigcal_board)
