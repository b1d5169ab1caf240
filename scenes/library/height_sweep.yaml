name: height_sweep
description: Empty room, tilt fixed at 35 deg, holding height swept 0.8 -> 1.3 m (the §3.1 height range).
duration_s: 20
objects:
  - floor: {rects_m: [[-3, -2, 3, 5]], material: linoleum}
  - wall:
      points_m: [[-3, -2], [3, -2], [3, 5], [-3, 5]]
      closed: true
trajectory:
  # 2.5 cm/s from t = 1 s to t = 19 s, easing in and out over the first and last second
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 0.8, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 1, height_m: 0.825}
    - {t_s: 19, height_m: 1.275}
    - {t_s: 20, height_m: 1.3}
