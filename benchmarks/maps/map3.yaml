# Map3 of the paper's Table I: 20 m x 16 m = 320 m^2 footprint.
#
# A cellular office floor: two parallel corridors joined in the middle by a cross corridor (an H), fourteen small
# single offices (7.8 - 9.6 m^2) along the south and north facades and a middle block of larger rooms between the
# corridors.
#
# What it tests:
#   - many small rooms (21 rooms in all): the room-first decision (a TSP over room targets) has many targets, and
#     each office is seen almost entirely from its door;
#   - four corridor dead ends (both ends of both long corridors) and no loop through the corridors; the meeting
#     room (doors onto the north and the cross corridor) and the kitchen (door onto the cross corridor only) vary
#     the access;
#   - three corridor regions opening onto each other without doors.
#
# Walls: 0.2 m outer, 0.15 m inner. Doors 0.9 m. Long corridors 1.6 m, cross corridor 1.8 m. Coordinates in metres,
# origin at the south-west outer corner; rects are [x0, y0, x1, y1].
name: map3
description: "H-shaped corridors with many small offices: 21 rooms (320 m^2)"
outline: [0.0, 0.0, 20.0, 16.0]
start: [10.0, 8.0, 1.5708]       # middle of the cross corridor, facing north

regions:
  - {id: 1, name: corridor_south, type: corridor, rects: [[0.2, 3.35, 19.8, 4.95]]}
  - {id: 2, name: corridor_north, type: corridor, rects: [[0.2, 11.05, 19.8, 12.65]]}
  - {id: 3, name: cross_corridor, type: corridor, rects: [[9.1, 4.95, 10.9, 11.05]]}

  # South facade: seven single offices.
  - {id: 4, name: office_s1, type: room, rects: [[0.2, 0.2, 2.8, 3.2]]}
  - {id: 5, name: office_s2, type: room, rects: [[2.95, 0.2, 5.55, 3.2]]}
  - {id: 6, name: office_s3, type: room, rects: [[5.7, 0.2, 8.3, 3.2]]}
  - {id: 7, name: office_s4, type: room, rects: [[8.45, 0.2, 11.05, 3.2]]}
  - {id: 8, name: office_s5, type: room, rects: [[11.2, 0.2, 13.8, 3.2]]}
  - {id: 9, name: office_s6, type: room, rects: [[13.95, 0.2, 16.55, 3.2]]}
  - {id: 10, name: office_s7, type: room, rects: [[16.7, 0.2, 19.8, 3.2]]}

  # North facade: seven single offices.
  - {id: 11, name: office_n1, type: room, rects: [[0.2, 12.8, 3.3, 15.8]]}
  - {id: 12, name: office_n2, type: room, rects: [[3.45, 12.8, 6.05, 15.8]]}
  - {id: 13, name: office_n3, type: room, rects: [[6.2, 12.8, 8.8, 15.8]]}
  - {id: 14, name: office_n4, type: room, rects: [[8.95, 12.8, 11.55, 15.8]]}
  - {id: 15, name: office_n5, type: room, rects: [[11.7, 12.8, 14.3, 15.8]]}
  - {id: 16, name: office_n6, type: room, rects: [[14.45, 12.8, 17.05, 15.8]]}
  - {id: 17, name: office_n7, type: room, rects: [[17.2, 12.8, 19.8, 15.8]]}

  # Middle block, west of the cross corridor.
  - {id: 18, name: office_m1, type: room, rects: [[0.2, 5.1, 4.5, 7.9]]}
  - {id: 19, name: office_m2, type: room, rects: [[4.65, 5.1, 8.95, 7.9]]}
  - {id: 20, name: meeting, type: room, rects: [[0.2, 8.05, 8.95, 10.9]]}

  # Middle block, east of the cross corridor.
  - {id: 21, name: kitchen, type: room, rects: [[11.05, 5.1, 15.0, 7.9]]}
  - {id: 22, name: restrooms, type: room, rects: [[15.15, 5.1, 19.8, 7.9]]}
  - {id: 23, name: office_m3, type: room, rects: [[11.05, 8.05, 15.4, 10.9]]}
  - {id: 24, name: office_m4, type: room, rects: [[15.55, 8.05, 19.8, 10.9]]}

doors:
  # South offices onto the south corridor (wall y 3.20 .. 3.35).
  - {rect: [1.6, 3.2, 2.5, 3.35], region: 4}
  - {rect: [4.35, 3.2, 5.25, 3.35], region: 5}
  - {rect: [7.1, 3.2, 8.0, 3.35], region: 6}
  - {rect: [9.85, 3.2, 10.75, 3.35], region: 7}
  - {rect: [12.6, 3.2, 13.5, 3.35], region: 8}
  - {rect: [15.35, 3.2, 16.25, 3.35], region: 9}
  - {rect: [18.6, 3.2, 19.5, 3.35], region: 10}
  # North offices onto the north corridor (wall y 12.65 .. 12.80).
  - {rect: [0.5, 12.65, 1.4, 12.8], region: 11}
  - {rect: [3.75, 12.65, 4.65, 12.8], region: 12}
  - {rect: [6.5, 12.65, 7.4, 12.8], region: 13}
  - {rect: [9.25, 12.65, 10.15, 12.8], region: 14}
  - {rect: [12.0, 12.65, 12.9, 12.8], region: 15}
  - {rect: [14.75, 12.65, 15.65, 12.8], region: 16}
  - {rect: [17.5, 12.65, 18.4, 12.8], region: 17}
  # Middle block: lower rooms onto the south corridor (wall y 4.95 .. 5.10), upper ones onto the north corridor
  # (wall y 10.90 .. 11.05), three onto the cross corridor (walls x 8.95 .. 9.10 and 10.90 .. 11.05).
  - {rect: [3.3, 4.95, 4.2, 5.1], region: 18}
  - {rect: [7.7, 4.95, 8.6, 5.1], region: 19}
  - {rect: [1.0, 10.9, 1.9, 11.05], region: 20}
  - {rect: [8.95, 9.2, 9.1, 10.1], region: 20}
  - {rect: [10.9, 6.0, 11.05, 6.9], region: 21}
  - {rect: [16.0, 4.95, 16.9, 5.1], region: 22}
  - {rect: [11.5, 10.9, 12.4, 11.05], region: 23}
  - {rect: [18.5, 10.9, 19.4, 11.05], region: 24}
