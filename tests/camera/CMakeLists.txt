# Tests of the camera module.
rigcal_add_test(camera camera_models_test SRCS camera_models_test.cc
  DEPS rigcal_camera rigcal_camera_opencv ${OpenCV_LIBS})
rigcal_add_test(camera camera_test SRCS camera_test.cc DEPS rigcal_camera)
rigcal_add_test(camera opencv_conversion_test SRCS opencv_conversion_test.cc
  DEPS rigcal_camera_opencv)
# opencv_ccalib (cv::omnidir, the reference for Mei's model) is imported by
# find_package(OpenCV) with every other module; only this test links it.
rigcal_add_test(camera wide_models_test SRCS wide_models_test.cc
  DEPS rigcal_camera rigcal_camera_opencv ${OpenCV_LIBS} opencv_ccalib)
