# Willow Garage: 20 m along the corridor of the south offices
description: "Willow Garage: 20 m along the corridor of the south offices"
map: ../../maps/willow_garage.yaml
person:
  path:
    route: [[13.0, 6.0], [33.5, 6.0]]
    speed: 0.6
robot:
  radius: 0.25
  plan_margin: 0.15
  start: {x: 14.5, y: 6.0, theta_deg: 0}
