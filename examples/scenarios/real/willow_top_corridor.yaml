# Willow Garage: the north corridor, then left into the east corridor
description: "Willow Garage: the north corridor, then left into the east corridor"
map: ../../maps/willow_garage.yaml
person:
  path:
    route: [[12.0, 39.5], [47.0, 39.5], [47.0, 32.0]]
    speed: 0.55
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
