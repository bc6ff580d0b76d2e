# AWS small house: west room, through the wide opening, south of the kitchen island, into the east room
description: "AWS small house: west room, through the wide opening, south of the kitchen island, into the east room"
map: ../../maps/aws_small_house.yaml
person:
  path:
    route: [[-8.0, -3.2], [-2.5, -1.0], [0.3, -4.1], [6.0, -2.8]]
    speed: 0.5
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
