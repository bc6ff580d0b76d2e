# The closed-loop soak (tests/soak/closed_loop_soak.sh, 100 seeds by default) once, on one seed nobody tuned on:
# its verdict and its parsing of fa-sim's CSV stay tested in CI. The long run is the script's own.
if(TARGET fa-sim)
  add_test(NAME soak.closed_loop_one_seed
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_soak.sh --seeds 1 --first-seed 1000 --jobs 2)
  set_tests_properties(soak.closed_loop_one_seed PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "FA_SIM=$<TARGET_FILE:fa-sim>;SOAK_OUT=${CMAKE_CURRENT_BINARY_DIR}/soak-report"
                       PASS_REGULAR_EXPRESSION "closed_loop_soak: PASS")
endif()
# The verdict itself on a CSV with a contact (tb3_ring, seed 160, before stop 31's fix of the stack model).
add_test(NAME soak.closed_loop_verdict_fails_on_a_contact
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_soak.sh --judge ${CMAKE_CURRENT_SOURCE_DIR}/contact_fixture.csv)
set_tests_properties(soak.closed_loop_verdict_fails_on_a_contact PROPERTIES TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "FAIL: lead had 2 contact\\(s\\)")
