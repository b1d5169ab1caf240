name: carpet_far
description: Large 10 x 14 m room with dark carpet, few floor returns far away, boxes and a chair (Fig. 5.1).
duration_s: 20
objects:
  - floor: {rects_m: [[-5, -2, 5, 12]], material: dark_carpet}
  - wall:
      points_m: [[-5, -2], [5, -2], [5, 12], [-5, 12]]
      closed: true
  - box: {name: box_near, position_m: [0.8, 2.6], size_m: [0.5, 0.4, 0.45], yaw_deg: 10}
  - box: {name: box_left, position_m: [-1.1, 3.6], size_m: [0.6, 0.6, 0.6], yaw_deg: -20}
  - chair: {name: chair, position_m: [0.4, 4.8], yaw_deg: 160}
  - box: {name: box_far, position_m: [1.6, 6.5], size_m: [0.8, 0.5, 0.7]}
trajectory:
  path: {points_m: [[0, 0], [0, 2]], speed_m_s: 0.4, start_s: 4, height_m: 1.15, tilt_deg: 30}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
