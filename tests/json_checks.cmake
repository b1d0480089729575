# Shared by the fuzz and sweep checks.

# Fails with "<where>: <value> <what>" unless the field (a path of keys) of the JSON
# object is 0.
function(expect_zero json where what)
  string(JSON v GET "${json}" ${ARGN})
  if(NOT v EQUAL 0)
    message(FATAL_ERROR "${where}: ${v} ${what}")
  endif()
endfunction()

# Runs polyhit (${CLI}) with these arguments, failing with its output unless it exits 0,
# and reads the JSON it wrote to ${JSON} (removed first, so a stale file cannot pass)
# into `out_var`.
function(run_cli_json out_var)
  file(REMOVE ${JSON})
  execute_process(COMMAND ${CLI} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " args)
    message(FATAL_ERROR "polyhit ${args} exited ${rc}:\n${out}\n${err}")
  endif()
  file(READ ${JSON} j)
  set(${out_var} "${j}" PARENT_SCOPE)
endfunction()
