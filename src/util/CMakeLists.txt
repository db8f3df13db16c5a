rigcal_add_library(util SRCS error.cc atomic_file.cc random.cc)
