duration_s: 2
objects:
  - floor: {rects_m: [[-2, -1, 2, 6]]}
trajectory: {keyframes: [{t_s: 0, position_m: [0, 0]}, {t_s: 2, position_m: [0, 2]}]}
