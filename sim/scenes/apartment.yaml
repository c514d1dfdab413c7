# apartment: hallway with a living room, kitchen, bedroom and bathroom off it.
# Units: metres; yaw and the third start value in DEGREES.
name: apartment
description: apartment with hallway, living room, kitchen, bedroom and bathroom
start: [0.8, 4.75, 0]
rooms:
  - {name: hallway, rect: [0, 4, 8, 5.5]}
  - {name: living_room, rect: [0, 5.5, 5, 10]}
  - {name: kitchen, rect: [5, 5.5, 8, 10]}
  - {name: bedroom, rect: [0, 0, 4.5, 4]}
  - {name: bathroom, rect: [4.5, 0, 8, 4]}
walls:
  - {id: wall_south, from: [0, 0], to: [8, 0]}
  - {id: wall_east, from: [8, 0], to: [8, 10]}
  - {id: wall_north, from: [8, 10], to: [0, 10]}
  - {id: wall_west, from: [0, 10], to: [0, 0]}
  - {id: wall_hall_n, from: [0, 5.5], to: [8, 5.5]}
  - {id: wall_hall_s, from: [0, 4], to: [8, 4]}
  - {id: wall_living_kitchen, from: [5, 5.5], to: [5, 10]}
  - {id: wall_bed_bath, from: [4.5, 0], to: [4.5, 4]}
doors:
  - {id: door_1, pos: [4.2, 5.5], attributes: [wooden, brown]}
  - {id: door_2, pos: [6.5, 5.5], attributes: [white]}
  - {id: door_3, pos: [2.2, 4], attributes: [wooden, brown]}
  - {id: door_4, pos: [5.0, 4], width: 0.8, attributes: [white]}
  - {id: door_5, pos: [5, 8.5], attributes: [wooden, brown]}
windows:
  - {id: window_1, pos: [0, 8], width: 1.4}
  - {id: window_2, pos: [2.5, 10], width: 1.8}
  - {id: window_3, pos: [6.5, 10], width: 1.2}
  - {id: window_4, pos: [0, 2], width: 1.2}
  - {id: window_5, pos: [2.2, 0], width: 1.2}
  - {id: window_6, pos: [6.5, 0], width: 0.8, sill: 1.2}
objects:
  # living room
  - {id: sofa_1, category: sofa, attributes: [gray, fabric], pos: [2.5, 9.45], yaw: -90, size: [0.9, 2.2, 0.85]}
  - {id: table_1, category: table, attributes: [wooden], pos: [2.5, 8.0], size: [1.1, 0.6, 0.45]}
  - {id: chair_1, category: chair, attributes: [red], pos: [0.7, 7.0], size: [0.5, 0.5, 0.9]}
  - {id: cabinet_1, category: cabinet, attributes: [black], pos: [1.6, 5.8], size: [1.4, 0.4, 0.5]}
  - {id: tv_1, category: tv, attributes: [black], on_top_of: cabinet_1, pos: [1.6, 5.8], size: [1.0, 0.08, 0.6]}
  - {id: plant_1, category: plant, attributes: [green], pos: [4.6, 9.6], size: [0.4, 0.4, 1.1]}
  - {id: box_1, category: box, attributes: [red], on_top_of: table_1, pos: [2.3, 8.0], size: [0.2, 0.2, 0.15]}
  - {id: book_1, category: book, attributes: [blue], on_top_of: table_1, pos: [2.8, 7.95], size: [0.22, 0.16, 0.04]}
  - {id: lamp_1, category: lamp, attributes: [white], pos: [0.4, 9.6], size: [0.35, 0.35, 1.5]}
  # kitchen
  - {id: counter_1, category: counter, attributes: [white, marble], pos: [7.65, 7.75], size: [0.6, 2.5, 0.9]}
  - {id: fridge_1, category: fridge, attributes: [gray, metal], pos: [6.0, 9.6], size: [0.7, 0.7, 1.8]}
  - {id: table_2, category: table, attributes: [wooden], pos: [6.3, 7.4], size: [1.0, 0.8, 0.75]}
  - {id: chair_2, category: chair, attributes: [brown, wooden], pos: [5.45, 7.2], size: [0.45, 0.45, 0.9]}
  - {id: chair_3, category: chair, attributes: [blue], pos: [6.3, 6.55], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: sink_1, category: sink, attributes: [white], pos: [7.3, 9.6], size: [0.6, 0.5, 0.9]}
  - {id: box_2, category: box, attributes: [green], on_top_of: counter_1, pos: [7.65, 7.0], size: [0.25, 0.25, 0.2]}
  - {id: cup_1, category: cup, attributes: [white, ceramic], on_top_of: table_2, pos: [6.1, 7.5], size: [0.08, 0.08, 0.1]}
  # bedroom
  - {id: bed_1, category: bed, attributes: [blue], pos: [1.07, 1.6], size: [2.0, 1.4, 0.6]}
  - {id: table_3, category: table, attributes: [white], pos: [0.35, 2.65], size: [0.5, 0.45, 0.5]}
  - {id: lamp_2, category: lamp, attributes: [yellow], on_top_of: table_3, pos: [0.35, 2.65], size: [0.2, 0.2, 0.4]}
  - {id: wardrobe_1, category: wardrobe, attributes: [wooden], pos: [3.9, 0.4], size: [1.0, 0.6, 2.0]}
  - {id: box_3, category: box, attributes: [yellow], pos: [3.6, 3.0], size: [0.4, 0.4, 0.4]}
  - {id: chair_4, category: chair, attributes: [white], pos: [3.8, 2.0], yaw: 180, size: [0.45, 0.45, 0.9]}
  - {id: plant_2, category: plant, attributes: [green], pos: [0.35, 3.6], size: [0.4, 0.4, 1.0]}
  # bathroom
  - {id: toilet_1, category: toilet, attributes: [white], pos: [7.6, 1.0], yaw: 180, size: [0.7, 0.45, 0.8]}
  - {id: sink_2, category: sink, attributes: [white], pos: [5.3, 0.35], yaw: 90, size: [0.5, 0.6, 0.9]}
  - {id: bathtub_1, category: bathtub, attributes: [white], pos: [6.9, 3.5], size: [1.6, 0.75, 0.55]}
  - {id: trash_can_1, category: trash_can, attributes: [gray], pos: [5.0, 2.0], size: [0.3, 0.3, 0.4]}
  # hallway
  - {id: shelf_1, category: shelf, attributes: [wooden], pos: [7.75, 4.75], yaw: 180, size: [0.3, 1.2, 1.5]}
