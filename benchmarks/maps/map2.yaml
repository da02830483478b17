# Map2 of the paper's Table I: 20 m x 15 m = 300 m^2 footprint.
#
# A long, double-loaded corridor running the whole width of the building, with a spur corridor to the north.
# Every corridor ends blind: the main corridor runs on 2.4 m and more past its last doors at both ends, the spur
# 1.9 m past its last doors.
#
# What it tests:
#   - a long corridor with dead ends: a robot that chases corridor frontiers walks to each blind end and back;
#     the road map is a tree (no loop);
#   - corridors meeting without a door (the spur opens onto the main corridor: two connection regions sharing an
#     edge);
#   - an L-shaped room (the lab, two overlapping rects) and a large open-plan office reached only from the spur,
#     with two columns in it (obstacles);
#   - rooms of different depths on the two sides of the corridor.
#
# Walls: 0.2 m outer, 0.15 m inner. Doors 0.9 m. Main corridor 2.0 m, spur 1.8 m. Coordinates in metres, origin at
# the south-west outer corner; rects are [x0, y0, x1, y1].
name: map2
description: "Long double-loaded corridor with dead ends at both ends and a blind spur corridor (300 m^2)"
outline: [0.0, 0.0, 20.0, 15.0]
start: [1.6, 6.0, 0.0]           # near the west dead end of the main corridor, facing east

regions:
  - {id: 1, name: main_corridor, type: corridor, rects: [[0.2, 5.0, 19.8, 7.0]]}
  - {id: 2, name: north_corridor, type: corridor, rects: [[9.0, 7.0, 10.8, 14.8]]}

  # South side of the main corridor.
  - {id: 3, name: office_s1, type: room, rects: [[0.2, 0.2, 4.2, 4.85]]}
  - {id: 4, name: office_s2, type: room, rects: [[4.35, 0.2, 8.0, 4.85]]}
  - {id: 5, name: office_s3, type: room, rects: [[8.15, 0.2, 11.8, 4.85]]}
  - {id: 6, name: office_s4, type: room, rects: [[11.95, 0.2, 15.6, 4.85]]}
  - {id: 7, name: office_s5, type: room, rects: [[15.75, 0.2, 19.8, 4.85]]}

  # North-west quarter, west of the spur.
  - {id: 8, name: office_n1, type: room, rects: [[0.2, 7.15, 4.4, 11.0]]}
  - {id: 9, name: office_n2, type: room, rects: [[4.55, 7.15, 8.85, 11.0]]}
  - {id: 10, name: open_office, type: room, rects: [[0.2, 11.15, 8.85, 14.8]]}

  # North-east quarter, east of the spur.
  - {id: 11, name: office_n3, type: room, rects: [[10.95, 7.15, 15.85, 11.0]]}
  - id: 12
    name: lab
    type: room
    rects:
      - [10.95, 11.15, 19.8, 14.8]   # north wing of the L
      - [16.0, 7.15, 19.8, 14.8]     # east wing of the L, down to the main corridor

doors:
  # South offices onto the main corridor (wall y 4.85 .. 5.00).
  - {rect: [2.9, 4.85, 3.8, 5.0], region: 3}
  - {rect: [6.6, 4.85, 7.5, 5.0], region: 4}
  - {rect: [8.6, 4.85, 9.5, 5.0], region: 5}
  - {rect: [12.4, 4.85, 13.3, 5.0], region: 6}
  - {rect: [16.3, 4.85, 17.2, 5.0], region: 7}
  # North side of the main corridor (wall y 7.00 .. 7.15).
  - {rect: [3.0, 7.0, 3.9, 7.15], region: 8}
  - {rect: [14.5, 7.0, 15.4, 7.15], region: 11}
  - {rect: [16.5, 7.0, 17.4, 7.15], region: 12}
  # Along the spur (walls x 8.85 .. 9.00 and 10.80 .. 10.95).
  - {rect: [8.85, 9.6, 9.0, 10.5], region: 9}
  - {rect: [8.85, 12.0, 9.0, 12.9], region: 10}
  - {rect: [10.8, 12.0, 10.95, 12.9], region: 12}

obstacles:
  # Two columns (0.4 m square) in the open-plan office.
  - [2.8, 12.8, 3.2, 13.2]
  - [5.8, 12.8, 6.2, 13.2]
