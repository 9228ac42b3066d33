# Scene and result files of the contact stage: the JSON and VTK adapters.
add_library(mortise_contact_io contact_scene.cpp contact_results.cpp)
target_link_libraries(mortise_contact_io
  PUBLIC mortise_contact mortise_analysis_io
  PRIVATE mortise_geometry_io mortise_warnings)
