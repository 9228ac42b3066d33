# The analysis stage: knows geometry, not contact.
add_library(mortise_analysis
  discretization.cpp
  materials.cpp
  element_kernel.cpp
)
target_link_libraries(mortise_analysis PUBLIC mortise_geometry PRIVATE mortise_warnings)
