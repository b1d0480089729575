# The GoogleTest suite. Each test file is its own executable, so that ctest runs them
# in parallel and a failure names the file.

function(polyhit_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE polyhit::kernels GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

polyhit_test(triangle_cases_test)
