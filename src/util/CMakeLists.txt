# version.cc is written at build time by cmake/version.cmake (the commit changes
# without a re-configure); the target runs before every build of rigcal_util.
set(RIGCAL_VERSION_CC "${CMAKE_CURRENT_BINARY_DIR}/generated/version.cc")
add_custom_target(rigcal_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${RIGCAL_VERSION_CC}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${RIGCAL_VERSION_CC}
  COMMENT "rigcal version"
  VERBATIM)
rigcal_add_library(util SRCS error.cc atomic_file.cc cleanup.cc random.cc progress.cc option_names.cc
                   closest_name.cc ${RIGCAL_VERSION_CC})
add_dependencies(rigcal_util rigcal_version)
