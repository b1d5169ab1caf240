name: ramp_walk
description: A wide ramp rising 0.25 m over 3 m, 2 m ahead; the user walks up to its foot. A ramp is floor and must not raise a hazard (issue 14).
duration_s: 12
objects:
  - floor: {rects_m: [[-2.5, -1.5, 2.5, 2.5], [-2.5, 5.5, 2.5, 9]], material: linoleum}
  - ramp: {start_m: [0, 2.5], length_m: 3.0, width_m: 5.0, rise_m: 0.25}
  - box: {name: landing, class: floor, material: linoleum, position_m: [0, 7.25], size_m: [5.0, 3.5, 0.25]}
  - wall:
      points_m: [[-2.5, -1.5], [2.5, -1.5], [2.5, 9], [-2.5, 9]]
      closed: true
trajectory:
  path: {points_m: [[0, -1], [0, 2.0]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
