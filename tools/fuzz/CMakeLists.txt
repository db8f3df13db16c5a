# libFuzzer targets of rigcal's input parsers and of the image-to-observations
# path. A project of its own, built with clang by tools/fuzz/run_fuzzers.sh
# into build-fuzz/: it pulls in the main project (tests off) with every
# target compiled for coverage (-fsanitize=fuzzer-no-link) and with
# AddressSanitizer + UndefinedBehaviorSanitizer.
cmake_minimum_required(VERSION 3.25)
project(rigcal_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: CXX=clang++ CC=clang cmake ...")
endif()

add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)
set(RIGCAL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. rigcal EXCLUDE_FROM_ALL)

function(rigcal_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  rigcal_set_warnings(${name})
endfunction()

rigcal_add_fuzzer(fuzz_target_yaml rigcal_io)
rigcal_add_fuzzer(fuzz_camchain_yaml rigcal_io)
rigcal_add_fuzzer(fuzz_observations_csv rigcal_detection)
rigcal_add_fuzzer(fuzz_scene_yaml rigcal_render)
rigcal_add_fuzzer(fuzz_image_detect rigcal_detection rigcal_board ${OpenCV_LIBS})
rigcal_add_fuzzer(fuzz_calibrate rigcal_calibration rigcal_report rigcal_detection rigcal_io)
