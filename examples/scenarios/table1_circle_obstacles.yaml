# Table I / Fig. 4 (left): the person walks a 1 m circle (0.3 m/s, 0.3 rad/s) with two boxes just outside it.
description: "circle walk, 0.3 m/s at 0.3 rad/s (radius 1 m), two boxes outside the circle"
map: maps/room_circle_obstacles.yaml
person:
  start: {x: -1.0, y: -1.0, theta_deg: 0}
  speed: 0.3
  turn_rate: 0.3
  path:
    - {straight: 1.0}
    - {turn_deg: 360}
    - {straight: 1.5}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5, left: 0.0}
figure: {arrows_at: [8, 16]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
