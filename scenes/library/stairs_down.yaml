name: stairs_down
description: Walking towards a downward flight with a wall beyond; stops 0.5 m before the first step (Fig. 5.6-5.8).
duration_s: 15
# The well: 1.2 m wide from y = 4 to 4 + 8 x 0.28 + 1.0 = 7.24 (the landing); the floor leaves it
# open, and the far wall's inner face (y = 7.29 - 0.05) continues the well's end wall upwards.
objects:
  - floor: {rects_m: [[-2, -1.5, 2, 4], [-2, 4, -0.6, 7.29], [0.6, 4, 2, 7.29]]}
  - wall:
      points_m: [[-2, -1.5], [2, -1.5], [2, 7.29], [-2, 7.29]]
      closed: true
  - stairs: {going: down, start_m: [0, 4], steps: 8, rise_m: 0.17, run_m: 0.28, width_m: 1.2, landing_length_m: 1.0}
trajectory:
  path: {points_m: [[0, 0], [0, 3.5]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 38}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
