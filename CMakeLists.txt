cmake_minimum_required(VERSION 3.25)
project(rigcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIGCAL_BUILD_TESTS "Build the unit tests" ON)

# Every dependency comes from a Debian 12 package (tools/install_deps.sh).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco features2d)
find_package(apriltag REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

include(cmake/rigcal_helpers.cmake)

set(RIGCAL_TEST_IMAGES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/test_images")
set(RIGCAL_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")

if(RIGCAL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

add_subdirectory(src)
add_subdirectory(tools)
if(RIGCAL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
