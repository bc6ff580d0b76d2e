# Development track (not in the closed-loop suite): ETH/UCY zara01 #34, replayed in free space from the origin
# heading +x, at most its first 60 s.
description: "development: replayed track zara01 #34, free space"
map: free
person:
  path:
    track: "@data/trajectories/zara01.csv"
    id: 34
    to: 60
    place: {x: 0.0, y: 0.0, theta_deg: 0}
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
