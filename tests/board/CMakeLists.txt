# Tests of the board module.
rigcal_add_test(board board_test SRCS board_test.cc DEPS rigcal_board)
rigcal_add_test(board tag36h11_test SRCS tag36h11_test.cc DEPS rigcal_board)
