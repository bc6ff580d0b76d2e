# fa-sim's library: the simulator itself (eq. 1 scoring, unicycle limits, scenario errors, closed loop), and
# its --server mode against the real fa-server.
fa_test_folder(sim_tests . followahead_sim)
if(TARGET sim_tests AND TARGET fa-server)
  target_compile_definitions(sim_tests PRIVATE FA_SERVER_BIN="$<TARGET_FILE:fa-server>")
  add_dependencies(sim_tests fa-server)
endif()

# The paper's claims (examples/results/REPORT.md's "what it must show") as a regression test: the whole suite,
# 20 seeds, about 10 s on 2 cores. Its pedestrian tracks are in examples/data: without them it fails.
if(TARGET fa-sim)
  add_test(NAME SimReport.ThePapersClaimsHold
           COMMAND fa-sim report --check --out "${CMAKE_CURRENT_BINARY_DIR}/report")
  set_tests_properties(SimReport.ThePapersClaimsHold PROPERTIES TIMEOUT 600)
  # A mistyped --only used to run nothing and print every check as passed.
  add_test(NAME SimCli.AnOnlyThatPicksNoWalkIsAnError COMMAND fa-sim closed-loop --only no_such_walk --seeds 1)
  set_tests_properties(SimCli.AnOnlyThatPicksNoWalkIsAnError
                       PROPERTIES PASS_REGULAR_EXPRESSION "--only no_such_walk: no such walk in" TIMEOUT 60)
endif()
