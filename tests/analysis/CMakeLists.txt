set(MORTISE_TEST_LIBS mortise_analysis)
mortise_test(test_materials test_materials.cpp)
