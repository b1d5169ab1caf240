name: kerb_drop
description: A kerb-like 0.12 m step down across the whole room 3.5 m ahead; the user walks towards it and stops 0.8 m before it (issue 14).
duration_s: 12
# Upper level z = 0 for y < 3.5, lower level z = -0.12 beyond; the lower part's walls are boxes
# that reach down to it.
objects:
  - floor: {rects_m: [[-2, -1.5, 2, 3.5]], material: tile}
  - floor: {name: lower, rects_m: [[-2, 3.5, 2, 7]], z_m: -0.12, material: tile}
  - box: {name: kerb_face, class: wall, material: concrete, position_m: [0, 3.51, -0.12], size_m: [4, 0.02, 0.12]}
  - wall:
      points_m: [[2, 3.5], [2, -1.5], [-2, -1.5], [-2, 3.5]]
  - box: {name: lower_left, class: wall, position_m: [-2.05, 5.25, -0.12], size_m: [0.1, 3.5, 2.72], material: white_wall}
  - box: {name: lower_right, class: wall, position_m: [2.05, 5.25, -0.12], size_m: [0.1, 3.5, 2.72], material: white_wall}
  - box: {name: lower_end, class: wall, position_m: [0, 7.05, -0.12], size_m: [4.2, 0.1, 2.72], material: white_wall}
trajectory:
  path: {points_m: [[0, -1], [0, 2.7]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
