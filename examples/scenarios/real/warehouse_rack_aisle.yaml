# AWS small warehouse: south down a rack aisle to its end, then back north-west across the hall (the south wall is too close to walk along)
description: "AWS small warehouse: south down a rack aisle to its end, then back north-west across the hall (the south wall is too close to walk along)"
map: ../../maps/aws_small_warehouse.yaml
person:
  path:
    route: [[3.6, 0.5], [3.6, -9.6], [-3.0, -9.6]]
    speed: 0.55
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
