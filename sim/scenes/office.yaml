# office: a long east-west hallway with a T to the left (north branch that bends
# east at an elbow into a dead end), a T to the right (south branch, dead end) and
# six rooms behind doors. Units: metres; yaw and the third start value in DEGREES.
name: office
description: office floor with hallway, T-intersections, an elbow, dead ends and six rooms
start: [1.0, 5.0, 0]
rooms:
  - {name: hallway, polygon: [[0, 4], [14, 4], [14, -1], [16, -1], [16, 4], [22, 4], [22, 6], [10, 6], [10, 10], [16, 10], [16, 12], [8, 12], [8, 6], [0, 6]]}
  - {name: office_a, rect: [0, -1, 7, 4]}
  - {name: conference_room, rect: [7, -1, 14, 4]}
  - {name: office_b, rect: [16, -1, 22, 4]}
  - {name: lounge, rect: [0, 6, 8, 12]}
  - {name: meeting_room, rect: [10, 6, 22, 10]}
  - {name: storage_room, rect: [16, 10, 22, 14]}
walls:
  - {id: wall_west, from: [0, -1], to: [0, 12]}
  - {id: wall_east, from: [22, -1], to: [22, 14]}
  - {id: wall_south, from: [0, -1], to: [22, -1]}
  - {id: wall_hall_s1, from: [0, 4], to: [14, 4]}
  - {id: wall_hall_s2, from: [16, 4], to: [22, 4]}
  - {id: wall_hall_n1, from: [0, 6], to: [8, 6]}
  - {id: wall_hall_n2, from: [10, 6], to: [22, 6]}
  - {id: wall_office_a_e, from: [7, -1], to: [7, 4]}
  - {id: wall_branch_s_w, from: [14, -1], to: [14, 4]}
  - {id: wall_branch_s_e, from: [16, -1], to: [16, 4]}
  - {id: wall_lounge_n, from: [0, 12], to: [8, 12]}
  - {id: wall_branch_n_w, from: [8, 6], to: [8, 12]}
  - {id: wall_branch_n_e, from: [10, 6], to: [10, 10]}
  - {id: wall_elbow_n, from: [8, 12], to: [16, 12]}
  - {id: wall_meeting_n, from: [10, 10], to: [22, 10]}
  - {id: wall_storage_w, from: [16, 10], to: [16, 14]}
  - {id: wall_storage_n, from: [16, 14], to: [22, 14]}
doors:
  - {id: door_1, pos: [3.5, 4], attributes: [wooden, brown]}
  - {id: door_2, pos: [10.5, 4], attributes: [wooden, brown]}
  - {id: door_3, pos: [16, 1.5], attributes: [white]}
  - {id: door_4, pos: [4, 6], attributes: [wooden, brown]}
  - {id: door_5, pos: [13, 6], attributes: [white]}
  - {id: door_6, pos: [19, 10], attributes: [gray, metal]}
windows:
  - {id: window_1, pos: [2.0, -1], width: 1.4}
  - {id: window_2, pos: [10.5, -1], width: 2.0}
  - {id: window_3, pos: [22, 1.5], width: 1.4}
  - {id: window_4, pos: [6.5, 12], width: 1.4}
  - {id: window_5, pos: [0, 9.0], width: 1.6}
  - {id: window_6, pos: [22, 8], width: 1.6}
  - {id: window_7, pos: [19, 14], width: 1.4}
objects:
  # office_a
  - {id: desk_1, category: desk, attributes: [wooden, brown], pos: [2.0, -0.4], size: [1.4, 0.7, 0.75]}
  - {id: chair_1, category: chair, attributes: [black], pos: [2.0, 0.4], yaw: -90, size: [0.45, 0.45, 0.9]}
  - {id: monitor_1, category: monitor, attributes: [black], on_top_of: desk_1, pos: [2.0, -0.55], size: [0.5, 0.06, 0.35]}
  - {id: plant_1, category: plant, attributes: [green], pos: [6.5, -0.5], size: [0.4, 0.4, 1.1]}
  - {id: shelf_1, category: shelf, attributes: [wooden], pos: [0.3, 2.0], size: [0.4, 1.2, 1.8]}
  - {id: box_2, category: box, attributes: [brown, cardboard], pos: [5.5, 3.0], size: [0.5, 0.4, 0.4]}
  # conference room
  - {id: table_1, category: table, attributes: [white], pos: [10.5, 1.5], size: [2.4, 1.1, 0.75]}
  - {id: chair_2, category: chair, attributes: [red], pos: [9.6, 0.5], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: chair_3, category: chair, attributes: [blue], pos: [11.4, 0.5], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: chair_4, category: chair, attributes: [black], pos: [10.5, 2.5], yaw: -90, size: [0.45, 0.45, 0.9]}
  - {id: box_1, category: box, attributes: [red], on_top_of: table_1, pos: [10.0, 1.5], size: [0.25, 0.25, 0.2]}
  - {id: laptop_1, category: laptop, attributes: [gray, metal], on_top_of: table_1, pos: [11.1, 1.6], size: [0.35, 0.25, 0.03]}
  - {id: plant_2, category: plant, attributes: [green], pos: [13.5, -0.5], size: [0.4, 0.4, 1.1]}
  # office_b (door from the south branch)
  - {id: desk_2, category: desk, attributes: [white, metal], pos: [20.5, 3.3], size: [1.4, 0.7, 0.75]}
  - {id: chair_5, category: chair, attributes: [green], pos: [20.5, 2.5], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: box_3, category: box, attributes: [blue], on_top_of: desk_2, pos: [20.1, 3.3], size: [0.25, 0.25, 0.2]}
  - {id: cabinet_1, category: cabinet, attributes: [gray, metal], pos: [21.6, 0.0], size: [0.5, 0.8, 1.0]}
  # lounge
  - {id: sofa_1, category: sofa, attributes: [red, leather], pos: [4.0, 11.45], yaw: -90, size: [0.9, 2.0, 0.85]}
  - {id: sofa_2, category: sofa, attributes: [blue, fabric], pos: [0.55, 7.6], size: [0.9, 1.8, 0.85]}
  - {id: table_2, category: table, attributes: [wooden], pos: [2.2, 9.0], size: [1.0, 0.6, 0.45]}
  - {id: box_4, category: box, attributes: [yellow], on_top_of: table_2, pos: [2.0, 9.0], size: [0.2, 0.2, 0.15]}
  - {id: plant_3, category: plant, attributes: [green], pos: [7.5, 11.5], size: [0.4, 0.4, 1.1]}
  - {id: fridge_1, category: fridge, attributes: [white], pos: [7.55, 6.55], size: [0.7, 0.7, 1.8]}
  - {id: counter_1, category: counter, attributes: [gray], pos: [7.6, 8.5], yaw: 180, size: [0.6, 1.6, 0.9]}
  # meeting room
  - {id: table_3, category: table, attributes: [wooden], pos: [16.0, 8.0], size: [2.0, 1.0, 0.75]}
  - {id: chair_6, category: chair, attributes: [red], pos: [15.3, 7.05], yaw: 90, size: [0.45, 0.45, 0.9]}
  - {id: chair_7, category: chair, attributes: [green], pos: [16.7, 8.95], yaw: -90, size: [0.45, 0.45, 0.9]}
  - {id: whiteboard_1, category: whiteboard, attributes: [white], pos: [10.1, 8.0, 0.9], size: [0.06, 1.6, 1.0]}
  - {id: box_5, category: box, attributes: [green], pos: [12.0, 9.3], size: [0.4, 0.4, 0.4]}
  - {id: plant_4, category: plant, attributes: [green], pos: [21.5, 6.5], size: [0.4, 0.4, 1.1]}
  # storage room
  - {id: shelf_2, category: shelf, attributes: [gray, metal], pos: [21.7, 12.3], yaw: 180, size: [0.4, 1.6, 1.8]}
  - {id: shelf_3, category: shelf, attributes: [wooden], pos: [17.6, 13.7], yaw: -90, size: [0.4, 1.4, 1.8]}
  - {id: box_6, category: box, attributes: [orange], pos: [19.0, 12.2], size: [0.4, 0.4, 0.4]}
  - {id: box_7, category: box, attributes: [blue], pos: [20.0, 12.8], size: [0.4, 0.4, 0.3]}
  - {id: cart_1, category: cart, attributes: [gray, metal], pos: [17.3, 11.0], size: [0.8, 0.5, 0.9]}
  # hallway (the east end is a dead end)
  - {id: plant_5, category: plant, attributes: [green], pos: [21.6, 5.5], size: [0.4, 0.4, 1.1]}
