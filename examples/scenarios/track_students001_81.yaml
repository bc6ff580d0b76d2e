# A real pedestrian: track 81 of students001 (UCY/ETH, shared/data/trajectories/students001.csv; 0.48 m/s mean, max 0.76 m/s, 37 s), replayed in free
# space, moved rigidly so that it starts at the origin heading +x.
description: "replayed track students001 #81 (0.48 m/s mean, max 0.76 m/s, 37 s), free space"
map: free
person:
  path:
    track: "@data/trajectories/students001.csv"
    id: 81
    place: {x: 0.0, y: 0.0, theta_deg: 0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
