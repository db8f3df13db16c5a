rigcal_add_library(util SRCS error.cc atomic_file.cc cleanup.cc random.cc progress.cc option_names.cc)
