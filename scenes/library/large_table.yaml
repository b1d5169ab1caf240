name: large_table
description: A 2.4 x 1.4 m table 1 m ahead covers most of the floor in view (Fig. 5.3).
duration_s: 15
objects:
  - floor: {rects_m: [[-2.5, -1.5, 2.5, 5]]}
  - wall:
      points_m: [[-2.5, -1.5], [2.5, -1.5], [2.5, 5], [-2.5, 5]]
      closed: true
  - table: {name: big_table, position_m: [0, 1.7], size_m: [2.4, 1.4], height_m: 0.75, leg_inset_m: 0.08, material: light_wood}
  - chair: {name: chair_1, position_m: [-0.6, 2.75], yaw_deg: 180}
  - chair: {name: chair_2, position_m: [0.6, 2.75], yaw_deg: 180}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 4, yaw_deg: 10}
    - {t_s: 8, yaw_deg: -10, tilt_deg: 40}
    - {t_s: 12, position_m: [0, 0.3], yaw_deg: 0}
    - {t_s: 15}
