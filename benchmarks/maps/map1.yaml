# Map1 of the paper's Table I: 15 m x 15 m = 225 m^2 footprint.
#
# A floor built around a ring corridor. Offices line the south and north facades; the corridor runs round a
# central block of three rooms, along the west and east facades.
#
# What it tests:
#   - a corridor loop: the robot can reach most doors two ways round, so an exploration strategy that ignores
#     the loop walks back and forth; the road map gets a cycle;
#   - rooms on both sides of the corridor, and rooms inside the loop;
#   - rooms with two doors: the conference room (both onto the north corridor) and the library (one onto each side
#     of the loop, a short cut through a room).
#
# Walls: 0.2 m outer, 0.15 m inner. Doors 0.9 m. Corridor 1.8 m wide. All coordinates in metres, origin at the
# south-west outer corner; rects are [x0, y0, x1, y1].
name: map1
description: "Ring corridor around a central block of rooms, offices on the north and south facades (225 m^2)"
outline: [0.0, 0.0, 15.0, 15.0]
start: [7.5, 4.65, 0.0]          # middle of the south corridor, facing east

regions:
  - id: 1
    name: ring_corridor
    type: corridor
    rects:
      - [0.2, 3.75, 14.8, 5.55]    # south leg
      - [0.2, 9.45, 14.8, 11.25]   # north leg
      - [0.2, 3.75, 2.0, 11.25]    # west leg
      - [13.0, 3.75, 14.8, 11.25]  # east leg

  # South facade.
  - {id: 2, name: office_s1, type: room, rects: [[0.2, 0.2, 4.0, 3.6]]}
  - {id: 3, name: office_s2, type: room, rects: [[4.15, 0.2, 7.4, 3.6]]}
  - {id: 4, name: office_s3, type: room, rects: [[7.55, 0.2, 10.8, 3.6]]}
  - {id: 5, name: lab, type: room, rects: [[10.95, 0.2, 14.8, 3.6]]}

  # North facade.
  - {id: 6, name: conference, type: room, rects: [[0.2, 11.4, 5.6, 14.8]]}
  - {id: 7, name: office_n1, type: room, rects: [[5.75, 11.4, 9.0, 14.8]]}
  - {id: 8, name: office_n2, type: room, rects: [[9.15, 11.4, 11.9, 14.8]]}
  - {id: 9, name: kitchen, type: room, rects: [[12.05, 11.4, 14.8, 14.8]]}

  # Central block, inside the loop.
  - {id: 10, name: meeting, type: room, rects: [[2.15, 5.7, 5.6, 9.3]]}
  - {id: 11, name: copy_room, type: room, rects: [[5.75, 5.7, 8.0, 9.3]]}
  - {id: 12, name: library, type: room, rects: [[8.15, 5.7, 12.85, 9.3]]}

doors:
  # South offices onto the south leg (wall y 3.60 .. 3.75).
  - {rect: [2.7, 3.6, 3.6, 3.75], region: 2}
  - {rect: [5.3, 3.6, 6.2, 3.75], region: 3}
  - {rect: [8.2, 3.6, 9.1, 3.75], region: 4}
  - {rect: [12.0, 3.6, 12.9, 3.75], region: 5}
  # North offices onto the north leg (wall y 11.25 .. 11.40).
  - {rect: [1.0, 11.25, 1.9, 11.4], region: 6}
  - {rect: [4.2, 11.25, 5.1, 11.4], region: 6}
  - {rect: [6.2, 11.25, 7.1, 11.4], region: 7}
  - {rect: [10.4, 11.25, 11.3, 11.4], region: 8}
  - {rect: [12.6, 11.25, 13.5, 11.4], region: 9}
  # Central block: meeting and library onto the south leg, copy room and library onto the north leg.
  - {rect: [3.2, 5.55, 4.1, 5.7], region: 10}
  - {rect: [9.0, 5.55, 9.9, 5.7], region: 12}
  - {rect: [6.4, 9.3, 7.3, 9.45], region: 11}
  - {rect: [11.5, 9.3, 12.4, 9.45], region: 12}
