# The closed-loop suite of issue #14: the service as a robot would use it, on real maps and real pedestrian tracks.
# fa-sim closed-loop runs it (and fa-sim report puts it in examples/results/REPORT.md). Every walk is simulated with
# the defaults of fa-sim: the tracker reports the person at 10 Hz with 0.05 m of Gaussian noise, drops 10 % of the
# reports, sees nothing through walls or beyond 8 m and gives no heading; the bridge plans every 0.5 s with the last
# 3 s of reports, holds after 1.5 s without one and hands a goal over only when it moved 0.15 m or turned 11.5 deg; the
# navigation stack plans over the map inflated by the footprint + 0.15 m and over the person (nav_sees_person,
# below) and follows with regulated pure pursuit (v <= 0.65 m/s, |omega| <= 2 rad/s, 1 m/s^2). Scores use the true
# poses.
#
# The checks below were written before any result of the suite was seen; they are issue #14's "what to deliver 4".
# `gate` names the ones that fail CI (fa-sim report --check): those the default met when it was chosen, kept as a
# regression guard. The others are printed as "FAIL (open)" while they fail: issue #14 stays open on them.
#
# Methods: the baseline; the paper's three and our variants of them; `lead` (the service's default) and its
# ablations (what the search tries and values: `lead_eq1` is the default until stop 19, goals driven to once,
# eq. 1 itself at the predicted pose and paths over the map alone; `lead_blind` is the default until stop 23, its
# paths over the map alone, through the person's body (the default's go round it: person_radius 0.25);
# `lead_occlusion_penalty` values a step out of sight one below the floor (occlusion_penalty 1; the default's is
# at the floor, as much as a step behind the person in sight: a candidate, not the default);
# `lead_wall_margin` is the default until stop 26, its paths inside the safety margin round the person priced as
# next to a wall (person_margin_cost 4; the default's is 20, as a costmap's inflation round a person);
# since stop 33 the default predicts a walker whose heading the noise leaves more than 0.8 rad uncertain as standing
# (heading_hold 0.8) and, where the space round the person is open, values the tail by the time to reach the
# formation point (formation_tail): `lead_no_heading_hold` and `lead_no_formation` are without one of them,
# `lead_stop32` (the default until stop 32) without both; since stop 35 the leaf value counts 0.35 of itself where
# an obstacle is within 2.5 m of the person at the horizon (leaf_near_obstacles): `lead_stop34` (the default until
# stop 34) counts it in full everywhere, as `lead_stop32` does;
# `lead_no_pace` without the candidates that keep pace with the formation, `lead_point` without the person's spread,
# `lead_clipped` at eq. 1's floor of -1, `lead_no_follow` without the candidates that follow behind the person where the
# map can block (the default until stop 30);
# the leaf value: net / zero / rollouts; the predictor: the paper's line fit; the map-aware ways; the bridge's
# seeking of a lost person, which every lead row has as fa-bridge does by default, and `lead_hold` not;
# `lead_reacquire` adds fa-bridge's re-acquisition, --reacquire-near 0.3: a goal beside the robot while the person
# is unseen becomes where they were last seen, a candidate of stop 27);
# every lead row is sent the other people the tracker sees with each plan, with their velocities, as fa-bridge
# does by default since stop 29 (--people-max-age 0.5): `lead_no_people` is sent no one (the default until stop
# 28) and `lead_people_still` no velocities; the three differ only on the crowd family;
# `lead_oracle`, a diagnostic (lead given the person's true future), to show what the prediction costs;
# `dp_oracle`, another (no planner: the grid optimum over the person's true next 8 s, its pose 1.5 s ahead handed to
# the navigation stack; it does not look for sight lines), to show what perfect foresight buys through a nav stack;
# `dp_predicted`, the same optimum over the service's own prediction of those 8 s instead of the truth (since stop
# 24), to show whether the foresight or the optimum's search is what helps.
seeds: 3
# The navigation stack's costmap sees the person, as a laser's obstacle layer marks them on a real robot: it plans
# round them, replans every second while it sees them and stops short of them (since stop 23; until then it planned
# over the map alone and let every method drive through the person's body). `fa-sim closed-loop --nav-blind` is the
# old stack, a what-if.
nav_sees_person: true
baseline: ahead
default: lead
methods: [ahead, mcts_drl, mcts, drl, drl_masked, mcts_drl_ctrv, lead, lead_eq1, lead_blind, lead_occlusion_penalty,
          lead_wall_margin, lead_no_pace, lead_point, lead_clipped, lead_no_follow, lead_no_formation, lead_no_heading_hold,
          lead_stop32, lead_stop34, lead_zero, lead_rollout, lead_linear,
          lead_no_map_prediction, lead_hold, lead_reacquire, lead_no_people, lead_people_still, lead_oracle, dp_oracle, dp_predicted]
checks:
  min_share_in_band: 0.85      # the default's time at 1-2 m, pooled over the suite
  max_alpha_mean_deg: 20.0     # the default's mean |alpha|, pooled over the suite
  maps_reward_factor: 1.25     # maps: reward/step >= 1.25 x the best of these
  compare_on_maps: [ahead, mcts, drl, drl_masked]
  maps_family: maps
  tracks_family: tracks
  # `bound` (added with the bound, before its first run): no run of any method is at 1-2 m for more steps than
  # its walk's offline optimum allows (2 steps of slack for the optimum's grid); a run above it means a wrong
  # bound, not a good planner.
  gate: [contacts, no_goal, tracks_reward, maps_reward, bound]
# The tracks: from each of the seven ETH/UCY scenes of examples/data/trajectories, the two longest tracks that last
# at least 20 s, walk 0.30-0.65 m/s on average and never faster than 1.5 m/s between two samples (the robot's top
# speed is 0.65 m/s), each cut to its first 60 s. SimSuite.TheTracksAreTheRulesPick checks this list against the rule.
track_pick: [eth 171, hotel 107, hotel 106, zara01 76, zara01 9, zara02 76, zara02 130, students001 209,
             students001 165, students003 232, students003 233, uni_examples 25]
families:
  - id: maps
    title: "Real maps: 21 walks planned through the five bundled maps (doors, aisles, corridors, corners, rooms)"
    scenarios: [willow_corridor_t.yaml, willow_long_corridor.yaml, willow_lounge.yaml, willow_top_corridor.yaml,
                willow_into_lab.yaml, house_west_to_east.yaml, house_north_wing.yaml, house_kitchen_loop.yaml,
                house_dining.yaml, house_west_room.yaml, bookstore_aisle_turns.yaml, bookstore_shelf_loop.yaml,
                bookstore_south_shelves.yaml, bookstore_north_to_east.yaml, bookstore_browse.yaml,
                warehouse_rack_aisle.yaml, warehouse_west_walkway.yaml, warehouse_box_loop.yaml,
                warehouse_hotel_106.yaml, tb3_ring.yaml, tb3_between_pillars.yaml]
  - id: tracks
    title: "Real pedestrian tracks: 12 ETH/UCY walkers replayed in free space"
    scenarios: [track_eth_171.yaml, track_hotel_106.yaml, track_hotel_107.yaml, track_students001_165.yaml, track_students001_209.yaml, track_students003_232.yaml, track_students003_233.yaml, track_uni_examples_25.yaml, track_zara01_76.yaml, track_zara01_9.yaml, track_zara02_130.yaml, track_zara02_76.yaml]
  # Since stop 28: the same 12 walkers among everyone else of their scene (every other track of the CSV in the same
  # window, moved with the walker). The others hide the person from the robot and its tracker, the navigation stack
  # stops short of them, the tracker reports them to the bridge (in range and sight, noisy, 10 % dropped), and they
  # walk on as recorded: they do not make way for the robot. Outside the whole suite and its checks, which were
  # decided on the two families above.
  - id: crowd
    title: "Real pedestrian tracks among other people: the 12 walkers with everyone else of their scene"
    in_suite: false
    scenarios: [track_eth_171_crowd.yaml, track_hotel_106_crowd.yaml, track_hotel_107_crowd.yaml, track_students001_165_crowd.yaml, track_students001_209_crowd.yaml, track_students003_232_crowd.yaml, track_students003_233_crowd.yaml, track_uni_examples_25_crowd.yaml, track_zara01_76_crowd.yaml, track_zara01_9_crowd.yaml, track_zara02_130_crowd.yaml, track_zara02_76_crowd.yaml]
