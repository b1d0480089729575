cmake_minimum_required(VERSION 3.25)
project(polyhit VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "SIMD ray-packet intersection kernels for triangles and polygons")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POLYHIT_BUILD_TOOLS "Build the reference adapters, the polyhit CLI and the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(POLYHIT_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(POLYHIT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POLYHIT_LIBFUZZER "Build the libFuzzer target (needs clang)" OFF)

if(POLYHIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endif()

include(cmake/Dependencies.cmake)
add_subdirectory(kernels)

if(POLYHIT_BUILD_TOOLS OR POLYHIT_BUILD_TESTS)
  add_subdirectory(reference)
endif()
if(POLYHIT_BUILD_TOOLS)
  add_subdirectory(bench)
endif()

if(POLYHIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PROJECT_IS_TOP_LEVEL)
  include(cmake/Install.cmake)
endif()
