# Table II: straight walk in free space, 0.6 m/s, robot starting ahead of the person.
description: "free space, straight 10 m at 0.6 m/s, robot starts ahead (ahead 1.5 m, left 0 m)"
map: free
person:
  start: {x: 0.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  path:
    - {straight: 10.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5, left: 0}
observation: ideal            # the paper's simulation: exact, complete observations with heading
