# polyhit-bench: Google Benchmark, polyhit against Embree in the same binary.
add_executable(polyhit-bench polyhit_bench.cpp workloads.cpp roofline.cpp)
# the roofline loops are AVX-512 by construction (registered only where the CPU has it)
set_source_files_properties(roofline.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mfma;-ffp-contract=fast")
target_include_directories(polyhit-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit-bench PRIVATE polyhit_embree polyhit_exact polyhit_io benchmark::benchmark)
target_compile_definitions(polyhit-bench PRIVATE POLYHIT_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
