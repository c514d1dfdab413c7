# corridors: route-direction bench world (TEN issue H). A 26 m east-west hallway (y 4..6) with
# 2 m wide, 4 m deep dead-end branches: north at x 5-7, 11-13, 17-19; south at x 8-10, 14-16, 20-22.
# Units: metres; the third start value in DEGREES.
name: corridors
description: a long hallway with three dead-end branches on each side (route-direction
  bench)
start: [1.0, 5.0, 0]
rooms:
- name: hallway
  rect: [0, 4, 26.0, 6]
- name: north_branch_1
  rect: [5.0, 6, 7.0, 10]
- name: north_branch_2
  rect: [11.0, 6, 13.0, 10]
- name: north_branch_3
  rect: [17.0, 6, 19.0, 10]
- name: south_branch_1
  rect: [8.0, 0, 10.0, 4]
- name: south_branch_2
  rect: [14.0, 0, 16.0, 4]
- name: south_branch_3
  rect: [20.0, 0, 22.0, 4]
walls:
- id: wall_1
  from: [0.0, 6]
  to: [5.0, 6]
- id: wall_2
  from: [7.0, 6]
  to: [11.0, 6]
- id: wall_3
  from: [13.0, 6]
  to: [17.0, 6]
- id: wall_4
  from: [19.0, 6]
  to: [26.0, 6]
- id: wall_5
  from: [0.0, 4]
  to: [8.0, 4]
- id: wall_6
  from: [10.0, 4]
  to: [14.0, 4]
- id: wall_7
  from: [16.0, 4]
  to: [20.0, 4]
- id: wall_8
  from: [22.0, 4]
  to: [26.0, 4]
- id: wall_9
  from: [0, 4]
  to: [0, 6]
- id: wall_10
  from: [26.0, 4]
  to: [26.0, 6]
- id: wall_11
  from: [5.0, 6]
  to: [5.0, 10]
- id: wall_12
  from: [7.0, 6]
  to: [7.0, 10]
- id: wall_13
  from: [5.0, 10]
  to: [7.0, 10]
- id: wall_14
  from: [11.0, 6]
  to: [11.0, 10]
- id: wall_15
  from: [13.0, 6]
  to: [13.0, 10]
- id: wall_16
  from: [11.0, 10]
  to: [13.0, 10]
- id: wall_17
  from: [17.0, 6]
  to: [17.0, 10]
- id: wall_18
  from: [19.0, 6]
  to: [19.0, 10]
- id: wall_19
  from: [17.0, 10]
  to: [19.0, 10]
- id: wall_20
  from: [8.0, 4]
  to: [8.0, 0]
- id: wall_21
  from: [10.0, 4]
  to: [10.0, 0]
- id: wall_22
  from: [8.0, 0]
  to: [10.0, 0]
- id: wall_23
  from: [14.0, 4]
  to: [14.0, 0]
- id: wall_24
  from: [16.0, 4]
  to: [16.0, 0]
- id: wall_25
  from: [14.0, 0]
  to: [16.0, 0]
- id: wall_26
  from: [20.0, 4]
  to: [20.0, 0]
- id: wall_27
  from: [22.0, 4]
  to: [22.0, 0]
- id: wall_28
  from: [20.0, 0]
  to: [22.0, 0]
objects:
- id: plant_1
  category: plant
  attributes: [green]
  pos: [0.4, 4.4]
  size: [0.4, 0.4, 1.0]
