# Development track (not in the closed-loop suite): ETH/UCY students001 #207, replayed in free space from the origin
# heading +x, at most its first 60 s.
description: "development: replayed track students001 #207, free space"
map: free
person:
  path:
    track: "@data/trajectories/students001.csv"
    id: 207
    to: 60
    place: {x: 0.0, y: 0.0, theta_deg: 0}
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
