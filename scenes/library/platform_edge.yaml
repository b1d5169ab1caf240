name: platform_edge
description: Walking along a raised platform (a loading dock) towards its open edge; the ground is 3 m below, too far for any return; stops 1.2 m before the edge and looks along it (issue 14).
duration_s: 15
# The platform: 4 x 5.5 m at z = 0 ending at y = 4 with a sheer 3 m face; the yard below (z = -3)
# lies beyond the sensor's 4 m range from anywhere on the platform's walk.
objects:
  - floor: {rects_m: [[-2, -1.5, 2, 4]], material: concrete}
  - wall:
      points_m: [[2, 4], [2, -1.5], [-2, -1.5], [-2, 4]]
      height_m: 2.6
  - box: {name: dock_face, class: wall, material: concrete, position_m: [0, 4.02, -3], size_m: [4, 0.04, 3]}
  - floor: {name: yard, rects_m: [[-8, 4, 8, 14]], z_m: -3, material: concrete}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, -1], height_m: 1.1, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 1}
    - {t_s: 7.3, position_m: [0, 2.8]}
    - {t_s: 10, yaw_deg: 15}
    - {t_s: 13, yaw_deg: -15}
    - {t_s: 15, yaw_deg: 0}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
