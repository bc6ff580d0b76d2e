image: room_s_obstacles.pgm
resolution: 0.050000000000000003
origin: [-7, -7, 0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
