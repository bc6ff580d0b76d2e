# Willow Garage: down the east corridor past the lab, back, and round into the lab
description: "Willow Garage: down the east corridor past the lab, back, and round into the lab"
map: ../../maps/willow_garage.yaml
person:
  path:
    route: [[35.5, 17.0], [35.5, 12.0], [38.5, 13.0]]
    speed: 0.5
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
