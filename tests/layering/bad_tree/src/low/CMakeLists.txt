rigcal_add_library(low SRCS low.cc DEPS rigcal_high_extra)
