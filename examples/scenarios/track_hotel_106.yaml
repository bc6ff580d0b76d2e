# A real pedestrian: track 106 of hotel (UCY/ETH, shared/data/trajectories/hotel.csv; 0.56 m/s mean, 23 s), replayed in free
# space, moved rigidly so that it starts at the origin heading +x.
description: "replayed track hotel #106 (0.56 m/s mean, 23 s), free space"
map: free
person:
  path:
    track: "@data/trajectories/hotel.csv"
    id: 106
    place: {x: 0.0, y: 0.0, theta_deg: 0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
