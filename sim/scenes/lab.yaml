# lab: a large laboratory with a window wall (north), benches, stools and carts,
# boxes of several colours; a storeroom and an office nook to the east.
# Units: metres; yaw and the third start value in DEGREES.
name: lab
description: laboratory with benches, stools, carts, coloured boxes and a window wall
start: [1.0, 1.0, 45]
rooms:
  - {name: lab, rect: [0, 0, 12, 8]}
  - {name: storeroom, rect: [12, 0, 16, 5]}
  - {name: office_nook, rect: [12, 5, 16, 8]}
walls:
  - {id: wall_south, from: [0, 0], to: [16, 0]}
  - {id: wall_east, from: [16, 0], to: [16, 8]}
  - {id: wall_north, from: [16, 8], to: [0, 8]}
  - {id: wall_west, from: [0, 8], to: [0, 0]}
  - {id: wall_lab_e, from: [12, 0], to: [12, 8]}
  - {id: wall_store_n, from: [12, 5], to: [16, 5]}
doors:
  - {id: door_1, pos: [12, 2.5], width: 1.0, attributes: [gray, metal]}
  - {id: door_2, pos: [12, 6.5], attributes: [wooden, brown]}
windows:
  - {id: window_1, pos: [2, 8], width: 1.8, sill: 0.9}
  - {id: window_2, pos: [5, 8], width: 1.8, sill: 0.9}
  - {id: window_3, pos: [8, 8], width: 1.8, sill: 0.9}
  - {id: window_4, pos: [11, 8], width: 1.4, sill: 0.9}
  - {id: window_5, pos: [16, 1.3], width: 1.0}
objects:
  # benches: two by the window wall, two in the middle
  - {id: bench_1, category: bench, attributes: [white], pos: [3.0, 6.9], size: [2.4, 0.8, 0.9]}
  - {id: bench_2, category: bench, attributes: [gray, metal], pos: [3.0, 3.5], size: [2.4, 0.8, 0.9]}
  - {id: bench_3, category: bench, attributes: [wooden], pos: [8.5, 3.5], size: [2.4, 0.8, 0.9]}
  - {id: bench_4, category: bench, attributes: [white], pos: [8.5, 6.9], size: [2.4, 0.8, 0.9]}
  - {id: stool_1, category: stool, attributes: [red], pos: [2.4, 2.75], size: [0.35, 0.35, 0.65]}
  - {id: stool_2, category: stool, attributes: [blue], pos: [3.6, 2.75], size: [0.35, 0.35, 0.65]}
  - {id: stool_3, category: stool, attributes: [black], pos: [8.5, 2.75], size: [0.35, 0.35, 0.65]}
  - {id: stool_4, category: stool, attributes: [green], pos: [2.5, 6.1], size: [0.35, 0.35, 0.65]}
  - {id: stool_5, category: stool, attributes: [yellow], pos: [8.0, 6.1], size: [0.35, 0.35, 0.65]}
  - {id: cart_1, category: cart, attributes: [gray, metal], pos: [6.0, 1.0], size: [0.8, 0.5, 0.9]}
  - {id: cart_2, category: cart, attributes: [blue], pos: [11.0, 1.2], yaw: 90, size: [0.8, 0.5, 0.9]}
  - {id: box_1, category: box, attributes: [red], on_top_of: bench_2, pos: [2.5, 3.5], size: [0.25, 0.25, 0.2]}
  - {id: box_2, category: box, attributes: [blue], on_top_of: bench_2, pos: [3.5, 3.5], size: [0.25, 0.25, 0.2]}
  - {id: box_3, category: box, attributes: [green], on_top_of: bench_3, pos: [8.0, 3.5], size: [0.3, 0.3, 0.25]}
  - {id: box_4, category: box, attributes: [yellow], pos: [5.8, 5.2], size: [0.45, 0.45, 0.45]}
  - {id: box_5, category: box, attributes: [orange], on_top_of: cart_1, pos: [6.0, 1.0], size: [0.3, 0.3, 0.2]}
  - {id: box_6, category: box, attributes: [purple], on_top_of: bench_1, pos: [3.5, 6.9], size: [0.25, 0.25, 0.25]}
  - {id: monitor_1, category: monitor, attributes: [black], on_top_of: bench_4, pos: [8.5, 7.1], size: [0.5, 0.06, 0.35]}
  - {id: laptop_1, category: laptop, attributes: [gray], on_top_of: bench_3, pos: [9.2, 3.5], size: [0.35, 0.25, 0.03]}
  - {id: sink_1, category: sink, attributes: [white, metal], pos: [0.35, 5.0], size: [0.6, 0.8, 0.9]}
  - {id: cabinet_1, category: cabinet, attributes: [gray, metal], pos: [11.6, 7.55], size: [0.6, 0.6, 1.2]}
  - {id: plant_1, category: plant, attributes: [green], pos: [0.4, 7.6], size: [0.4, 0.4, 1.1]}
  # storeroom
  - {id: shelf_1, category: shelf, attributes: [gray, metal], pos: [15.75, 3.5], yaw: 180, size: [0.4, 1.6, 1.8]}
  - {id: box_7, category: box, attributes: [red], pos: [15.0, 0.8], size: [0.4, 0.4, 0.4]}
  - {id: box_8, category: box, attributes: [brown, cardboard], pos: [13.9, 0.8], size: [0.5, 0.5, 0.5]}
  # office nook
  - {id: desk_1, category: desk, attributes: [wooden], pos: [14.0, 7.55], size: [1.4, 0.7, 0.75]}
  - {id: chair_1, category: chair, attributes: [black], pos: [14.0, 6.75], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: plant_2, category: plant, attributes: [green], pos: [15.6, 5.4], size: [0.4, 0.4, 1.1]}
