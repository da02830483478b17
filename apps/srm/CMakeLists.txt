# The `srm` command-line program.
add_executable(srm_cli main.cpp)
set_target_properties(srm_cli PROPERTIES OUTPUT_NAME srm RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(srm_cli PRIVATE srm_evaluation CLI11::CLI11)
srm_set_warnings(srm_cli)
install(TARGETS srm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
