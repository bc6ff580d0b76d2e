# Fig. 7 (left): S walk, 0.3 m/s, two opposite 180 deg bends (0.3 rad/s, radius 1 m); empty room.
description: "S walk at 0.3 m/s in the empty room"
map: maps/room_empty.yaml
person:
  start: {x: -3.0, y: 0.0, theta_deg: 0}
  speed: 0.3
  turn_rate: 0.3
  path:
    - {straight: 1.5}
    - {turn_deg: 180}
    - {turn_deg: -180}
    - {straight: 1.5}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
figure: {arrows_at: [17]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
