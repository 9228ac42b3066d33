# The numerical core: Eigen only.
add_library(mortise_geometry
  knot_vector.cpp
  bspline_basis.cpp
  nurbs_patch.cpp
  refinement.cpp
  bezier_extraction.cpp
  quadrature.cpp
  multipatch.cpp
  c1_pieces.cpp
  constructors.cpp
  lagrange_mesh.cpp
  refinement_options.cpp
)
target_include_directories(mortise_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mortise_geometry PUBLIC Eigen3::Eigen PRIVATE mortise_warnings)
add_subdirectory(io)
