# A real pedestrian: track 106 of hotel (UCY/ETH, shared/data/trajectories/hotel.csv; 0.56 m/s mean, 23 s), replayed in the AWS
# small warehouse, moved rigidly so that it starts at (0.5, -8) heading north along the free aisle.
description: "replayed track hotel #106 (0.56 m/s mean, 23 s), AWS small warehouse"
map: ../maps/aws_small_warehouse.yaml
person:
  path:
    track: "@data/trajectories/hotel.csv"
    id: 106
    place: {x: 0.5, y: -8.0, theta_deg: 90}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
