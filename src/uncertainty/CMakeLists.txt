rigcal_add_library(uncertainty
  SRCS table1_prediction.cc
  DEPS rigcal_estimation rigcal_geometry rigcal_util)
