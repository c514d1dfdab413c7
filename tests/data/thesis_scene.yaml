# thesis: the demo scene with ONE window (test-only): "the chair closest to the window" has one answer.
# Units: metres; yaw and the third start value in DEGREES (code and JSON use radians).
name: thesis
description: a living room with a table and chairs, a door to a small kitchen with the red box
start: [0.8, 2.5, 0]
rooms:
  - {name: living_room, rect: [0, 0, 6, 5]}
  - {name: kitchen, rect: [6, 0, 10, 5]}
walls:
  - {id: wall_south, from: [0, 0], to: [10, 0]}
  - {id: wall_east, from: [10, 0], to: [10, 5]}
  - {id: wall_north, from: [10, 5], to: [0, 5]}
  - {id: wall_west, from: [0, 5], to: [0, 0]}
  - {id: wall_middle, from: [6, 0], to: [6, 5]}
doors:
  - {id: door_1, pos: [6, 2.5], width: 0.9, attributes: [wooden, brown]}
windows:
  - {id: window_1, pos: [3.2, 5], width: 1.6}
objects:
  # living room
  - {id: table_1, category: table, attributes: [wooden], pos: [3.2, 2.5], size: [1.2, 0.8, 0.75]}
  - {id: chair_1, category: chair, attributes: [red], pos: [3.2, 1.65], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: chair_2, category: chair, attributes: [blue], pos: [3.2, 3.35], yaw: -90, size: [0.45, 0.45, 0.9]}
  - {id: box_1, category: box, attributes: [blue], on_top_of: table_1, pos: [3.0, 2.5], size: [0.2, 0.2, 0.2]}
  - {id: box_2, category: box, attributes: [green], pos: [2.2, 1.9], size: [0.4, 0.4, 0.4]}
  - {id: plant_1, category: plant, attributes: [green], pos: [0.4, 4.6], size: [0.4, 0.4, 1.0]}
  - {id: sofa_1, category: sofa, attributes: [gray, fabric], pos: [1.5, 4.45], yaw: -90, size: [0.8, 1.8, 0.85]}
  # kitchen
  - {id: table_2, category: table, attributes: [white], pos: [8.5, 3.8], size: [1.0, 0.7, 0.75]}
  - {id: chair_3, category: chair, attributes: [green], pos: [8.5, 3.0], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: chair_4, category: chair, attributes: [black], pos: [6.5, 4.4], yaw: 0, size: [0.45, 0.45, 0.9]}
  - {id: box_3, category: box, attributes: [red], pos: [8.8, 1.2], size: [0.35, 0.35, 0.35]}
  - {id: box_4, category: box, attributes: [yellow], on_top_of: table_2, pos: [8.6, 3.85], size: [0.2, 0.2, 0.15]}
  - {id: shelf_1, category: shelf, attributes: [wooden], pos: [9.7, 1.6], yaw: 180, size: [0.4, 1.0, 1.6]}
