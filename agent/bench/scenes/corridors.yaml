# corridors: route-direction bench world (TEN issue H). A 19.5 m east-west hallway (y 4..6) with
# 2 m wide, 4 m deep dead-end branches: north at x 3.5-5.5, 8.5-10.5, 13.5-15.5; south at x 6-8, 11-13, 16-18.
# Kept within 20 m of the start: the TEN's map is 40 m square around the first pose.
# Units: metres; the third start value in DEGREES.
name: corridors
description: a hallway with three dead-end branches on each side (route-direction
  bench)
start: [1.0, 5.0, 0]
rooms:
- name: hallway
  rect: [0, 4, 19.5, 6]
- name: north_branch_1
  rect: [3.5, 6, 5.5, 10]
- name: north_branch_2
  rect: [8.5, 6, 10.5, 10]
- name: north_branch_3
  rect: [13.5, 6, 15.5, 10]
- name: south_branch_1
  rect: [6.0, 0, 8.0, 4]
- name: south_branch_2
  rect: [11.0, 0, 13.0, 4]
- name: south_branch_3
  rect: [16.0, 0, 18.0, 4]
walls:
- id: wall_1
  from: [0.0, 6]
  to: [3.5, 6]
- id: wall_2
  from: [5.5, 6]
  to: [8.5, 6]
- id: wall_3
  from: [10.5, 6]
  to: [13.5, 6]
- id: wall_4
  from: [15.5, 6]
  to: [19.5, 6]
- id: wall_5
  from: [0.0, 4]
  to: [6.0, 4]
- id: wall_6
  from: [8.0, 4]
  to: [11.0, 4]
- id: wall_7
  from: [13.0, 4]
  to: [16.0, 4]
- id: wall_8
  from: [18.0, 4]
  to: [19.5, 4]
- id: wall_9
  from: [0, 4]
  to: [0, 6]
- id: wall_10
  from: [19.5, 4]
  to: [19.5, 6]
- id: wall_11
  from: [3.5, 6]
  to: [3.5, 10]
- id: wall_12
  from: [5.5, 6]
  to: [5.5, 10]
- id: wall_13
  from: [3.5, 10]
  to: [5.5, 10]
- id: wall_14
  from: [8.5, 6]
  to: [8.5, 10]
- id: wall_15
  from: [10.5, 6]
  to: [10.5, 10]
- id: wall_16
  from: [8.5, 10]
  to: [10.5, 10]
- id: wall_17
  from: [13.5, 6]
  to: [13.5, 10]
- id: wall_18
  from: [15.5, 6]
  to: [15.5, 10]
- id: wall_19
  from: [13.5, 10]
  to: [15.5, 10]
- id: wall_20
  from: [6.0, 4]
  to: [6.0, 0]
- id: wall_21
  from: [8.0, 4]
  to: [8.0, 0]
- id: wall_22
  from: [6.0, 0]
  to: [8.0, 0]
- id: wall_23
  from: [11.0, 4]
  to: [11.0, 0]
- id: wall_24
  from: [13.0, 4]
  to: [13.0, 0]
- id: wall_25
  from: [11.0, 0]
  to: [13.0, 0]
- id: wall_26
  from: [16.0, 4]
  to: [16.0, 0]
- id: wall_27
  from: [18.0, 4]
  to: [18.0, 0]
- id: wall_28
  from: [16.0, 0]
  to: [18.0, 0]
objects:
- id: plant_1
  category: plant
  attributes: [green]
  pos: [0.4, 4.4]
  size: [0.4, 0.4, 1.0]
