set(MORTISE_TEST_LIBS mortise_geometry_io)
mortise_test(test_cli test_cli.cpp)
add_dependencies(test_cli mortise)
