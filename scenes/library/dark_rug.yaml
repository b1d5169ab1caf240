name: dark_rug
description: A dark carpet rug (1.6 x 1.2 m, reflectivity 0.10 at 850 nm) on a light tile floor 2.5 m ahead; the user walks towards it and onto it. Few returns come back from the rug, but it is floor and must not raise a hazard (issue 14).
duration_s: 12
objects:
  - floor: {rects_m: [[-2, -1.5, 2, 7]], material: tile}
  - floor: {name: rug, rects_m: [[-0.8, 2.5, 0.8, 3.7]], z_m: 0.005, material: dark_carpet}
  - wall:
      points_m: [[-2, -1.5], [2, -1.5], [2, 7], [-2, 7]]
      closed: true
trajectory:
  path: {points_m: [[0, 0], [0, 2.8]], speed_m_s: 0.5, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
