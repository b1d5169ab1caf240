name: empty_room
description: A plain 5 x 6 m room; the user stands in the middle and turns slowly left and right.
duration_s: 15
objects:
  - floor: {rects_m: [[-2.5, -1.5, 2.5, 4.5]], material: linoleum}
  - wall:
      points_m: [[-2.5, -1.5], [2.5, -1.5], [2.5, 4.5], [-2.5, 4.5]]
      closed: true
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 5, yaw_deg: 40}
    - {t_s: 10, yaw_deg: -40}
    - {t_s: 15, yaw_deg: 0}
