name: scanner_sweep
description: Walking at 0.6 m/s towards a box, a chair, a pole and a wall while sweeping the phone left and right like a scanner (+-35 deg at 0.5 Hz), as the thesis means it to be used (§1, §3.3.2).
duration_s: 16
objects:
  - floor: {rects_m: [[-3, -1, 3, 10]], material: linoleum}
  - wall:
      points_m: [[-3, -1], [3, -1], [3, 10], [-3, 10]]
      closed: true
  - box: {name: parcel, position_m: [0.55, 2.6], size_m: [0.5, 0.4, 0.6], yaw_deg: 10}
  - chair: {name: chair, position_m: [-0.6, 4.6], yaw_deg: 90}
  - pole: {name: column, position_m: [0.45, 6.4], radius_m: 0.05, height_m: 2.6}
  - box: {name: cabinet, position_m: [-0.5, 8.4], size_m: [0.6, 0.4, 0.9]}
trajectory:
  # keyframes every second: the heading swings +-35 deg (a 2 s sweep), the user walks at 0.6 m/s
  # from t = 1 s to 15.5 s and stops 1.3 m from the far wall
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 1, position_m: [0, 0], yaw_deg: 0}
    - {t_s: 1.5, position_m: [0, 0.30], yaw_deg: 35}
    - {t_s: 2.5, position_m: [0, 0.90], yaw_deg: -35}
    - {t_s: 3.5, position_m: [0, 1.50], yaw_deg: 35}
    - {t_s: 4.5, position_m: [0, 2.10], yaw_deg: -35}
    - {t_s: 5.5, position_m: [0, 2.70], yaw_deg: 35}
    - {t_s: 6.5, position_m: [0, 3.30], yaw_deg: -35}
    - {t_s: 7.5, position_m: [0, 3.90], yaw_deg: 35}
    - {t_s: 8.5, position_m: [0, 4.50], yaw_deg: -35}
    - {t_s: 9.5, position_m: [0, 5.10], yaw_deg: 35}
    - {t_s: 10.5, position_m: [0, 5.70], yaw_deg: -35}
    - {t_s: 11.5, position_m: [0, 6.30], yaw_deg: 35}
    - {t_s: 12.5, position_m: [0, 6.90], yaw_deg: -35}
    - {t_s: 13.5, position_m: [0, 7.50], yaw_deg: 35}
    - {t_s: 14.5, position_m: [0, 8.10], yaw_deg: -35}
    - {t_s: 15.5, position_m: [0, 8.70], yaw_deg: 0}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
