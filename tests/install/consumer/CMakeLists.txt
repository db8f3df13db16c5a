# A program outside rigcal's tree that uses the installed library, as a user's project would:
# only find_package(rigcal) and rigcal::rigcal (tests/install/CMakeLists.txt builds it
# against `cmake --install`'s tree).
cmake_minimum_required(VERSION 3.25)
project(rigcal_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(rigcal 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE rigcal::rigcal)
