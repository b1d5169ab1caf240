name: corridor_hole
description: A 2 m wide corridor with an open maintenance pit (1.0 x 0.8 m, 0.6 m deep) in its floor; the user walks towards it and stops 1.0 m before it (issue 14).
duration_s: 14
# The pit: x -0.5..0.5, y 4..4.8, floor at z = -0.6, its four walls below the corridor floor.
objects:
  - floor: {rects_m: [[-1, -1, 1, 4], [-1, 4.8, 1, 12], [-1, 4, -0.5, 4.8], [0.5, 4, 1, 4.8]], material: linoleum}
  - floor: {name: pit_bottom, rects_m: [[-0.5, 4, 0.5, 4.8]], z_m: -0.6, material: concrete}
  - box: {name: pit_near, class: wall, material: concrete, position_m: [0, 3.99, -0.6], size_m: [1.0, 0.02, 0.6]}
  - box: {name: pit_far, class: wall, material: concrete, position_m: [0, 4.81, -0.6], size_m: [1.0, 0.02, 0.6]}
  - box: {name: pit_left, class: wall, material: concrete, position_m: [-0.51, 4.4, -0.6], size_m: [0.02, 0.8, 0.6]}
  - box: {name: pit_right, class: wall, material: concrete, position_m: [0.51, 4.4, -0.6], size_m: [0.02, 0.8, 0.6]}
  - ceiling: {rects_m: [[-1, -1, 1, 12]], height_m: 2.5}
  - wall:
      points_m: [[-1, -1], [1, -1], [1, 12], [-1, 12]]
      closed: true
      height_m: 2.5
trajectory:
  path: {points_m: [[0, 0], [0, 3.0]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
