find_package(CLI11 REQUIRED)
# The run of a scene as a library call (run_scene), which the analyze command wraps and the
# sample tests call in-process; CLI11 only in the executable's command files.
add_library(mortise_run run_scene.cpp run_log.cpp version.cpp)
target_compile_definitions(mortise_run PRIVATE MORTISE_VERSION="${PROJECT_VERSION}")
# GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 (GCC bug 105329).
target_compile_options(mortise_run PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
target_link_libraries(mortise_run PUBLIC mortise_analysis_io mortise_contact_io mortise_geometry_io
                      mortise_geometry_gmsh PRIVATE mortise_warnings)
add_executable(mortise main.cpp geometry_commands.cpp exchange_commands.cpp analysis_command.cpp)
target_link_libraries(mortise PRIVATE mortise_run CLI11::CLI11 mortise_warnings)
