# Fig. 6 (left): U walk, 0.3 m/s: 3 m, 180 deg left at 0.3 rad/s (radius 1 m), 3 m; empty room.
description: "U walk at 0.3 m/s in the empty room"
map: maps/room_empty.yaml
person:
  start: {x: -2.0, y: -1.0, theta_deg: 0}
  speed: 0.3
  turn_rate: 0.3
  path:
    - {straight: 3.0}
    - {turn_deg: 180}
    - {straight: 3.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
figure: {arrows_at: [12]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
