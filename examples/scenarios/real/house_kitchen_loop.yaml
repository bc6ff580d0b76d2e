# AWS small house: a lap round the kitchen island (it hides the person on the far side)
description: "AWS small house: a lap round the kitchen island (it hides the person on the far side)"
map: ../../maps/aws_small_house.yaml
person:
  path:
    route: [[-1.7, 0.2], [2.4, 0.2], [2.4, -4.1], [-1.7, -4.1], [-1.7, -0.5]]
    speed: 0.45
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
