name: wall_approach
description: Walking straight at 1.2 m/s towards a plain wall and stopping 0.4 m before it, to see how close the wall is when the phone vibrates.
duration_s: 10
objects:
  - floor: {rects_m: [[-2.5, -1, 2.5, 10]], material: linoleum}
  - wall:
      points_m: [[-2.5, -1], [2.5, -1], [2.5, 10], [-2.5, 10]]
      closed: true
trajectory:
  # a point every metre (and at 9.5 m) keeps the speed at 1.2 m/s from the first metre to the
  # last 0.1 m: the monotone cubic eases only in the first and the last segment
  path: {points_m: [[0, 0], [0, 1], [0, 2], [0, 3], [0, 4], [0, 5], [0, 6], [0, 7], [0, 8], [0, 9], [0, 9.5], [0, 9.6]], speed_m_s: 1.2, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
