# The install test (issue 20): `cmake --install` of this build into a fresh prefix, then a
# consumer project configured against that prefix alone (find_package(rigcal)), built and
# run on a shipped dataset. Fails when the exported targets still point into the source or
# build tree.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DDATASET=... -P install_and_build.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(status)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
file(READ "${prefix}/lib/cmake/rigcal/rigcalTargets.cmake" targets)
foreach(tree "${SOURCE_DIR}" "${BUILD_DIR}")
  string(FIND "${targets}" "${tree}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the installed rigcalTargets.cmake names ${tree}")
  endif()
endforeach()
foreach(file bin/rigcal include/rigcal/calibration/calibrate.h lib/librigcal_util.a
             lib/cmake/rigcal/rigcalConfigVersion.cmake)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/build"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer" "${DATASET}")
message("${output}")
