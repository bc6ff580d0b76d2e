# Willow Garage: 15 m along the main corridor, right at the T-junction into the south corridor
description: "Willow Garage: 15 m along the main corridor, right at the T-junction into the south corridor"
map: ../../maps/willow_garage.yaml
person:
  path:
    route: [[20.0, 17.5], [35.5, 17.5], [35.5, 10.5]]
    speed: 0.55
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
