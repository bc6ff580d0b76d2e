# AWS small house: along the long counter of the west room, round its end and back on the other side
description: "AWS small house: along the long counter of the west room, round its end and back on the other side"
map: ../../maps/aws_small_house.yaml
person:
  path:
    route: [[-8.6, 0.0], [-3.4, -0.6], [-3.4, -2.4], [-8.3, -2.8], [-6.0, -4.6]]
    speed: 0.5
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
