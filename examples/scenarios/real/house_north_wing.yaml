# AWS small house: from the hall north into the north wing and west along it
description: "AWS small house: from the hall north into the north wing and west along it"
map: ../../maps/aws_small_house.yaml
person:
  path:
    route: [[1.5, -0.3], [1.5, 4.3], [-1.6, 4.4]]
    speed: 0.45
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
