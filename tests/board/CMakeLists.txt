# Tests of the board module.
rigcal_add_test(board board_test SRCS board_test.cc DEPS rigcal_board)
rigcal_add_test(board tag36h11_test SRCS tag36h11_test.cc DEPS rigcal_board)
rigcal_add_test(board owned_boards_test SRCS owned_boards_test.cc DEPS rigcal_board opencv_aruco)
