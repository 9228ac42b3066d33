find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)
set(MORTISE_TEST_LIBS mortise_geometry_io ${VTK_LIBRARIES})
mortise_test(test_cli test_cli.cpp)
add_dependencies(test_cli mortise)
target_compile_definitions(test_cli PRIVATE MORTISE_VERSION="${PROJECT_VERSION}")
# The sample regressions run whole contact analyses: once, in the normal build (the sanitizer
# build runs the unit tests of the same code).
set(MORTISE_TEST_LIBS mortise_run)
mortise_test(test_failing_runs test_failing_runs.cpp)
if(NOT MORTISE_SANITIZE)
  set(MORTISE_TEST_LABEL sample)
  mortise_test(test_samples test_samples.cpp)
  mortise_test(test_units test_units.cpp)
endif()
