# A walk on a real map: Willow Garage (examples/maps/willow_garage), east along the 2 m corridor at y = 17.5,
# then right into the 1.5 m corridor going south at x = 35.5 (a T-junction), 0.6 m/s.
description: "Willow Garage: 14.5 m along the main corridor, right turn into the south corridor, 0.6 m/s"
map: ../maps/willow_garage.yaml
person:
  start: {x: 20.0, y: 17.5, theta_deg: 0}
  speed: 0.6
  turn_rate: 0.6
  path:
    - {straight: 14.5}
    - {turn_deg: -90}
    - {straight: 5.0}
robot:
  drive: direct               # the paper's robot (the reproduction of its Section IV)
  start_relative: {ahead: 1.5}
observation: ideal            # the paper's simulation: exact, complete observations with heading
