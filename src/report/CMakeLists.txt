find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
rigcal_add_library(report
  SRCS results_writer.cc format_util.cc console_summary.cc plots.cc
       html_report.cc
  DEPS rigcal_calibration rigcal_odometry rigcal_uncertainty rigcal_estimation rigcal_io rigcal_camera rigcal_geometry rigcal_util
  PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::PLPLOT)
