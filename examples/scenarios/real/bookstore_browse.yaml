# AWS bookstore: browsing: stops at two shelves on the way across the shop
description: "AWS bookstore: browsing: stops at two shelves on the way across the shop"
map: ../../maps/aws_bookstore.yaml
person:
  path:
    route: [[-3.8, -0.2], [-1.9, -0.2, 4.0], [0.0, -1.3], [1.8, -3.2, 3.0], [-0.2, -6.1], [-3.8, -6.0]]
    speed: 0.45
    clearance: 0.35
robot:
  radius: 0.25
  plan_margin: 0.15
  start: {x: -2.3, y: -0.2, theta_deg: 0}
