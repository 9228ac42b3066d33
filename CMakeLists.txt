cmake_minimum_required(VERSION 3.25)
project(mortise VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORTISE_WERROR "Treat warnings as errors (CI)" OFF)
option(MORTISE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MORTISE_BUILD_TESTS "Build the tests" ON)
option(MORTISE_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(MORTISE_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(MORTISE_NATIVE "Compile for the CPU of the building machine (-march=native: AVX2 and FMA \
for Eigen's element products, 1.7x at p = 3); OFF for a binary that runs on other machines" ON)

if(MORTISE_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native MORTISE_HAS_MARCH_NATIVE)
  if(MORTISE_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12 warns about its own AVX-512 intrinsics wherever Eigen's AVX-512 packets are inlined
    # (the self-initialized _mm512_undefined_pd, GCC bug 105593, fixed in GCC 13), which fails a
    # -Werror build on such a CPU: there, Eigen gets AVX2 and FMA, as on the other machines.
    include(CheckCXXSourceCompiles)
    set(CMAKE_REQUIRED_FLAGS -march=native)
    check_cxx_source_compiles("#ifndef __AVX512F__\n#error\n#endif\nint main() {}"
                              MORTISE_NATIVE_HAS_AVX512)
    unset(CMAKE_REQUIRED_FLAGS)
    if(MORTISE_NATIVE_HAS_AVX512 AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
       AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      add_compile_options(-mno-avx512f)
    endif()
  endif()
endif()

add_library(mortise_warnings INTERFACE)
# (-Wno-missing-field-initializers: the value types have default member initializers and are
# meant to be brace-initialized in part, e.g. {body, nodes, component, value, f})
target_compile_options(mortise_warnings INTERFACE -Wall -Wextra -Wpedantic
                       -Wno-missing-field-initializers $<$<BOOL:${MORTISE_WERROR}>:-Werror>)
if(MORTISE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MORTISE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MORTISE_FUZZ needs clang (libFuzzer): CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Layers (docs/style.md rule 1): geometry <- analysis <- contact <- cli. Each folder is one target.
add_subdirectory(geometry)
add_subdirectory(analysis)
add_subdirectory(contact)
add_subdirectory(cli)

if(MORTISE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MORTISE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MORTISE_FUZZ)
  add_subdirectory(fuzz)
endif()
