set(MORTISE_TEST_LIBS mortise_analysis)
mortise_test(test_materials test_materials.cpp)
mortise_test(test_static_solver test_static_solver.cpp)
add_subdirectory(io)
