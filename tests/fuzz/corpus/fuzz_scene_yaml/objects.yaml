name: fuzz_objects
duration_s: 4
materials:
  red: {reflectivity: 0.5}
objects:
  - floor: {rects_m: [[-3, -3, 3, 2], [-3, 2, -0.6, 8], [0.6, 2, 3, 8]]}
  - stairs: {going: down, start_m: [0, 2], steps: 3}
  - wall: {from_m: [-3, 8], to_m: [3, 8], openings: [{offset_m: 2}]}
  - table: {position_m: [1.5, 1], size_m: [1.2, 0.8]}
  - box: {position_m: [-1, 1], size_m: [0.5, 0.5, 0.5], yaw_deg: 30}
  - person: {position_m: [2, 4], path: [[2, 4], [0, 4]]}
trajectory:
  walking: {bob_amplitude_m: 0.02}
  keyframes: [{t_s: 0, position_m: [0, -2]}, {t_s: 4, position_m: [0, 1]}]
