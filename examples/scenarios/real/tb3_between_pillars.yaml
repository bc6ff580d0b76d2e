# TurtleBot3 world: between the pillar rows and back (pillars hide the person)
description: "TurtleBot3 world: between the pillar rows and back (pillars hide the person)"
map: ../../maps/turtlebot3_world.yaml
person:
  path:
    route: [[-2.2, 0.55], [1.75, 0.55, 1.0], [1.75, -0.55], [-2.2, -0.55]]
    speed: 0.4
    clearance: 0.3
robot:
  radius: 0.2
  plan_margin: 0.1
  start_relative: {ahead: 1.5}
