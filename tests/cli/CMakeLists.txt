find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
set(MORTISE_TEST_LIBS mortise_geometry_io ${VTK_LIBRARIES})
mortise_test(test_cli test_cli.cpp)
add_dependencies(test_cli mortise)
