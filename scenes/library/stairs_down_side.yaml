name: stairs_down_side
description: A downward flight seen from its side, with no railing; the user walks towards the well's long edge and stops 1.3 m before it (issue 14, Fig. 5.6).
duration_s: 13
# The flight runs down towards +x (yaw -90) from x = -1.2: the well spans y 4.6..5.8 and
# x -1.2..-1.2 + 8 x 0.28 + 1.0 = 2.04; the floor leaves it open.
objects:
  - floor: {rects_m: [[-2.5, -1.5, 3, 4.6], [-2.5, 5.8, 3, 8], [-2.5, 4.6, -1.2, 5.8], [2.04, 4.6, 3, 5.8]]}
  - wall:
      points_m: [[-2.5, -1.5], [3, -1.5], [3, 8], [-2.5, 8]]
      closed: true
  - stairs: {going: down, start_m: [-1.2, 5.2], yaw_deg: -90, steps: 8, rise_m: 0.17, run_m: 0.28, width_m: 1.2, landing_length_m: 1.0}
trajectory:
  path: {points_m: [[0.3, -0.5], [0.3, 3.3]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 36}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
