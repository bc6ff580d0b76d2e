# AWS bookstore: a zigzag between the free-standing shelves of the south half
description: "AWS bookstore: a zigzag between the free-standing shelves of the south half"
map: ../../maps/aws_bookstore.yaml
person:
  path:
    route: [[-4.0, -0.2], [-2.0, -3.0], [-0.2, -6.2], [1.8, -3.2], [3.6, -0.2]]
    speed: 0.45
    clearance: 0.35
robot:
  radius: 0.25
  plan_margin: 0.15
  start: {x: -3.7, y: -1.0, theta_deg: -60}
