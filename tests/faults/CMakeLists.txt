# Fault tests (issue 9) against the real fa-server binary on loopback: Python standard library, one ctest
# test per case so each failure is named. Needs python3 (scripts/install-deps.sh installs it).
if(NOT TARGET fa-server)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(fa_fault_cases slow_client_trickle trickle_flood_bounded stalled_headers_dropped cached_map_deleted cached_map_corrupted
    missing_weights corrupt_weights sigterm_under_load interrupted_put_keeps_old_map hostile_bodies
    hostile_map_uploads sigkill_during_uploads put_is_durable_before_the_answer)
foreach(case ${fa_fault_cases})
  add_test(NAME faults.${case}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py FaultTests.test_${case})
  set_tests_properties(faults.${case} PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "FA_SERVER=$<TARGET_FILE:fa-server>;FA_SOURCE_DIR=${FA_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
