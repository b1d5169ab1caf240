name: tilt_sweep
description: Empty room, device at 1.0 m facing a wall 5 m away, tilt swept 0 -> 70 deg (§3.1 calibration).
duration_s: 20
objects:
  - floor: {rects_m: [[-3, -2, 3, 5]], material: linoleum}
  - wall:
      points_m: [[-3, -2], [3, -2], [3, 5], [-3, 5]]
      closed: true
trajectory:
  # 3.5 deg/s from t = 1 s to t = 19 s, easing in and out over the first and last second
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.0, yaw_deg: 0, tilt_deg: 0}
    - {t_s: 1, tilt_deg: 3.5}
    - {t_s: 19, tilt_deg: 66.5}
    - {t_s: 20, tilt_deg: 70}
