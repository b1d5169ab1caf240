name: thin_poles
description: Thin poles (2-4 cm radius) and a table on thin legs ahead of a slowly walking user (Fig. 5.5).
duration_s: 15
objects:
  - floor: {rects_m: [[-3, -1.5, 3, 7]]}
  - wall:
      points_m: [[-3, -1.5], [3, -1.5], [3, 7], [-3, 7]]
      closed: true
  - pole: {name: column, position_m: [0.5, 2.2], radius_m: 0.03, height_m: 2.6}
  - pole: {name: stanchion, position_m: [-0.7, 3.0], radius_m: 0.025, height_m: 1.0}
  - pole: {name: pipe, position_m: [0.2, 4.0], radius_m: 0.04, height_m: 2.6}
  - pole: {name: coat_stand, position_m: [1.3, 3.2], radius_m: 0.02, height_m: 1.8}
  - pole: {name: lamp_post, position_m: [-1.4, 1.8], radius_m: 0.02, height_m: 1.6}
  - table: {name: thin_leg_table, position_m: [-0.3, 5.3], size_m: [1.2, 0.7], leg_radius_m: 0.015, leg_inset_m: 0.04}
trajectory:
  path: {points_m: [[0, -0.5], [0, 1.3]], speed_m_s: 0.4, start_s: 2, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
