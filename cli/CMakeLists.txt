find_package(CLI11 REQUIRED)
add_executable(mortise main.cpp geometry_commands.cpp exchange_commands.cpp analysis_command.cpp run_log.cpp version.cpp)
target_compile_definitions(mortise PRIVATE MORTISE_VERSION="${PROJECT_VERSION}")
target_link_libraries(mortise PRIVATE mortise_analysis_io mortise_contact_io mortise_geometry_io mortise_geometry_gmsh CLI11::CLI11 mortise_warnings)
