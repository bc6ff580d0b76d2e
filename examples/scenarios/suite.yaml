# The report's suite: `fa-sim report` (scripts/report.sh) runs every group's scenarios with every listed method
# (random methods over --seeds seeds) and writes examples/results/REPORT.md. Tables:
#   rewards   Table I style: sum of rewards beside the paper's value (paper: method -> text as printed)
#   distance  Table II style: distance and alpha per run
#   runs      every metric per (scenario, method)
# `seeds: N` caps the seeds of random methods in a group (default: --seeds, the paper's 20).
# A run with `pair: other.yaml` is drawn beside that one (the paper's without / with obstacle figures).
groups:
  - id: table1
    title: "Table I: MCTS-DRL vs MCTS and DRL, circle and S walks with obstacles"
    table: rewards
    paper_figure: >-
      Table I and Fig. 4 ("Performance comparison of DRL, MCTS, MCTS-DRL for two different human trajectories
      ... The MCTS-DRL method outperforms the standalone MCTS and DRL algorithms, effectively following in front of
      the human, avoiding obstacles, and producing a consistent and stable behavior"). MCTS: mean ± std over 20 trials.
    methods: [drl, mcts, mcts_drl, drl_masked, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [drl, mcts, mcts_drl]
    runs:
      - scenario: table1_circle_obstacles.yaml
        label: Circle
        paper: {drl: "-17.95", mcts: "2.87 ± 5.96", mcts_drl: "**4.53**"}
      - scenario: table1_s_obstacles.yaml
        label: S-shaped
        paper: {drl: "-21.84", mcts: "-3.83 ± 4.33", mcts_drl: "**-1.61**"}

  - id: table2
    title: "Table II: follow-ahead in obstacle-free space (straight, S, U; three to five robot starts each)"
    table: distance
    paper_figure: >-
      Table II (MCTS-DRL vs LBGP; "The proximity of the distance to 1.5 and the orientation to 0 indicates better
      performance"); Section IV-B: the person walks 0.6 m/s straight and 0.3 m/s on curves, 0.3 rad/s; the robot's
      initial position relative to the human was varied.
    text: |-
      The paper's Table II has ten MCTS-DRL cells whose walk is shown only by a thumbnail image that our copy of
      the paper does not contain, so its rows cannot be matched to ours one by one. Its MCTS-DRL cells, in reading
      order (distance m, alpha deg, mean ± std): 1.32 ± 0.11, -3.47 ± 7.8 | 1.33 ± 0.34, -28.33 ± 62.24 |
      1.16 ± 0.18, -15 ± 16.25 | 1.20 ± 0.32, -19.01 ± 49.51 | 1.12 ± 0.1, 4.7 ± 17 | 1.21 ± 0.36, -28.64 ± 55.17 |
      1.47 ± 0.32, -8.76 ± 132.04 | 1.51 ± 0.2, 12.01 ± 142.07 | 1.44 ± 0.33, 14.39 ± 119.68 |
      1.53 ± 0.34, -10.01 ± 98.97. All ten mean distances lie in [1.12, 1.53] m; the paper's claim is "the robot
      successfully maintained the human-robot relative distance within the range of [1, 2] m for all trajectories".
      Its alpha is signed (negative values), so ours is given signed too, plus |alpha| as eq. 1 uses it.

      "Formation reachable after" is the earliest time a robot leaving its start in a straight line at the
      paper's top speed (0.65 m/s) could stand 1.5 m straight in front of the person (a lower bound: no turning).
      Against the 0.6 m/s straight walker the robot gains at most 0.05 m/s, so from a start level with the person,
      behind it, or beside it and close, the formation comes late or never. The [1, 2] m check applies to the rows
      where it is reachable in the first half of the run: the others measure the approach, not the following, and
      eq. 1 rewards cutting in front too close (+0.57 a step at 0.57 m) over staying beside at 1-2 m (-0.40 at
      alpha 63 deg). Those rows are listed as "not checked", with their numbers, at the top of the report.
    methods: [mcts_drl, drl, mcts, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [mcts_drl]
    runs:
      - {scenario: free_straight_ahead.yaml, label: "Straight, start 1.5 m ahead"}
      - {scenario: free_straight_side.yaml, label: "Straight, start 0.5 m ahead 1 m left"}
      - {scenario: free_straight_right.yaml, label: "Straight, start 2 m ahead 1 m right"}
      - {scenario: free_s_ahead.yaml, label: "S, start 1.5 m ahead"}
      - {scenario: free_s_side.yaml, label: "S, start 0.5 m ahead 1 m left"}
      - {scenario: free_s_right.yaml, label: "S, start 1 m ahead 1 m right"}
      - {scenario: free_u_ahead.yaml, label: "U, start 1.5 m ahead"}
      - {scenario: free_u_side.yaml, label: "U, start 0.5 m ahead 1 m left"}
      - {scenario: free_u_right.yaml, label: "U, start 1 m ahead 1 m right"}
      - {scenario: free_straight_right_close.yaml, label: "Straight, start 1 m ahead 1 m right"}
      - {scenario: free_straight_behind.yaml, label: "Straight, start 1 m behind 0.5 m right"}

  - id: obstacles
    title: "Figs. 5-7: straight, U and S walks without and with an obstacle (walled 14 m room)"
    table: runs
    paper_figure: >-
      Figs. 5-7: "in the presence of an obstacle ... the robot turned left to avoid occlusion" (straight); "the
      robot altered its path at a time of 12 s to avoid occlusion rather than rotating around the obstacle" (U);
      "the robot changed its path at 17 s to avoid occlusion" (S). Green arrows: robot and person orientation at
      those times. Left panel without, right panel with the obstacle.
    methods: [mcts_drl, drl, mcts, drl_masked, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [mcts_drl]
    runs:
      - {scenario: room_straight.yaml, label: "Straight, no obstacle"}
      - {scenario: room_straight_obstacle.yaml, label: "Straight, box right of the path", pair: room_straight.yaml}
      - {scenario: room_u.yaml, label: "U, no obstacle"}
      - {scenario: room_u_obstacle.yaml, label: "U, box inside the U", pair: room_u.yaml}
      - {scenario: room_s.yaml, label: "S, no obstacle"}
      - {scenario: room_s_obstacle.yaml, label: "S, box outside the second bend", pair: room_s.yaml}

  - id: corridor
    title: "Fig. 8: the L-shaped corridor"
    table: runs
    paper_figure: >-
      Fig. 8: "the human walked towards the corner of the corridor, while the robot, to avoid colliding with
      obstacles, turned right and remained beside the human ... Subsequently, the robot continued to navigate
      ahead of the human successfully."
    methods: [mcts_drl, drl, mcts, drl_masked, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [drl, mcts_drl]
    runs:
      - {scenario: l_corridor.yaml, label: "L corridor, 2.4 m wide"}

  - id: realmaps
    title: "Beyond the paper: walks on real maps"
    table: runs
    text: >-
      Not in the paper: real building maps from examples/maps (Willow Garage corridors and a T-junction, the AWS
      small house through its rooms, a replayed pedestrian in the AWS warehouse aisle).
    methods: [mcts_drl, drl, mcts, drl_masked, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [mcts_drl]
    runs:
      - {scenario: willow_corridor.yaml, label: "Willow Garage corridor + right turn at a T-junction"}
      - {scenario: house_rooms.yaml, label: "AWS small house, room to room"}
      - {scenario: warehouse_track_hotel_106.yaml, label: "AWS warehouse aisle, replayed hotel #106"}

  - id: tracks
    title: "Beyond the paper: real pedestrian tracks (ETH/UCY) in free space"
    table: runs
    text: >-
      Real walkers replayed rigidly (rotated and translated) into free space. They are not paper shapes: speed
      varies, people stop and drift. Robot speed is bounded to [0.5, 0.65] m/s as in the paper, so a walker faster
      than that cannot be led.
    methods: [mcts_drl, drl, mcts, mcts_drl_ctrv, mcts_drl_oracle]
    figure_methods: [mcts_drl]
    runs:
      - {scenario: track_students001_81.yaml, label: "students001 #81 (0.48 m/s)"}
      - {scenario: track_students001_29.yaml, label: "students001 #29 (0.22 m/s, stops)"}
      - {scenario: track_hotel_106.yaml, label: "hotel #106 (0.56 m/s)"}
