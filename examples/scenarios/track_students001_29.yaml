# A real pedestrian: track 29 of students001 (UCY/ETH, shared/data/trajectories/students001.csv; slow, 0.22 m/s mean with stops, 61 s), replayed in free
# space, moved rigidly so that it starts at the origin heading +x.
description: "replayed track students001 #29 (slow, 0.22 m/s mean with stops, 61 s), free space"
map: free
person:
  path:
    track: "@data/trajectories/students001.csv"
    id: 29
    place: {x: 0.0, y: 0.0, theta_deg: 0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
