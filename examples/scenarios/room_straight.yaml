# Fig. 5 (left): straight walk, 0.6 m/s, no obstacle near the path (walled 14 m room).
description: "straight 10 m at 0.6 m/s in the empty room"
map: maps/room_empty.yaml
person:
  start: {x: -5.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  path:
    - {straight: 10.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
