# TurtleBot3 world: a lap of the arena round the pillars (a smaller robot, as the arena is made for)
description: "TurtleBot3 world: a lap of the arena round the pillars (a smaller robot, as the arena is made for)"
map: ../../maps/turtlebot3_world.yaml
person:
  radius: 0.22
  path:
    route: [[-2.1, 0.0], [-1.55, 1.5], [-0.3, 2.05], [0.7, 2.05], [1.5, 1.5], [1.85, 0.0], [1.5, -1.5], [0.7, -2.0], [-0.3, -2.0], [-1.55, -1.5], [-2.1, -0.2]]
    speed: 0.4
    clearance: 0.3
robot:
  radius: 0.2
  plan_margin: 0.1
  start_relative: {ahead: 1.2}
