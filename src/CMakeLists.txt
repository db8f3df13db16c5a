# Modules in layering order, lowest first: each module includes headers of, and
# links, only modules listed before it (README, "Source layout", gives each
# module's job). tools/check_layering.cmake reads this list and enforces it;
# CTest runs it as layering/check.
#
#   util         errors, atomic files, threads, random numbers
#   geometry     rotations, rigid transforms, covariance propagation
#   camera       camera models (projection, Jacobians)
#   board        calibration targets (AprilGrid, checkerboard) and the tag code book
#   data         plain data every layer shares: observations, measurements, board
#                poses, a dataset's cameras and frames, frame ids and their order
#   io           files: target.yaml, camchain.yaml, observation CSVs, dataset discovery
#   estimation   Models A, B, C on poses and covariances (no OpenCV)
#   rig          pixel-level Models A/B: the N-camera rig bundle adjustment, on the
#                board poses its caller computed once per camera (no OpenCV)
#   uncertainty  the paper's Table I predictions
#   render       synthetic datasets with ground truth
#   detection    board detectors on images and datasets
#   pose         board poses with covariance, intrinsics calibration, board odometry,
#                the rig's pose-level start (rig_initialization.h)
#   odometry     feature-based monocular visual odometry
#   simulation   the paper's Monte Carlo
#   calibration  the calibrate pipeline and its result (CalibrationReport)
#   report       console summary, results.json, camchain.yaml, report.html
#   cli          the rigcal commands
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(camera)
add_subdirectory(board)
add_subdirectory(data)
add_subdirectory(io)
add_subdirectory(estimation)
add_subdirectory(rig)
add_subdirectory(uncertainty)
add_subdirectory(render)
add_subdirectory(detection)
add_subdirectory(pose)
add_subdirectory(odometry)
add_subdirectory(simulation)
add_subdirectory(calibration)
add_subdirectory(report)
add_subdirectory(cli)

# The installed library: `find_package(rigcal)` gives rigcal::rigcal (every module; or
# rigcal::<module> for one), its dependencies found by rigcalConfig.cmake. In this build
# tree the same target is rigcal::rigcal too.
add_library(rigcal_library INTERFACE)
target_link_libraries(rigcal_library INTERFACE
  rigcal_cli rigcal_report rigcal_calibration rigcal_simulation rigcal_simulation_opencv
  rigcal_odometry rigcal_pose rigcal_detection rigcal_render rigcal_uncertainty rigcal_rig
  rigcal_estimation rigcal_io rigcal_data rigcal_board rigcal_camera rigcal_camera_opencv
  rigcal_geometry rigcal_util)
set_target_properties(rigcal_library PROPERTIES EXPORT_NAME rigcal)
add_library(rigcal::rigcal ALIAS rigcal_library)
install(TARGETS rigcal_library EXPORT rigcalTargets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/rigcal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(RIGCAL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rigcal)
install(EXPORT rigcalTargets NAMESPACE rigcal:: DESTINATION ${RIGCAL_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rigcalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rigcalConfig.cmake INSTALL_DESTINATION ${RIGCAL_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rigcalConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rigcalConfig.cmake ${PROJECT_BINARY_DIR}/rigcalConfigVersion.cmake
  DESTINATION ${RIGCAL_CMAKE_DIR})
