# Tests of the camera module.
rigcal_add_test(camera camera_models_test SRCS camera_models_test.cc
  DEPS rigcal_camera rigcal_camera_opencv ${OpenCV_LIBS})
rigcal_add_test(camera camera_test SRCS camera_test.cc DEPS rigcal_camera)
rigcal_add_test(camera opencv_conversion_test SRCS opencv_conversion_test.cc
  DEPS rigcal_camera_opencv)
