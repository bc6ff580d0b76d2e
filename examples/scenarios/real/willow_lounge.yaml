# Willow Garage: along the main corridor, north up a passage and into the lounge
description: "Willow Garage: along the main corridor, north up a passage and into the lounge"
map: ../../maps/willow_garage.yaml
person:
  path:
    route: [[14.5, 17.5], [20.6, 17.6], [20.6, 24.5], [15.0, 28.5, 3.0], [11.0, 27.0]]
    speed: 0.5
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
