set(MORTISE_TEST_LIBS mortise_geometry_io)
mortise_test(test_geometry_files test_geometry_files.cpp)

find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
set(MORTISE_TEST_LIBS mortise_geometry_io ${VTK_LIBRARIES})
mortise_test(test_vtk_bezier test_vtk_bezier.cpp)
mortise_test(test_vtk_lagrange test_vtk_lagrange.cpp)

find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
set(MORTISE_TEST_LIBS mortise_geometry_gmsh ${GMSH_LIBRARY})
mortise_test(test_gmsh_mesh test_gmsh_mesh.cpp)
mortise_test(test_gmsh_cad test_gmsh_cad.cpp)
mortise_test(test_isolated_reader test_isolated_reader.cpp)
