# Tests of the render module.
rigcal_add_test(render board_texture_test SRCS board_texture_test.cc
  DEPS rigcal_render apriltag::apriltag opencv_aruco opencv_core)
rigcal_add_test(render coverage_test SRCS coverage_test.cc DEPS rigcal_render)
rigcal_add_test(render renderer_test SRCS renderer_test.cc
  DEPS rigcal_render apriltag::apriltag)
rigcal_add_test(render scene_test SRCS scene_test.cc DEPS rigcal_render)
rigcal_add_test(render test_images_test SRCS test_images_test.cc DEPS rigcal_render)

rigcal_add_test(render plane_test SRCS plane_test.cc
  DEPS rigcal_render opencv_core opencv_imgcodecs opencv_imgproc opencv_video)
