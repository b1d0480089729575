# The GoogleTest suite. Each test file is its own executable, so that ctest runs them
# in parallel and a failure names the file.

function(polyhit_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE polyhit::kernels GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

polyhit_test(triangle_cases_test)
polyhit_test(polygon_cases_test)
# the identity test runs once per ISA, so that ctest spreads it over the cores
add_executable(isa_identity_test isa_identity_test.cpp)
target_include_directories(isa_identity_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isa_identity_test PRIVATE polyhit::kernels polyhit_scenes GTest::gtest GTest::gtest_main)
foreach(isa scalar sse4_2 avx2 avx512)
  add_test(NAME isa_identity_${isa} COMMAND isa_identity_test --gtest_filter=*/${isa})
endforeach()
polyhit_test(agreement_test)
target_link_libraries(agreement_test PRIVATE polyhit_scenes)
polyhit_test(watertight_test)
target_link_libraries(watertight_test PRIVATE polyhit_scenes)
polyhit_test(fill_rule_test)
polyhit_test(soup_errors_test)
polyhit_test(weights_test)
polyhit_test(threads_test)
target_link_libraries(threads_test PRIVATE polyhit_scenes)
