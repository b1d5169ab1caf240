name: rolled_device
description: Office, device rolled 10-25 deg so its bottom edge is not parallel to the floor (Fig. 5.4).
duration_s: 15
objects:
  - floor: {rects_m: [[-3, -1, 3, 5.5]]}
  - wall:
      points_m: [[-3, -1], [3, -1], [3, 5.5], [-3, 5.5]]
      closed: true
  - table: {name: desk_left, position_m: [-2.55, 2.0], size_m: [1.4, 0.7], yaw_deg: 90}
  - chair: {name: chair_left, position_m: [-1.9, 2.1], yaw_deg: 90}
  - table: {name: desk_far, position_m: [0.8, 5.05], size_m: [1.6, 0.8]}
  - chair: {name: chair_far, position_m: [0.9, 4.35], yaw_deg: -10}
  - cylinder: {name: bin, position_m: [1.2, 2.6], radius_m: 0.15, height_m: 0.35}
  - box: {name: box, position_m: [-0.9, 3.4], size_m: [0.5, 0.4, 0.4], yaw_deg: 20}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35, roll_deg: 10}
    - {t_s: 3, roll_deg: 18}
    - {t_s: 6, position_m: [0, 1.0], roll_deg: 25}
    - {t_s: 9, position_m: [0, 1.8], roll_deg: 14}
    - {t_s: 12, roll_deg: 22, yaw_deg: 10}
    - {t_s: 15, roll_deg: 16, yaw_deg: -5}
  walking: {bob_amplitude_m: 0.012, sway_amplitude_m: 0.008}
