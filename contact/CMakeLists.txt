# The contact stage: search -> projection -> enforcement; adds to the analysis system.
add_library(mortise_contact closest_point_projection.cpp contact_search.cpp)
target_link_libraries(mortise_contact PUBLIC mortise_analysis PRIVATE mortise_warnings)
