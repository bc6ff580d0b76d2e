# Fig. 7 (right): S walk, 0.3 m/s, two opposite 180 deg bends (0.3 rad/s, radius 1 m); a box outside the second bend.
description: "S walk at 0.3 m/s with a box outside the second bend"
map: maps/room_s_obstacle.yaml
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
