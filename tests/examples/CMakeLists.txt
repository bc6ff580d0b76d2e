# fa-sim's library: the simulator itself (eq. 1 scoring, unicycle limits, scenario errors, closed loop), and
# its --server mode against the real fa-server.
fa_test_folder(sim_tests . followahead_sim)
# The bridge model of the simulator against the real fa-bridge's defaults (SimBridge).
if(TARGET sim_tests AND TARGET followahead_bridge)
  target_link_libraries(sim_tests PRIVATE followahead_bridge)
endif()
if(TARGET sim_tests AND TARGET fa-server)
  target_compile_definitions(sim_tests PRIVATE FA_SERVER_BIN="$<TARGET_FILE:fa-server>")
  add_dependencies(sim_tests fa-server)
endif()

# The paper's claims and the closed-loop suite's gated checks (examples/results/REPORT.md) as a regression
# test: the whole report, about a minute on 2 cores. Its pedestrian tracks are in examples/data: without them it
# fails.
if(TARGET fa-sim)
  if(NOT FA_SANITIZE)
    add_test(NAME SimReport.ThePapersClaimsHold
             COMMAND fa-sim report --check --out "${CMAKE_CURRENT_BINARY_DIR}/report")
    set_tests_properties(SimReport.ThePapersClaimsHold PROPERTIES TIMEOUT 600)
  else()
    # Sanitized code runs 3-5x slower, and the closed-loop suite (17 methods x 33 walks x 3 seeds) was most of
    # the sanitizer stage. Its figures are the normal build's to check; here the paper's part is checked and
    # every walk runs once under the baseline, the paper's methods and lead's kinds of leaf and prediction:
    # the same code paths for the sanitizers to watch.
    add_test(NAME SimReport.ThePapersClaimsHold
             COMMAND fa-sim report --check --no-closed-loop --out "${CMAKE_CURRENT_BINARY_DIR}/report")
    set_tests_properties(SimReport.ThePapersClaimsHold PROPERTIES TIMEOUT 900)
    add_test(NAME SimReport.EveryWalkOnceUnderTheSanitizers
             COMMAND fa-sim closed-loop --seeds 1 --methods mcts_drl mcts drl drl_masked lead lead_rollout
                     lead_linear lead_oracle)
    set_tests_properties(SimReport.EveryWalkOnceUnderTheSanitizers PROPERTIES TIMEOUT 900)
  endif()
  # A mistyped --only used to run nothing and print every check as passed.
  add_test(NAME SimCli.AnOnlyThatPicksNoWalkIsAnError COMMAND fa-sim closed-loop --only no_such_walk --seeds 1)
  set_tests_properties(SimCli.AnOnlyThatPicksNoWalkIsAnError
                       PROPERTIES PASS_REGULAR_EXPRESSION "--only no_such_walk: no such walk in" TIMEOUT 60)
endif()
