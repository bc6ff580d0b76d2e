# load.sh's own verdict against a stub server (tests/load/stub_server.py): 5xx and dropped connections in the
# soak must fail the run, a healthy server must pass it. The load test itself is tests/load/load.sh (.ci/run).
find_program(FA_WRK wrk)
find_package(Python3 COMPONENTS Interpreter)
if(NOT FA_WRK OR NOT Python3_FOUND)
  message(STATUS "load.verdict_* tests skipped: wrk or python3 not found")
  return()
endif()
foreach(mode ok 5xx reset)
  add_test(NAME load.verdict_${mode} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/load_verdict_test.sh ${mode})
  set_tests_properties(load.verdict_${mode} PROPERTIES TIMEOUT 60)
endforeach()
