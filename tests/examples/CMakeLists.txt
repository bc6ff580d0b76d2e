# fa-sim's library: the simulator itself (eq. 1 scoring, unicycle limits, scenario errors, closed loop).
fa_test_folder(sim_tests . followahead_sim)
