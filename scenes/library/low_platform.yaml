name: low_platform
description: A 2.2 x 1.8 m platform 0.3 m high (a stage, a low bed) 0.9 m ahead covers most of the floor in view; the phone is held high (1.25 m), so the platform's top lies 0.95 m below it, inside the 0.8-1.3 m window (Fig. 5.3).
duration_s: 15
objects:
  - floor: {rects_m: [[-2.5, -1.5, 2.5, 5]]}
  - wall:
      points_m: [[-2.5, -1.5], [2.5, -1.5], [2.5, 5], [-2.5, 5]]
      closed: true
  - box: {name: platform, position_m: [0, 1.8], size_m: [2.2, 1.8, 0.3], material: light_wood}
  - box: {name: crate, position_m: [0.5, 1.6, 0.3], size_m: [0.4, 0.4, 0.3], yaw_deg: 15}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, -0.3], height_m: 1.25, yaw_deg: 0, tilt_deg: 38}
    - {t_s: 4, yaw_deg: 12}
    - {t_s: 8, yaw_deg: -12, tilt_deg: 44}
    - {t_s: 12, position_m: [0, 0.1], yaw_deg: 0}
    - {t_s: 15}
