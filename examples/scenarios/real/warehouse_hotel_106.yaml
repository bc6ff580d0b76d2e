# A real pedestrian on a real map: track 106 of hotel (ETH/UCY, examples/data/trajectories/hotel.csv; 0.56 m/s mean,
# 23 s), replayed in the AWS small warehouse, moved rigidly so that it starts at (0.5, -8) heading north up the aisle.
description: "replayed track hotel #106 in the AWS small warehouse aisle"
map: ../../maps/aws_small_warehouse.yaml
person:
  path:
    track: "@data/trajectories/hotel.csv"
    id: 106
    place: {x: 0.5, y: -8.0, theta_deg: 90}
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
