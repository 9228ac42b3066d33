# libFuzzer targets (clang's -fsanitize=fuzzer), in a build configured with MORTISE_FUZZ=ON and
# clang (scripts/fuzz.sh): every library of the build is instrumented (fuzzer-no-link, ASan,
# UBSan); each target links libFuzzer's main.
function(mortise_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE MORTISE_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
  target_link_libraries(${name} PRIVATE ${ARGN} mortise_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${name})
endfunction()

add_custom_target(fuzz_targets)
mortise_fuzz_target(fuzz_geometry_json mortise_geometry_io)
mortise_fuzz_target(fuzz_gismo_xml mortise_geometry_io)
mortise_fuzz_target(fuzz_scene mortise_analysis_io mortise_contact_io)
mortise_fuzz_target(fuzz_msh mortise_geometry_gmsh)
mortise_fuzz_target(fuzz_overrides mortise_analysis_io mortise_contact_io)
