# The calibrate pipeline: observations -> intrinsics -> poses -> Models A/B/C -> rig, and
# its result type (calibration_report.h), which the report module writes out.
rigcal_add_library(calibration
  SRCS calibration_report.cc calibrate.cc diagnosis.cc pair_models.cc recommend.cc rig_graph.cc trust_gates.cc
       visual_model_c.cc
  DEPS rigcal_rig rigcal_odometry rigcal_pose rigcal_uncertainty rigcal_estimation rigcal_detection
       rigcal_data rigcal_io rigcal_board rigcal_camera rigcal_geometry rigcal_util)
