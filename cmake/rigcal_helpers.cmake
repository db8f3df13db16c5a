include(GNUInstallDirs)

# rigcal_add_library(NAME SRCS a.cc b.cc DEPS dep1 dep2 [PRIVATE_DEPS ...])
# Creates target rigcal_<NAME> with the project's include dir and warnings, installed
# (cmake --install) as lib/librigcal_<NAME>.a and exported as rigcal::<NAME>.
function(rigcal_add_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(rigcal_${name} STATIC ${ARG_SRCS})
  target_include_directories(rigcal_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(rigcal_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(rigcal_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS rigcal_${name} EXPORT rigcalTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  rigcal_set_warnings(rigcal_${name})
endfunction()

function(rigcal_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# Test code is glue around the libraries it tests, which keep the build type's
# flags: -O1 compiles a test file about 30% faster than -O3 (the suite's time
# is spent inside the libraries), which matters for CI's two full builds.
# Comes after CMAKE_CXX_FLAGS_<CONFIG> on the command line, so it wins.
function(rigcal_set_test_flags target)
  rigcal_set_warnings(${target})
  target_compile_options(${target} PRIVATE -O1)
endfunction()

# rigcal_add_test(MODULE NAME SRCS x_test.cc DEPS rigcal_x)
# Creates test executable <MODULE>_<NAME> registered with CTest as MODULE/NAME.
function(rigcal_add_test module name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  set(target ${module}_${name})
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} rigcal_testing GTest::gtest)
  rigcal_set_test_flags(${target})
  target_compile_definitions(${target} PRIVATE
    RIGCAL_TEST_IMAGES_DIR="${RIGCAL_TEST_IMAGES_DIR}"
    RIGCAL_SHARED_DATA_DIR="${RIGCAL_SHARED_DATA_DIR}"
    RIGCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${module}/${name} COMMAND ${target})
  set_tests_properties(${module}/${name} PROPERTIES TIMEOUT 600)
endfunction()

# -DRIGCAL_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every
# target of the project (libraries, tests, tools); UB aborts like a memory
# error, so a test that hits either fails. tools/sanitize.sh builds and runs
# the unit tests this way in build-asan/. Works with gcc and clang.
option(RIGCAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(RIGCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment under __SANITIZE_ADDRESS__
  # and switches to its own aligned malloc (offset stored before the block).
  # Ceres is Debian's uninstrumented build, which allocates with plain malloc:
  # a matrix Ceres allocates and rigcal frees (ceres::GradientChecker's probe
  # results) then reads 8 bytes before the block, a heap-buffer-overflow that
  # is not rigcal's. Keep one allocator on both sides. ASan's malloc does
  # return 16-byte-aligned blocks on x86-64, and -fsanitize=undefined checks
  # the alignment of every Eigen access, so this hides nothing.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
