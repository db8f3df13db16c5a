# rigcal executable: subcommand dispatcher only.
add_executable(rigcal rigcal.cc)
target_link_libraries(rigcal PRIVATE rigcal_cli)
rigcal_set_warnings(rigcal)
# Put the binary at build/rigcal, where README's commands expect it.
set_target_properties(rigcal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS rigcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_subdirectory(bench)
