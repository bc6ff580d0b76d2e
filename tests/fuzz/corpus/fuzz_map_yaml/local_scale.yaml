image: ./m.pgm
resolution: 1e-2
origin: [1, 2, 3]
mode: scale
