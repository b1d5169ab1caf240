name: cluttered_floor
description: A storeroom floor half covered by boxes, crates, bins and a low table of many heights (0.1-0.75 m); the user walks slowly along the free aisle and looks around (Fig. 5.2, with more clutter than floor at times).
duration_s: 20
objects:
  - floor: {rects_m: [[-2.5, -1, 2.5, 5.5]]}
  - wall:
      points_m: [[-2.5, -1], [2.5, -1], [2.5, 5.5], [-2.5, 5.5]]
      closed: true
  # left of the aisle
  - box: {name: flat_box_1, position_m: [-0.9, 1.0], size_m: [0.7, 0.5, 0.12], yaw_deg: 10}
  - box: {name: crate_1, position_m: [-1.1, 1.8], size_m: [0.6, 0.6, 0.4]}
  - box: {name: crate_2, position_m: [-0.6, 2.6], size_m: [0.5, 0.6, 0.3], yaw_deg: -15}
  - box: {name: crate_2_top, position_m: [-0.6, 2.6, 0.3], size_m: [0.4, 0.4, 0.25], yaw_deg: 5}
  - cylinder: {name: bin_1, position_m: [-1.6, 3.3], radius_m: 0.2, height_m: 0.5}
  - box: {name: long_box, position_m: [-1.0, 4.2], size_m: [1.2, 0.5, 0.2], yaw_deg: 20}
  # right of the aisle
  - table: {name: low_table, position_m: [1.0, 1.4], size_m: [1.0, 0.6], height_m: 0.45}
  - box: {name: box_under_table, position_m: [1.0, 1.4], size_m: [0.5, 0.4, 0.25], yaw_deg: 30}
  - box: {name: crate_3, position_m: [0.8, 2.4], size_m: [0.6, 0.5, 0.5], yaw_deg: -10}
  - box: {name: flat_box_2, position_m: [1.4, 3.0], size_m: [0.8, 0.6, 0.1], yaw_deg: 35}
  - cylinder: {name: bin_2, position_m: [0.5, 3.5], radius_m: 0.15, height_m: 0.35}
  - table: {name: bench, position_m: [1.3, 4.4], size_m: [1.4, 0.5], height_m: 0.75}
  # in the aisle, further on
  - box: {name: parcel, position_m: [0.1, 3.9], size_m: [0.4, 0.3, 0.2], yaw_deg: 45}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, -0.5], height_m: 1.1, yaw_deg: 0, tilt_deg: 38}
    - {t_s: 3, yaw_deg: 20}
    - {t_s: 6, yaw_deg: -20}
    - {t_s: 12, position_m: [0, 1.8], yaw_deg: 0}
    - {t_s: 16, yaw_deg: 25, tilt_deg: 42}
    - {t_s: 20, yaw_deg: -15}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
