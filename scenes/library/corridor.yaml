name: corridor
description: A 2 m wide, 21 m long corridor with doors (some open) and a person walking towards the user.
duration_s: 20
objects:
  - floor: {rects_m: [[-4, -1, 4, 20]], material: linoleum}
  - ceiling: {rects_m: [[-1, -1, 1, 20]], height_m: 2.5}
  # the corridor's side walls; openings are measured from from_m along the wall
  - wall:
      name: left
      from_m: [-1, -1]
      to_m: [-1, 20]
      height_m: 2.5
      openings: [{offset_m: 4}, {offset_m: 9}, {offset_m: 15}]
  - wall:
      name: right
      from_m: [1, -1]
      to_m: [1, 20]
      height_m: 2.5
      openings: [{offset_m: 6.5}, {offset_m: 12}, {offset_m: 18}]
  - wall: {name: end_near, from_m: [-4, -1], to_m: [4, -1], height_m: 2.5}
  - wall: {name: end_far, from_m: [-4, 20], to_m: [4, 20], height_m: 2.5}
  # the rooms behind the doors, seen through the openings
  - wall: {name: rooms_left, from_m: [-4, -1], to_m: [-4, 20], height_m: 2.5}
  - wall: {name: rooms_right, from_m: [4, -1], to_m: [4, 20], height_m: 2.5}
  # door leaves: positive open_deg swings counter-clockwise seen from above
  - door: {name: door_left_1, wall: left, opening: 0}
  - door: {name: door_left_2, wall: left, opening: 1, open_deg: 90}
  - door: {name: door_left_3, wall: left, opening: 2, open_deg: -40}
  - door: {name: door_right_1, wall: right, opening: 0}
  - door: {name: door_right_2, wall: right, opening: 1, open_deg: -90}
  - person: {name: walker, path: {points_m: [[0.35, 16], [0.35, 1]], speed_m_s: 1.0, start_s: 2}}
trajectory:
  path: {points_m: [[-0.35, 0], [-0.35, 10]], speed_m_s: 0.6, start_s: 1, height_m: 1.1, tilt_deg: 35}
  walking: {bob_amplitude_m: 0.015, sway_amplitude_m: 0.01}
