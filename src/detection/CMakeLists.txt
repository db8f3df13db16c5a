# Board detection (AprilGrids, checkerboards, ChArUco boards, circle grids) in images and
# datasets. Runs apriltag's quad detector (board only reads its code table) and OpenCV's
# ArUco marker and circle-grid finders; sees OpenCV.
rigcal_add_library(detection
  SRCS
    aprilgrid_detector.cc
    board_detector.cc
    charuco_detector.cc
    checkerboard_detector.cc
    circlegrid_detector.cc
    dataset_detection.cc
    detection_drawing.cc
    corner_refinement.cc
    quad_edge_refinement.cc
    homography.cc
    quad_candidates.cc
    tag_decoder.cc
    tag_family.cc
  DEPS rigcal_data rigcal_board rigcal_util Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS apriltag::apriltag)
