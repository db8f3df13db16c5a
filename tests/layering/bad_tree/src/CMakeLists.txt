add_subdirectory(low)
add_subdirectory(high)
