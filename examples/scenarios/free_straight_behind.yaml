# Hard start: straight walk in free space, 0.6 m/s, robot starting 1 m behind the person (cannot be made up).
description: "free space, straight 10 m at 0.6 m/s, robot starts behind (ahead -1.0 m, left -0.5 m)"
map: free
person:
  start: {x: 0.0, y: 0.0, theta_deg: 0}
  speed: 0.6
  path:
    - {straight: 10.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: -1.0, left: -0.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
