# AWS small house: into the east room and round the dining table
description: "AWS small house: into the east room and round the dining table"
map: ../../maps/aws_small_house.yaml
person:
  path:
    route: [[3.0, -3.5], [6.0, -1.2], [8.0, 0.0], [8.2, 2.4, 2.0], [5.6, 2.4]]
    speed: 0.45
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
