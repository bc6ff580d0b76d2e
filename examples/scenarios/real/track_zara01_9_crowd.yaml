# A real pedestrian among the other people of its scene (every other track of the same CSV in the same window,
# moved with it; they hide the person and walk on as recorded).
# The walker (ETH/UCY, examples/data/trajectories/zara01.csv, track 9), replayed in free space: moved rigidly
# so that it starts at the origin heading +x, at most its first 60 s. Picked by the suite's rule (suite.yaml).
description: "replayed track zara01 #9 among its scene's other people, free space"
map: free
person:
  path:
    track: "@data/trajectories/zara01.csv"
    id: 9
    to: 60
    place: {x: 0.0, y: 0.0, theta_deg: 0}
    crowd: true
robot:
  radius: 0.25
  plan_margin: 0.15
  start_relative: {ahead: 1.5}
