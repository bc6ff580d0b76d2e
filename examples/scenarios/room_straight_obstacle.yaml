# Fig. 5 (right): straight walk, 0.6 m/s, a box just right of the path at x = 1.5.
description: "straight 10 m at 0.6 m/s with a box right of the path"
map: maps/room_straight_obstacle.yaml
person:
  start: {x: -5.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  path:
    - {straight: 10.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
figure: {arrows_at: [9]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
