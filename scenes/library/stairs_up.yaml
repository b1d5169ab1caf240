name: stairs_up
description: Walking towards an upward flight between two walls; stops 0.7 m before the first step (Fig. 5.9-5.10).
duration_s: 15
# The flight: 10 steps of 0.17 x 0.28 m from y = 4, then a 1.2 m landing at 1.7 m up to y = 8.
objects:
  - floor: {rects_m: [[-2, -1.5, 2, 8.05]]}
  - wall:
      height_m: 4.3
      points_m: [[-2, -1.5], [2, -1.5], [2, 8.05], [-2, 8.05]]
      closed: true
  - stairs: {going: up, start_m: [0, 4], steps: 10, rise_m: 0.17, run_m: 0.28, width_m: 1.2, landing_length_m: 1.2}
  - wall: {name: flight_left, from_m: [-0.65, 4], to_m: [-0.65, 8.0], height_m: 4.3}
  - wall: {name: flight_right, from_m: [0.65, 4], to_m: [0.65, 8.0], height_m: 4.3}
trajectory:
  path: {points_m: [[0, 0], [0, 3.3]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 32}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
