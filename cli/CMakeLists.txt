add_executable(mortise main.cpp)
target_link_libraries(mortise PRIVATE mortise_geometry mortise_warnings)
