# Shared by the fuzz and sweep checks: fails with "<where>: <value> <what>" unless the
# field (a path of keys) of the JSON object is 0.
function(expect_zero json where what)
  string(JSON v GET "${json}" ${ARGN})
  if(NOT v EQUAL 0)
    message(FATAL_ERROR "${where}: ${v} ${what}")
  endif()
endfunction()
