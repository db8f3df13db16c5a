rigcal_add_test(util error_test SRCS error_test.cc DEPS rigcal_util)
rigcal_add_test(util atomic_file_test SRCS atomic_file_test.cc DEPS rigcal_util)
rigcal_add_test(util parallel_test SRCS parallel_test.cc DEPS rigcal_util)
rigcal_add_test(util closest_name_test SRCS closest_name_test.cc DEPS rigcal_util)
