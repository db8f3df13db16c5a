# Synthetic dataset renderer (OpenCV only for PNG encoding; the tag36h11 code
# table comes from board).
rigcal_add_library(render
  SRCS board_texture.cc coverage.cc plane_texture.cc renderer.cc trajectory.cc scene.cc
       render_dataset.cc observe.cc
  DEPS rigcal_camera rigcal_board rigcal_data rigcal_io rigcal_geometry rigcal_util Eigen3::Eigen
  PRIVATE_DEPS opencv_core opencv_imgcodecs Threads::Threads)
