# AWS small warehouse: up past the stacks of boxes to the blocked gap, back down, along the lower end and up the far side (the boxes hide the person)
description: "AWS small warehouse: up past the stacks of boxes to the blocked gap, back down, along the lower end and up the far side (the boxes hide the person)"
map: ../../maps/aws_small_warehouse.yaml
person:
  path:
    route: [[0.4, -0.5], [0.4, 6.5], [-4.0, 6.5], [-4.0, 0.0], [0.0, -0.4]]
    speed: 0.5
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
