# polyhit-bench: Google Benchmark, polyhit against Embree in the same binary.
add_executable(polyhit-bench polyhit_bench.cpp workloads.cpp)
target_include_directories(polyhit-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polyhit-bench PRIVATE polyhit_embree polyhit_exact polyhit_io benchmark::benchmark)
target_compile_definitions(polyhit-bench PRIVATE POLYHIT_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
