# Table II: U walk in free space (0.3 m/s, a 180 deg turn at 0.3 rad/s), robot starting side of the person.
description: "free space, U walk at 0.3 m/s: 3 m, 180 deg left (radius 1 m), 3 m; robot starts side"
map: free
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
  start_relative: {ahead: 0.5, left: 1.0}
observation: ideal            # the paper's simulation: exact, complete observations with heading
