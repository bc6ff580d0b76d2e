# Table II: S walk in free space (0.3 m/s, 0.3 rad/s), robot starting ahead of the person.
description: "free space, S walk at 0.3 m/s, 0.3 rad/s, robot starts ahead (ahead 1.5 m, left 0 m)"
map: free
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
  start_relative: {ahead: 1.5, left: 0}
observation: ideal            # the paper's simulation: exact, complete observations with heading
