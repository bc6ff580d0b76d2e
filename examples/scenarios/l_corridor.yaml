# Fig. 8: the L-shaped corridor (2.4 m wide): the person walks east, turns right (90 deg, radius 1 m) and walks south.
description: "L-shaped corridor 2.4 m wide, 0.6 m/s, right turn of radius 1 m at 0.6 rad/s"
map: maps/l_corridor.yaml
person:
  start: {x: -6.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  turn_rate: 0.6
  path:
    - {straight: 5.0}
    - {turn_deg: -90}
    - {straight: 5.5}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
figure: {arrows_at: [8.5]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
