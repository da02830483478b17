# Map4 of the paper's Table I: 20 m x 13 m = 260 m^2 footprint.
#
# Two wings. The west wing is an office corridor with three rooms on each side. The east wing holds no rooms at
# all: an entrance lobby (a hall the whole depth of the building), the entrance vestibule, a blind service corridor
# and two stair halls behind fire doors.
#
# What it tests:
#   - the paper's "Case 2": once the west rooms are explored, only connections (corridors and halls) have frontiers,
#     and the target is chosen by information gain against path length; the east wing is about 100 m^2 of connected
#     connection regions with no room attached;
#   - halls: connection regions wider than a corridor (type hall) and connections behind doors;
#   - a large open area (the lobby, 5 m x 10.6 m) where the laser sees far and the road map is dense; four
#     columns and a reception desk in it cast laser shadows (obstacles);
#   - a blind corridor (the service corridor ends at the east facade).
#
# Walls: 0.2 m outer, 0.15 m inner. Doors 0.9 m. Corridors 1.8 - 2.0 m. Coordinates in metres, origin at the
# south-west outer corner; rects are [x0, y0, x1, y1].
name: map4
description: "Office wing and a connection-only east wing: lobby, vestibule, service corridor, stair halls (260 m^2)"
outline: [0.0, 0.0, 20.0, 13.0]
start: [1.8, 6.3, 0.0]           # west end of the office corridor, facing east

regions:
  # West wing.
  - {id: 1, name: office_corridor, type: corridor, rects: [[0.2, 5.4, 12.0, 7.2]]}
  - {id: 2, name: office_s1, type: room, rects: [[0.2, 0.2, 4.0, 5.25]]}
  - {id: 3, name: office_s2, type: room, rects: [[4.15, 0.2, 8.0, 5.25]]}
  - {id: 4, name: office_s3, type: room, rects: [[8.15, 0.2, 11.85, 5.25]]}
  - {id: 5, name: office_n1, type: room, rects: [[0.2, 7.35, 3.8, 12.8]]}
  - {id: 6, name: office_n2, type: room, rects: [[3.95, 7.35, 7.9, 12.8]]}
  - {id: 7, name: office_n3, type: room, rects: [[8.05, 7.35, 11.85, 12.8]]}

  # East wing: connections only.
  - {id: 8, name: lobby, type: hall, rects: [[12.0, 2.2, 17.0, 12.8]]}
  - {id: 9, name: vestibule, type: corridor, rects: [[12.0, 0.2, 17.0, 2.2]]}
  - {id: 10, name: service_corridor, type: corridor, rects: [[17.0, 5.4, 19.8, 7.2]]}
  - {id: 11, name: stair_south, type: hall, rects: [[17.15, 0.2, 19.8, 5.25]]}
  - {id: 12, name: stair_north, type: hall, rects: [[17.15, 7.35, 19.8, 12.8]]}

doors:
  # Offices onto the office corridor (walls y 5.25 .. 5.40 and 7.20 .. 7.35).
  - {rect: [2.6, 5.25, 3.5, 5.4], region: 2}
  - {rect: [6.6, 5.25, 7.5, 5.4], region: 3}
  - {rect: [10.6, 5.25, 11.5, 5.4], region: 4}
  - {rect: [2.6, 7.2, 3.5, 7.35], region: 5}
  - {rect: [4.4, 7.2, 5.3, 7.35], region: 6}
  - {rect: [10.6, 7.2, 11.5, 7.35], region: 7}
  # Fire doors from the service corridor into the stair halls.
  - {rect: [18.0, 5.25, 18.9, 5.4], region: 10}
  - {rect: [18.0, 7.2, 18.9, 7.35], region: 10}

obstacles:
  # Lobby: four columns (0.4 m square) and the reception desk facing the vestibule.
  - [13.3, 4.8, 13.7, 5.2]
  - [15.3, 4.8, 15.7, 5.2]
  - [13.3, 9.8, 13.7, 10.2]
  - [15.3, 9.8, 15.7, 10.2]
  - [13.5, 3.0, 15.5, 3.6]
