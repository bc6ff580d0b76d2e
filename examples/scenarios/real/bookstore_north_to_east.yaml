# AWS bookstore: from the north-west past the round stand, along the aisle and into the east side
description: "AWS bookstore: from the north-west past the round stand, along the aisle and into the east side"
map: ../../maps/aws_bookstore.yaml
person:
  path:
    route: [[-4.5, 6.2], [-1.2, 4.6], [-0.2, 2.0], [3.8, 1.7], [4.6, 1.0]]
    speed: 0.5
    clearance: 0.35
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
