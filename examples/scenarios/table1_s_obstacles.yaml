# Table I / Fig. 4 (right): the person walks an S (two opposite half circles of 1 m radius, 0.3 m/s, 0.3 rad/s)
# with a box outside each bend.
description: "S walk, 0.3 m/s, two opposite 180 deg bends of radius 1 m, a box outside each bend"
map: maps/room_s_obstacles.yaml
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
  start_relative: {ahead: 1.5, left: 0.0}
figure: {arrows_at: [10, 20]}
observation: ideal            # the paper's simulation: exact, complete observations with heading
