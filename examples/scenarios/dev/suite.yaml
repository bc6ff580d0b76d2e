# The closed-loop suite's development set: what planner settings were tuned on, so that the suite itself
# (../real/suite.yaml) measures them on walks they were not tuned on. fa-sim closed-loop examples/scenarios/dev/suite.yaml
# The paper's synthetic rooms and corridors (their walks with the real robot's settings below) and ETH/UCY tracks
# the suite does not use: zara03 (no suite track comes from it) and the next-longest tracks of the other scenes
# under the suite's rule.
seeds: 3
# As the suite's: the navigation stack's costmap sees the person (since stop 23).
nav_sees_person: true
baseline: ahead
default: lead
methods: [ahead, lead]
override: {robot_radius: 0.25, plan_margin: 0.15, drive: nav_stack, real_tracker: true}
families:
  - id: maps
    title: "Development: the paper's synthetic rooms and corridors"
    scenarios: [../room_straight_obstacle.yaml, ../room_u_obstacle.yaml, ../room_s_obstacle.yaml, ../room_u.yaml,
                ../room_s.yaml, ../l_corridor.yaml, ../table1_circle_obstacles.yaml, ../table1_s_obstacles.yaml]
  - id: tracks
    title: "Development: ETH/UCY tracks outside the suite"
    scenarios: [track_zara01_34.yaml, track_zara02_77.yaml, track_zara02_131.yaml, track_zara03_114.yaml,
                track_zara03_115.yaml, track_zara03_57.yaml, track_students001_314.yaml, track_students001_207.yaml,
                track_students003_362.yaml, track_students003_363.yaml]
