# The calibrate pipeline: observations -> intrinsics -> poses -> Models A/B/C -> report.
rigcal_add_library(calibration
  SRCS calibrate.cc diagnosis.cc pair_models.cc recommend.cc rig_graph.cc trust_gates.cc
       visual_model_c.cc
  DEPS rigcal_report rigcal_rig rigcal_odometry rigcal_pose rigcal_uncertainty rigcal_estimation rigcal_detection
       rigcal_io rigcal_board rigcal_camera rigcal_geometry rigcal_util)
