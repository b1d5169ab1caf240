name: overhang
description: A high table (1.0 m) on thin legs and a wall shelf at 1.1-1.4 m, open below; a cane passes under (§3.3.1).
duration_s: 24
objects:
  - floor: {rects_m: [[-2.5, -1.5, 2.5, 5]]}
  - wall:
      points_m: [[-2.5, -1.5], [2.5, -1.5], [2.5, 5], [-2.5, 5]]
      closed: true
  - table: {name: high_table, position_m: [0, 2.5], size_m: [1.4, 0.7], height_m: 1.0, leg_radius_m: 0.015, leg_inset_m: 0.04}
  - shelf: {name: wall_shelf, position_m: [1.3, 4.75], size_m: [1.4, 0.4], heights_m: [1.1, 1.4]}
trajectory:
  # to 0.85 m before the table, turn right, then along its side to 0.65 m before the shelf
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.2, yaw_deg: 0, tilt_deg: 32}
    - {t_s: 2}
    - {t_s: 7, position_m: [0, 1.3]}
    - {t_s: 10, yaw_deg: -69}
    - {t_s: 13, position_m: [1.3, 1.8]}
    - {t_s: 14.5, yaw_deg: 0}
    - {t_s: 20.5, position_m: [1.3, 3.9]}
    - {t_s: 24}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
