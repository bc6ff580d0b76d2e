# AWS bookstore: a lap round a tall shelf (it hides the person on the far side)
description: "AWS bookstore: a lap round a tall shelf (it hides the person on the far side)"
map: ../../maps/aws_bookstore.yaml
person:
  path:
    route: [[-3.8, -0.2], [-1.9, -0.2], [-1.9, -2.6], [-3.8, -2.6], [-3.8, -0.4]]
    speed: 0.45
    clearance: 0.35
robot:
  radius: 0.25
  plan_margin: 0.15
  start: {x: -2.3, y: -0.2, theta_deg: 0}
