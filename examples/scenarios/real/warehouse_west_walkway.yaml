# AWS small warehouse: the west walkway past the rack ends, east at the bottom
description: "AWS small warehouse: the west walkway past the rack ends, east at the bottom"
map: ../../maps/aws_small_warehouse.yaml
person:
  path:
    route: [[-4.2, 8.8], [-4.2, -3.2], [1.0, -3.2], [1.0, 0.0]]
    speed: 0.55
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
