name: office_walk_30s
description: office_clutter walked for 30 s (two more turns at the end); the scene of the audio preview speed goal (issue 5), not part of the evaluation suite.
duration_s: 30
objects:
  - floor: {rects_m: [[-3, -1, 3, 5.5]]}
  - wall:
      points_m: [[-3, -1], [3, -1], [3, 5.5], [-3, 5.5]]
      closed: true
  # desks along the walls, each with its chair
  - table: {name: desk_left_1, position_m: [-2.55, 1.5], size_m: [1.4, 0.7], yaw_deg: 90}
  - chair: {name: chair_left_1, position_m: [-1.95, 1.4], yaw_deg: 90}
  - table: {name: desk_left_2, position_m: [-2.55, 3.3], size_m: [1.4, 0.7], yaw_deg: 90}
  - chair: {name: chair_left_2, position_m: [-1.9, 3.5], yaw_deg: 75}
  - table: {name: desk_right, position_m: [2.55, 1.8], size_m: [1.4, 0.7], yaw_deg: 90}
  - chair: {name: chair_right, position_m: [1.85, 1.9], yaw_deg: -90}
  - table: {name: desk_far, position_m: [1.6, 5.05], size_m: [1.6, 0.8]}
  - chair: {name: chair_far, position_m: [1.5, 4.35], yaw_deg: 10}
  - shelf: {name: bookcase, position_m: [-1.6, 5.27], size_m: [1.0, 0.35], heights_m: [0.05, 0.45, 0.85, 1.25, 1.65], sides: true}
  # clutter on the floor
  - cylinder: {name: bin_left, position_m: [-1.45, 2.5], radius_m: 0.15, height_m: 0.35}
  - cylinder: {name: bin_far, position_m: [0.6, 4.7], radius_m: 0.15, height_m: 0.35}
  - box: {name: box_1, position_m: [0.9, 2.3], size_m: [0.5, 0.4, 0.35], yaw_deg: 15}
  - box: {name: box_2, position_m: [-0.85, 3.7], size_m: [0.6, 0.4, 0.45]}
  - box: {name: box_2_top, position_m: [-0.85, 3.7, 0.45], size_m: [0.4, 0.3, 0.25], yaw_deg: 20}
  - box: {name: box_3, position_m: [1.0, 0.9], size_m: [0.35, 0.3, 0.25], yaw_deg: -30}
  - box: {name: box_4, position_m: [-0.6, 1.6], size_m: [0.3, 0.3, 0.3], yaw_deg: 40, material: plastic}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, -0.4], height_m: 1.1, yaw_deg: 0, tilt_deg: 38}
    - {t_s: 2}
    - {t_s: 11, position_m: [0, 2.8]}
    - {t_s: 15, yaw_deg: 30}
    - {t_s: 20, yaw_deg: -20}
    - {t_s: 25, yaw_deg: 25}
    - {t_s: 30, yaw_deg: 0}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
