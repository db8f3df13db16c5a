# Board detection (AprilGrids, checkerboards) and observation files. The only
# module that sees apriltag; sees OpenCV.
rigcal_add_library(detection
  SRCS
    aprilgrid_detector.cc
    board_detector.cc
    checkerboard_detector.cc
    dataset_detection.cc
    corner_refinement.cc
    homography.cc
    observation.cc
    observation_io.cc
    quad_candidates.cc
    tag_decoder.cc
    tag_family.cc
  DEPS rigcal_io rigcal_board rigcal_util Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS apriltag::apriltag)
