{image: m.pgm, resolution: .5, origin: [0, 0, 0], free_thresh: 0.1}
