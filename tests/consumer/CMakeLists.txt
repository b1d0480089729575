# An outside project that finds the installed polyhit package and links polyhit::kernels.
cmake_minimum_required(VERSION 3.25)
project(polyhit_consumer LANGUAGES CXX)
find_package(polyhit 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
# main.cpp runs a kernel body itself: kernel_bodies brings xsimd and -ffp-contract=off,
# and -mfma puts FMA in the compiler's reach, so without that rule the bits would differ
target_link_libraries(consumer PRIVATE polyhit::kernel_bodies)
target_compile_options(consumer PRIVATE -mfma)
# the installed polyhit/version.hpp must say the version the package config says
target_compile_definitions(consumer PRIVATE POLYHIT_PACKAGE_VERSION="${polyhit_VERSION}")
