# Layering check: every module may use only the modules below it.
#
#   cmake -DROOT=<source tree> -P tools/check_layering.cmake
#
# The order is the add_subdirectory() order of ROOT/src/CMakeLists.txt, lowest
# first. For each module M it reads
#   - every #include "rigcal/X/..." in src/M and include/rigcal/M, and
#   - every rigcal_X in the DEPS / PRIVATE_DEPS of src/M/CMakeLists.txt
#     (rigcal_X_suffix, e.g. rigcal_camera_opencv, counts as module X),
# and fails, naming the file, the line and the two modules, when X is M's own
# level or above it (other than M itself). CTest runs it as layering/check, so
# CI does too.
cmake_minimum_required(VERSION 3.16)

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "usage: cmake -DROOT=<source tree> -P check_layering.cmake")
endif()

file(STRINGS "${ROOT}/src/CMakeLists.txt" order_lines REGEX "^add_subdirectory\\(")
set(modules "")
foreach(line IN LISTS order_lines)
  string(REGEX REPLACE "^add_subdirectory\\(([a-z_]+)\\).*$" "\\1" module "${line}")
  list(APPEND modules "${module}")
endforeach()
list(LENGTH modules num_modules)
if(num_modules LESS 2)
  message(FATAL_ERROR "${ROOT}/src/CMakeLists.txt: found ${num_modules} add_subdirectory() lines; "
                      "expected the modules in layering order")
endif()

# The module a name (an include directory or a library suffix) belongs to: the
# longest module name that equals it or is followed by '_' in it. Empty when none.
function(owning_module name out)
  set(best "")
  foreach(m IN LISTS modules)
    string(LENGTH "${m}" len)
    string(LENGTH "${best}" best_len)
    if(name STREQUAL m)
      set(best "${m}")
    elseif(len GREATER best_len)
      string(FIND "${name}" "${m}_" at)
      if(at EQUAL 0)
        set(best "${m}")
      endif()
    endif()
  endforeach()
  set(${out} "${best}" PARENT_SCOPE)
endfunction()

set(violations 0)
# Reports `used` when it is not below `module` in the order.
function(check_use module used where)
  if(used STREQUAL "" OR used STREQUAL module)
    return()
  endif()
  list(FIND modules "${module}" rank)
  list(FIND modules "${used}" used_rank)
  if(used_rank GREATER rank)
    message(SEND_ERROR "${where}: module '${module}' uses '${used}', which is above it in "
                       "src/CMakeLists.txt's layering order; move the shared code down or "
                       "the caller up")
    math(EXPR n "${violations} + 1")
    set(violations ${n} PARENT_SCOPE)
  endif()
endfunction()

set(num_files 0)
foreach(module IN LISTS modules)
  file(GLOB_RECURSE files
       "${ROOT}/src/${module}/*.cc" "${ROOT}/src/${module}/*.h"
       "${ROOT}/include/rigcal/${module}/*.h")
  foreach(path IN LISTS files)
    math(EXPR num_files "${num_files} + 1")
    file(STRINGS "${path}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"rigcal/")
    file(RELATIVE_PATH rel "${ROOT}" "${path}")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[^\"]*\"rigcal/([a-z_]+)/.*$" "\\1" dir "${line}")
      owning_module("${dir}" used)
      if(used STREQUAL "")
        message(SEND_ERROR "${rel}: includes rigcal/${dir}/, which is no module of "
                           "src/CMakeLists.txt")
        math(EXPR violations "${violations} + 1")
      endif()
      check_use("${module}" "${used}" "${rel}: ${line}")
    endforeach()
  endforeach()
  set(cmake_file "${ROOT}/src/${module}/CMakeLists.txt")
  if(EXISTS "${cmake_file}")
    file(READ "${cmake_file}" text)
    # Comments may name other modules; only code counts.
    string(REGEX REPLACE "#[^\n]*" "" text "${text}")
    string(REGEX MATCHALL "rigcal_[a-z_]+" libs "${text}")
    foreach(lib IN LISTS libs)
      if(lib MATCHES "^rigcal_(add_library|set_warnings)$")
        continue()
      endif()
      string(REGEX REPLACE "^rigcal_" "" name "${lib}")
      owning_module("${name}" used)
      check_use("${module}" "${used}" "src/${module}/CMakeLists.txt: links ${lib}")
    endforeach()
  endif()
endforeach()

if(violations GREATER 0)
  message(FATAL_ERROR "layering: ${violations} violation(s) above")
endif()
string(REPLACE ";" " < " chain "${modules}")
message(STATUS "layering ok: ${num_files} files, ${num_modules} modules: ${chain}")
