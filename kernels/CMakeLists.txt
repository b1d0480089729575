# polyhit::kernels: the static library.

add_library(polyhit_kernels STATIC)

# One translation unit per (ISA, kind), each compiled with that ISA's flags only. They are
# the build's longest compiles (minutes each; polygons the longest, wide ISAs the longer),
# so they come first, longest first: make -j then overlaps the short ones with them.
include(${PROJECT_SOURCE_DIR}/cmake/Isas.cmake)
message(STATUS "polyhit kernels for: ${POLYHIT_KERNEL_ISAS}")
set(longest_first ${POLYHIT_KERNEL_ISAS})
list(REVERSE longest_first)
foreach(KIND polygons triangles)
  foreach(isa IN LISTS longest_first)
    set(ARCH "${POLYHIT_ARCH_${isa}}")
    set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/kernels_${isa}_${KIND}.cpp)
    configure_file(src/instantiate.cpp.in ${out} @ONLY)
    target_sources(polyhit_kernels PRIVATE ${out})
    set_source_files_properties(${out} PROPERTIES COMPILE_OPTIONS "${POLYHIT_FLAGS_${isa}}")
  endforeach()
endforeach()
foreach(isa IN LISTS POLYHIT_KERNEL_ISAS)
  string(TOUPPER ${isa} ISA)
  target_compile_definitions(polyhit_kernels PRIVATE POLYHIT_KERNELS_${ISA}=1)
endforeach()

target_sources(polyhit_kernels PRIVATE
  src/all_hits.cpp
  src/closed_mesh.cpp
  src/convexity.cpp
  src/dispatch.cpp
  src/embree_bvh.cpp
  src/exact_side.cpp
  src/exact_arith.cpp
  src/exact_polygon.cpp
  src/exact_triangle.cpp
  src/faces.cpp
  src/inside.cpp
  src/isa.cpp
  src/polygon_soup.cpp
  src/prepared.cpp
  src/query.cpp
  src/ray_structs.cpp
  src/scene_blocks.cpp
  src/tests.cpp
  src/triangle_soup.cpp
  src/triangulate.cpp
  src/weights.cpp
  src/winding_grid.cpp)
add_library(polyhit::kernels ALIAS polyhit_kernels)
set_target_properties(polyhit_kernels PROPERTIES OUTPUT_NAME polyhit EXPORT_NAME kernels)
target_compile_features(polyhit_kernels PUBLIC cxx_std_20)
# polyhit/version.hpp comes from project(VERSION)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/polyhit/version.hpp @ONLY)
target_include_directories(polyhit_kernels
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Embree builds and traverses the BVH of Model::embree; it stays private (no Embree type
# in a public header), so consumers link it but never include it.
# GMP decides the rare exact signs the double filter of point-in-mesh cannot (exact_side.cpp).
target_link_libraries(polyhit_kernels PRIVATE $<BUILD_INTERFACE:xsimd> embree gmpxx gmp PUBLIC Threads::Threads)
# Bit-identical results on every ISA: no contraction of a*b+c into an FMA anywhere.
target_compile_options(polyhit_kernels PRIVATE -ffp-contract=off -Wall -Wextra)
# The drivers' mask logic is written once for SIMD masks and for the scalar build's bool,
# where `&` and `|` are meant (both sides evaluated, no branch); clang (14 and later) would
# flag each such line of the scalar instantiation.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(polyhit_kernels PRIVATE -Wno-bitwise-instead-of-logical)
endif()

# polyhit::kernel_bodies: for code that includes the kernel-body headers itself
# (polyhit/triangle/*.hpp, polygon/*.hpp, simd/*.hpp): xsimd, and the same rule of no
# contraction, without which a compiler with FMA in reach (clang by default, GCC's GNU
# dialects with -mfma) fuses a*b+c and the bits differ from the library's.
add_library(polyhit_kernel_bodies INTERFACE)
add_library(polyhit::kernel_bodies ALIAS polyhit_kernel_bodies)
set_target_properties(polyhit_kernel_bodies PROPERTIES EXPORT_NAME kernel_bodies)
target_link_libraries(polyhit_kernel_bodies INTERFACE polyhit_kernels xsimd)
target_compile_options(polyhit_kernel_bodies INTERFACE -ffp-contract=off)
