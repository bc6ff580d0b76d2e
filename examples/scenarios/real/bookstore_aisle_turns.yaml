# AWS bookstore: east along the aisle between two shelves, south through the gap, east and south past the tables
description: "AWS bookstore: east along the aisle between two shelves, south through the gap, east and south past the tables"
map: ../../maps/aws_bookstore.yaml
person:
  path:
    route: [[-4.0, 2.1], [0.0, 2.1], [0.0, -0.3], [3.6, -0.3], [3.6, -3.2]]
    speed: 0.5
    clearance: 0.35
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
