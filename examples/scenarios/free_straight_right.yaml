# Table II: straight walk in free space, 0.6 m/s, robot starting 2 m ahead and 1 m right of the person.
description: "free space, straight 10 m at 0.6 m/s, robot starts right (ahead 2.0 m, left -1.0 m)"
map: free
person:
  start: {x: 0.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  path:
    - {straight: 10.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 2.0, left: -1.0}
observation: ideal            # the paper's simulation: exact, complete observations with heading
