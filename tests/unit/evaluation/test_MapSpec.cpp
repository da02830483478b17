/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "srm/Exceptions.h"
#include "srm/evaluation/MapSpec.h"
#include "srm/evaluation/Render.h"

using namespace srm;
using namespace srm::evaluation;

namespace
{
    // A small office floor that passes the default rules: a 1.6 m corridor, two rooms on each side.
    //
    //   y 5.8  +----------------+----------------+
    //          |   north_west   |   north_east   |
    //   y 3.95 +--door----------+---------door---+
    //          |            corridor             |
    //   y 2.2  +--door----------+---------door---+
    //          |   south_west   |   south_east   |
    //   y 0.2  +----------------+----------------+
    //        x 0.2            4.9/5.05          9.8
    const std::string BASE = R"(
name: tiny
description: "four rooms on a corridor"
outline: [0, 0, 10, 6]
start: [1.0, 3.0]
regions:
  - {id: 1, name: corridor, type: corridor, rects: [[0.2, 2.2, 9.8, 3.8]]}
  - {id: 2, name: south_west, type: room, rects: [[0.2, 0.2, 4.9, 2.05]]}
  - {id: 3, name: south_east, type: room, rects: [[5.05, 0.2, 9.8, 2.05]]}
  - {id: 4, name: north_west, type: room, rects: [[0.2, 3.95, 4.9, 5.8]]}
  - {id: 5, name: north_east, type: room, rects: [[5.05, 3.95, 9.8, 5.8]]}
doors:
  - {rect: [1.0, 2.05, 1.9, 2.2], region: 2}
  - {rect: [8.0, 2.05, 8.9, 2.2]}
  - {rect: [1.0, 3.8, 1.9, 3.95], region: 1}
  - {rect: [8.0, 3.8, 8.9, 3.95], region: 5}
)";

    /** \brief BASE with one substring replaced (it must occur). */
    std::string variant(const std::string &from, const std::string &to)
    {
        std::string s = BASE;
        const auto pos = s.find(from);
        EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in BASE";
        if (pos != std::string::npos)
            s.replace(pos, from.size(), to);
        return s;
    }

    /** \brief Expect \a f to throw FileError whose message contains every one of \a parts. */
    void expectFileError(const std::function<void()> &f, std::initializer_list<std::string> parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no FileError thrown";
        }
        catch (const FileError &e)
        {
            const std::string what = e.what();
            for (const auto &p : parts)
                EXPECT_NE(what.find(p), std::string::npos) << "message '" << what << "' lacks '" << p << "'";
        }
        catch (const std::exception &e)
        {
            ADD_FAILURE() << "wrong exception: " << e.what();
        }
    }

    void expectParseError(const std::string &yaml, std::initializer_list<std::string> parts)
    {
        expectFileError([&] { parseMapSpec(yaml, "tiny.yaml"); }, parts);
    }

    // Two rooms side by side with a door in the 0.2 m wall between them, for exact cell counts.
    const std::string TWO_ROOMS = R"(
name: two_rooms
outline: [0, 0, 4, 2]
start: [1.0, 1.0]
regions:
  - {id: 1, name: a, type: room, rects: [[0.2, 0.2, 1.9, 1.8]]}
  - {id: 2, name: b, type: room, rects: [[2.1, 0.2, 3.8, 1.8]]}
doors:
  - {rect: [1.9, 0.5, 2.1, 1.4], region: 1}
)";

    MapSpecRules twoRoomRules()
    {
        MapSpecRules rules;
        rules.minRooms = 2;
        return rules;
    }

    std::size_t countValue(const std::vector<std::int8_t> &data, std::int8_t v)
    {
        return static_cast<std::size_t>(std::count(data.begin(), data.end(), v));
    }
}  // namespace

// ------------------------------------------------------------------------ parsing

TEST(MapSpec, ParsesValidSpec)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    EXPECT_EQ(spec.name, "tiny");
    EXPECT_EQ(spec.description, "four rooms on a corridor");
    EXPECT_EQ(spec.source, "tiny.yaml");
    EXPECT_DOUBLE_EQ(spec.outline.x1, 10.0);
    EXPECT_DOUBLE_EQ(spec.start.x, 1.0);
    EXPECT_DOUBLE_EQ(spec.start.yaw, 0.0);
    ASSERT_EQ(spec.regions.size(), 5u);
    EXPECT_EQ(spec.regions[0].kind, RegionKind::Corridor);
    EXPECT_EQ(spec.regions[0].type(), PlaceType::Connection);
    EXPECT_EQ(spec.regions[1].type(), PlaceType::Room);
    ASSERT_EQ(spec.doors.size(), 4u);
    EXPECT_NEAR(spec.doors[0].width, 0.9, 1e-9);
    EXPECT_EQ(spec.doors[0].connects[0], 2);  // bottom side first
    EXPECT_EQ(spec.doors[0].connects[1], 1);
    EXPECT_EQ(countRegions(spec, PlaceType::Room), 4u);
}

TEST(MapSpec, DoorRegionDefaultsToTheRoomSide)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    EXPECT_EQ(spec.doors[1].region, 3);
    EXPECT_EQ(spec.doors[2].region, 1);
}

TEST(MapSpec, StartTakesAnOptionalYaw)
{
    const MapSpec spec = parseMapSpec(variant("start: [1.0, 3.0]", "start: [1.0, 3.0, 1.5]"), "tiny.yaml");
    EXPECT_DOUBLE_EQ(spec.start.yaw, 1.5);
}

TEST(MapSpec, SameRegionRectsMayOverlap)
{
    // An L-shaped south-west room: two overlapping rects, the notch at the corridor's side east of the door.
    const MapSpec spec = parseMapSpec(
        variant("rects: [[0.2, 0.2, 4.9, 2.05]]", "rects: [[0.2, 0.2, 4.9, 1.2], [0.2, 0.2, 2.0, 2.05]]"), "tiny.yaml");
    EXPECT_NEAR(regionArea(spec.regions[1]), 4.7 * 1.0 + 1.8 * 0.85, 1e-9);
    const MapStatistics s = computeStatistics(renderMap(spec, 0.05));
    EXPECT_NEAR(s.freeArea, freeArea(spec), 1e-9);
}

TEST(MapSpec, ConnectionsMayShareAnEdge)
{
    // Split the corridor into two connection regions meeting without a wall.
    const std::string yaml = variant("  - {id: 1, name: corridor, type: corridor, rects: [[0.2, 2.2, 9.8, 3.8]]}",
                                     "  - {id: 1, name: corridor, type: corridor, rects: [[0.2, 2.2, 5.0, 3.8]]}\n"
                                     "  - {id: 6, name: hall, type: hall, rects: [[5.0, 2.2, 9.8, 3.8]]}");
    const MapSpec spec = parseMapSpec(yaml, "tiny.yaml");
    const auto adjacency = regionAdjacency(spec);
    EXPECT_NE(std::find(adjacency.begin(), adjacency.end(), std::make_pair(1, 6)), adjacency.end());
    EXPECT_EQ(countRegions(spec, PlaceType::Connection), 2u);
}

TEST(MapSpec, RegionAdjacencyFollowsDoors)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    const std::vector<std::pair<int, int>> expected{{1, 2}, {1, 3}, {1, 4}, {1, 5}};
    EXPECT_EQ(regionAdjacency(spec), expected);
}

TEST(MapSpec, LoadsFromFile)
{
    const std::string path = testing::TempDir() + "srm_test_mapspec.yaml";
    {
        std::ofstream out(path);
        out << BASE;
    }
    const MapSpec spec = loadMapSpec(path);
    EXPECT_EQ(spec.source, path);
    EXPECT_EQ(spec.regions.size(), 5u);
    std::remove(path.c_str());
}

TEST(MapSpec, MissingFileNamesThePath)
{
    expectFileError([] { loadMapSpec("/nonexistent/srm/map.yaml"); }, {"/nonexistent/srm/map.yaml", "cannot open"});
}

// ------------------------------------------------------------------------ errors, one per case

TEST(MapSpec, MalformedYaml)
{
    expectParseError("name: x\noutline: [0, 0, 10\nstart: [1, 1]\n", {"tiny.yaml", "malformed YAML", "line"});
}

TEST(MapSpec, TopLevelNotAMapping)
{
    expectParseError("- 1\n- 2\n", {"tiny.yaml", "expected a mapping"});
}

TEST(MapSpec, MissingField)
{
    expectParseError(variant("outline: [0, 0, 10, 6]\n", ""), {"field 'outline'", "missing"});
}

TEST(MapSpec, MissingRegionName)
{
    expectParseError(variant("{id: 3, name: south_east, type: room,", "{id: 3, type: room,"),
                     {"field 'regions[2].name'", "missing"});
}

TEST(MapSpec, UnknownField)
{
    expectParseError(variant("rects: [[5.05, 0.2, 9.8, 2.05]]", "rect: [[5.05, 0.2, 9.8, 2.05]]"),
                     {"field 'regions[2].rect'", "unknown field", "rects"});
}

TEST(MapSpec, UnknownType)
{
    expectParseError(variant("name: south_east, type: room", "name: south_east, type: kitchen"),
                     {"field 'regions[2].type'", "unknown type 'kitchen'"});
}

TEST(MapSpec, NotANumber)
{
    expectParseError(variant("outline: [0, 0, 10, 6]", "outline: [0, 0, ten, 6]"),
                     {"field 'outline[2]'", "expected a number", "'ten'"});
}

TEST(MapSpec, RectWithWrongArity)
{
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[5.05, 0.2, 9.8]]"),
                     {"field 'regions[2].rects[0]'", "expected 4 numbers, got 3"});
}

TEST(MapSpec, BadRect)
{
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[9.8, 0.2, 5.05, 2.05]]"),
                     {"field 'regions[2].rects[0]'", "[9.80, 0.20, 5.05, 2.05]", "empty"});
}

TEST(MapSpec, NonIntegerId)
{
    expectParseError(variant("{id: 3,", "{id: 3.5,"), {"field 'regions[2].id'", "expected an integer", "'3.5'"});
}

TEST(MapSpec, DuplicateId)
{
    expectParseError(variant("{id: 3,", "{id: 2,"), {"field 'regions[2].id'", "id 2 used twice"});
}

TEST(MapSpec, RectOutsideOutline)
{
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[5.05, 0.2, 10.5, 2.05]]"),
                     {"field 'regions[2].rects[0]'", "[5.05, 0.20, 10.50, 2.05]", "outside the outline"});
}

TEST(MapSpec, OuterWallTooThin)
{
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[5.05, 0.05, 9.8, 2.05]]"),
                     {"field 'regions[2].rects[0]'", "outer wall of 0.05 m", "0.10"});
}

TEST(MapSpec, OverlappingRegions)
{
    expectParseError(
        variant("[[5.05, 0.2, 9.8, 2.05]]", "[[4.5, 0.2, 9.8, 2.05]]"),
        {"field 'regions[2].rects[0]'", "[4.50, 0.20, 9.80, 2.05]", "overlaps regions[1].rects[0]", "'south_west'"});
}

TEST(MapSpec, WallTooThin)
{
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[4.95, 0.2, 9.8, 2.05]]"),
                     {"field 'regions[2].rects[0]'", "wall of 0.05 m", "'south_west'"});
}

TEST(MapSpec, RoomTouchingCorridor)
{
    // A room may not open onto a corridor without a wall; only two connections may.
    expectParseError(variant("[[5.05, 0.2, 9.8, 2.05]]", "[[5.05, 0.2, 9.8, 2.2]]"),
                     {"field 'regions[2].rects[0]'", "wall of 0.00 m", "'corridor'"});
}

TEST(MapSpec, DoorTooWide)
{
    expectParseError(variant("[8.0, 2.05, 8.9, 2.2]", "[7.6, 2.05, 8.9, 2.2]"),
                     {"field 'doors[1].rect'", "width 1.30 m outside [0.80, 1.00]"});
}

TEST(MapSpec, DoorTooNarrow)
{
    expectParseError(variant("[8.0, 2.05, 8.9, 2.2]", "[8.3, 2.05, 8.9, 2.2]"),
                     {"field 'doors[1].rect'", "width 0.60 m outside [0.80, 1.00]"});
}

TEST(MapSpec, DoorNotSpanningTheWall)
{
    // Only half-way through the wall: its top side faces the wall, not the corridor.
    expectParseError(variant("[8.0, 2.05, 8.9, 2.2]", "[8.0, 2.05, 8.9, 2.1]"),
                     {"field 'doors[1].rect'", "[8.00, 2.05, 8.90, 2.10]", "does not span a wall",
                      "bottom: 'south_east'", "top: wall"});
}

TEST(MapSpec, DoorInsideOneRegion)
{
    expectParseError(variant("[8.0, 2.05, 8.9, 2.2]", "[8.0, 1.0, 8.9, 1.2]"),
                     {"field 'doors[1].rect'", "does not span a wall"});
}

TEST(MapSpec, DoorLabelledWithAThirdRegion)
{
    expectParseError(variant("{rect: [8.0, 2.05, 8.9, 2.2]}", "{rect: [8.0, 2.05, 8.9, 2.2], region: 4}"),
                     {"field 'doors[1].region'", "region 4 is not one of the two regions"});
}

TEST(MapSpec, CorridorTooNarrow)
{
    expectParseError(variant("[[0.2, 2.2, 9.8, 3.8]]", "[[0.2, 2.2, 9.8, 3.4]]"),
                     {"field 'regions[0].rects[0]'", "corridor width 1.20 m outside [1.50, 2.50]"});
}

TEST(MapSpec, CorridorTooWide)
{
    // Widen the corridor to 3 m by moving the north rooms (and their doors) up.
    std::string yaml = BASE;
    auto replace = [&yaml](const std::string &from, const std::string &to)
    { yaml.replace(yaml.find(from), from.size(), to); };
    replace("outline: [0, 0, 10, 6]", "outline: [0, 0, 10, 8]");
    replace("[[0.2, 2.2, 9.8, 3.8]]", "[[0.2, 2.2, 9.8, 5.2]]");
    replace("[[0.2, 3.95, 4.9, 5.8]]", "[[0.2, 5.35, 4.9, 7.8]]");
    replace("[[5.05, 3.95, 9.8, 5.8]]", "[[5.05, 5.35, 9.8, 7.8]]");
    expectParseError(yaml, {"field 'regions[0].rects[0]'", "corridor width 3.00 m outside [1.50, 2.50]"});
}

TEST(MapSpec, TooFewRooms)
{
    expectParseError(variant("  - {id: 5, name: north_east, type: room, rects: [[5.05, 3.95, 9.8, 5.8]]}\n", ""),
                     {"field 'regions'", "3 rooms, at least 4 required"});
}

TEST(MapSpec, StartInWall)
{
    expectParseError(variant("start: [1.0, 3.0]", "start: [3.0, 2.1]"),
                     {"field 'start'", "[3.00, 2.10]", "lies in a wall"});
}

TEST(MapSpec, StartTooCloseToAWall)
{
    expectParseError(variant("start: [1.0, 3.0]", "start: [3.0, 2.35]"),
                     {"field 'start'", "[3.00, 2.35]", "clearance of 0.15 m", "0.30"});
}

TEST(MapSpec, StartOutsideOutline)
{
    expectParseError(variant("start: [1.0, 3.0]", "start: [12.0, 3.0]"),
                     {"field 'start'", "[12.00, 3.00]", "outside the outline"});
}

TEST(MapSpec, UnreachableRegion)
{
    // Drop the door of north_east: the room is walled in.
    expectParseError(variant("  - {rect: [8.0, 3.8, 8.9, 3.95], region: 5}\n", ""),
                     {"field 'regions[4]'", "'north_east'", "not reachable from the start [1.00, 3.00]"});
}

TEST(MapSpec, ObstacleBlockingADoor)
{
    expectParseError(BASE + "obstacles:\n  - [8.2, 2.0, 8.6, 2.4]\n",
                     {"field 'obstacles[0]'", "[8.20, 2.00, 8.60, 2.40]", "blocks doors[1]"});
}

TEST(MapSpec, ObstacleOutsideEveryRegion)
{
    expectParseError(BASE + "obstacles:\n  - [4.92, 0.5, 5.03, 1.0]\n", {"field 'obstacles[0]'", "lies in no region"});
}

TEST(MapSpec, BadName)
{
    expectParseError(variant("name: tiny", "name: \"tiny map\""), {"field 'name'", "'tiny map'"});
}

TEST(MapSpec, ErrorNamesFileAndField)
{
    try
    {
        parseMapSpec(variant("[8.0, 2.05, 8.9, 2.2]", "[7.6, 2.05, 8.9, 2.2]"), "map2.yaml");
        FAIL() << "no exception";
    }
    catch (const FileError &e)
    {
        EXPECT_EQ(e.file(), "map2.yaml");
        EXPECT_EQ(e.field(), "doors[1].rect");
        EXPECT_STREQ(e.what(),
                     "map2.yaml: field 'doors[1].rect': width 1.30 m outside [0.80, 1.00] (door [7.60, 2.05, 8.90, "
                     "2.20])");
    }
}

TEST(MapSpec, RulesCanBeRelaxed)
{
    expectFileError([] { parseMapSpec(TWO_ROOMS, "two.yaml"); }, {"2 rooms, at least 4 required"});
    EXPECT_NO_THROW(parseMapSpec(TWO_ROOMS, "two.yaml", twoRoomRules()));
}

// ------------------------------------------------------------------------ rendering

TEST(MapSpec, RendersKnownCellCounts)
{
    const MapSpec spec = parseMapSpec(TWO_ROOMS, "two.yaml", twoRoomRules());
    const RenderedMap r = renderMap(spec, 0.1, 0.5);
    const GridGeometry &g = r.map.geometry;
    EXPECT_EQ(g.width, 40 + 10);
    EXPECT_EQ(g.height, 20 + 10);
    EXPECT_NEAR(g.origin.x(), -0.5, 1e-12);
    EXPECT_NEAR(g.origin.y(), -0.5, 1e-12);
    EXPECT_EQ(r.labels.geometry, g);

    // Room a: 17 x 16 cells, room b: 17 x 16, door: 2 x 9; the rest of the 40 x 20 outline is wall.
    EXPECT_EQ(countValue(r.map.data, 0), 272u + 272u + 18u);
    EXPECT_EQ(countValue(r.map.data, 100), 800u - 562u);
    EXPECT_EQ(countValue(r.map.data, -1), g.cellCount() - 800u);
    EXPECT_EQ(std::count(r.labels.cells.begin(), r.labels.cells.end(), 1), 272 + 18);
    EXPECT_EQ(std::count(r.labels.cells.begin(), r.labels.cells.end(), 2), 272);
    EXPECT_EQ(r.doorCells.size(), 18u);
    EXPECT_DOUBLE_EQ(r.footprintArea, 8.0);

    auto cellAt = [&g](double x, double y) { return *g.worldToCell(Position(x, y)); };
    EXPECT_EQ(r.map.data[g.linear(cellAt(1.0, 1.0))], 0);
    EXPECT_EQ(r.labels.regionAt(cellAt(1.0, 1.0)), 1);
    EXPECT_EQ(r.labels.regionAt(cellAt(3.0, 1.0)), 2);
    EXPECT_EQ(r.labels.regionAt(cellAt(2.0, 1.0)), 1);  // door cell, labelled by the spec
    EXPECT_EQ(r.map.data[g.linear(cellAt(2.0, 0.3))], 100);
    EXPECT_EQ(r.labels.regionAt(cellAt(2.0, 0.3)), 0);
    EXPECT_EQ(r.map.data[g.linear(cellAt(0.1, 1.0))], 100);
    EXPECT_EQ(r.map.data[g.linear(cellAt(-0.2, 1.0))], -1);

    ASSERT_EQ(r.labels.regions.size(), 2u);
    EXPECT_EQ(r.labels.regions[0].id, 1);
    EXPECT_EQ(r.labels.regions[0].name, "a");
    EXPECT_EQ(r.labels.regions[1].type, PlaceType::Room);
    EXPECT_EQ(r.map.meta.image, "two_rooms.pgm");
    EXPECT_DOUBLE_EQ(r.map.meta.resolution, 0.1);
    EXPECT_DOUBLE_EQ(r.map.meta.originX, -0.5);
}

TEST(MapSpec, ObstaclesAreWalls)
{
    const MapSpec spec = parseMapSpec(BASE + "obstacles:\n  - [3.0, 2.8, 3.4, 3.2]\n", "tiny.yaml");
    const RenderedMap r = renderMap(spec, 0.05, 0.0);
    const GridGeometry &g = r.map.geometry;
    const Index column = *g.worldToCell(Position(3.2, 3.0));
    EXPECT_EQ(r.map.data[g.linear(column)], 100);
    EXPECT_EQ(r.labels.cells[g.linear(column)], 0);
    EXPECT_NEAR(computeStatistics(r).freeArea, freeArea(spec), 1e-9);
    EXPECT_NEAR(freeArea(parseMapSpec(BASE, "tiny.yaml")) - freeArea(spec), 0.16, 1e-9);
}

TEST(MapSpec, RenderedAreasMatchTheSpec)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    // Coordinates are multiples of 0.05: the render at 0.05 m is exact.
    const RenderedMap r = renderMap(spec, 0.05);
    const MapStatistics s = computeStatistics(r);
    EXPECT_NEAR(s.knownArea, 60.0, 1e-9);
    EXPECT_NEAR(s.freeArea, freeArea(spec), 1e-9);
    EXPECT_NEAR(s.freeArea, 9.6 * 1.6 + 2 * (4.7 + 4.75) * 1.85 + 4 * 0.9 * 0.15, 1e-9);
    EXPECT_NEAR(s.connectionArea, 9.6 * 1.6 + 0.9 * 0.15, 1e-9);  // the door labelled 1
    EXPECT_EQ(s.roomCount, 4u);
    EXPECT_EQ(s.connectionCount, 1u);
    EXPECT_NEAR(s.wallArea, s.knownArea - s.freeArea, 1e-9);
}

TEST(MapSpec, ResolutionIndependence)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    const MapStatistics fine = computeStatistics(renderMap(spec, 0.05));
    for (const double res : {0.1, 0.07})
    {
        const RenderedMap r = renderMap(spec, res);
        const MapStatistics coarse = computeStatistics(r);
        EXPECT_DOUBLE_EQ(r.footprintArea, 60.0);
        // The outline is not a multiple of 0.07: its cells cover up to one row and column more.
        EXPECT_NEAR(coarse.knownArea, fine.knownArea, (10.0 + 6.0 + res) * res);
        // Each rect edge moves by at most half a cell.
        double perimeter = 0.0;
        for (const auto &region : spec.regions)
            for (const auto &rect : region.rects)
                perimeter += 2.0 * (rect.width() + rect.height());
        for (const auto &door : spec.doors)
            perimeter += 2.0 * (door.rect.width() + door.rect.height());
        EXPECT_NEAR(coarse.freeArea, fine.freeArea, perimeter * res) << "resolution " << res;
        EXPECT_EQ(coarse.roomCount, fine.roomCount);
    }
}

TEST(MapSpec, RenderRejectsBadResolution)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    EXPECT_THROW(renderMap(spec, 0.0), InvalidArgument);
    EXPECT_THROW(renderMap(spec, -0.05), InvalidArgument);
    EXPECT_THROW(renderMap(spec, std::nan("")), InvalidArgument);
    EXPECT_THROW(renderMap(spec, 0.05, -1.0), InvalidArgument);
}

TEST(MapSpec, UnionAreaIsExact)
{
    EXPECT_DOUBLE_EQ(unionArea({}), 0.0);
    EXPECT_NEAR(unionArea({Rect{0, 0, 2, 2}, Rect{1, 1, 3, 3}}), 7.0, 1e-12);
    EXPECT_NEAR(unionArea({Rect{0, 0, 2, 2}, Rect{0, 0, 2, 2}}), 4.0, 1e-12);
    EXPECT_NEAR(unionArea({Rect{0, 0, 1, 1}, Rect{2, 0, 3, 1}}), 2.0, 1e-12);
}

// ------------------------------------------------------------------------ previews and the drawing toolkit

TEST(MapCanvas, CellsAndPixels)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.width = 10;
    g.height = 5;
    MapCanvas canvas(g, 3, colors::FREE);
    EXPECT_EQ(canvas.image().width, 30);
    EXPECT_EQ(canvas.image().height, 15);
    EXPECT_EQ(canvas.image().channels, 3);
    canvas.setCell(Index(0, 0), colors::WALL);  // bottom-left cell: the bottom-left 3 x 3 pixels
    EXPECT_EQ(canvas.pixel(0, 14), colors::WALL);
    EXPECT_EQ(canvas.pixel(2, 12), colors::WALL);
    EXPECT_EQ(canvas.pixel(3, 14), colors::FREE);
    EXPECT_EQ(canvas.pixel(0, 11), colors::FREE);
    canvas.setCell(Index(-1, 0), colors::WALL);  // clipped
    canvas.setCell(Index(10, 0), colors::WALL);
    const Eigen::Vector2d p = canvas.worldToPixel(Position(0.5, 0.5));
    EXPECT_NEAR(p.x(), 15.0, 1e-9);
    EXPECT_NEAR(p.y(), 0.0, 1e-9);
    EXPECT_THROW(MapCanvas(g, 0), InvalidArgument);
}

TEST(MapCanvas, DiscsAndLines)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.width = 20;
    g.height = 20;
    MapCanvas canvas(g, 1, colors::FREE);
    canvas.drawDisc(Position(1.0, 1.0), 0.3, colors::START);
    EXPECT_EQ(canvas.pixel(10, 10), colors::START);
    EXPECT_EQ(canvas.pixel(12, 10), colors::START);
    EXPECT_EQ(canvas.pixel(15, 10), colors::FREE);
    // A tiny disc still marks its pixel.
    canvas.drawDisc(Position(0.05, 0.05), 0.001, colors::WALL);
    EXPECT_EQ(canvas.pixel(0, 19), colors::WALL);

    // A diagonal from the bottom-left to the top-right corner leaves no gap.
    const Rgb blue{0, 0, 255};
    canvas.drawLine(Position(0.0, 0.0), Position(2.0, 2.0), blue);
    for (int i = 0; i < 20; ++i)
        EXPECT_EQ(canvas.pixel(i, 19 - i), blue) << i;
    // Off-image parts are clipped without error.
    canvas.drawLine(Position(-5.0, 1.0), Position(5.0, 1.05), blue, 3.0);
    EXPECT_EQ(canvas.pixel(0, 9), blue);
    canvas.drawRect(Rect{0.5, 0.5, 1.5, 1.5}, colors::WALL);
    EXPECT_EQ(canvas.pixel(5, 10), colors::WALL);
}

TEST(Render, PreviewColours)
{
    const MapSpec spec = parseMapSpec(BASE, "tiny.yaml");
    const RenderedMap r = renderMap(spec, 0.1, 0.5);
    PreviewOptions options;
    options.scale = 2;
    const MapCanvas canvas = previewCanvas(r, options);
    const GridGeometry &g = r.map.geometry;
    auto at = [&](double x, double y)
    {
        const Eigen::Vector2d p = canvas.worldToPixel(Position(x, y));
        return canvas.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    };
    EXPECT_EQ(at(-0.3, 3.0), colors::UNKNOWN);
    EXPECT_EQ(at(0.1, 3.0), colors::WALL);
    EXPECT_EQ(at(1.0, 3.0), colors::START);
    EXPECT_EQ(at(8.45, 2.12), colors::DOOR);
    EXPECT_EQ(at(5.0, 3.0), regionColor(PlaceType::Connection, 0));
    EXPECT_EQ(at(2.0, 1.0), regionColor(PlaceType::Room, 0));
    EXPECT_EQ(at(7.0, 1.0), regionColor(PlaceType::Room, 1));
    EXPECT_NE(regionColor(PlaceType::Room, 0), regionColor(PlaceType::Room, 1));
    EXPECT_NE(regionColor(PlaceType::Room, 0), regionColor(PlaceType::Connection, 0));

    // The plain occupancy preview: free cells white, nothing drawn on top.
    const Image8 plain = renderPreview(r.map, nullptr);
    EXPECT_EQ(plain.width, g.width);
    EXPECT_EQ(plain.height, g.height);
    const Index startCell = *g.worldToCell(Position(1.0, 3.0));
    const std::size_t px = (static_cast<std::size_t>(g.height - 1 - startCell.y()) * static_cast<std::size_t>(g.width) +
                            static_cast<std::size_t>(startCell.x())) *
                           3;
    EXPECT_EQ(plain.pixels[px], 255);

    LabelMap wrong = r.labels;
    wrong.geometry.width += 1;
    EXPECT_THROW(previewCanvas(r.map, &wrong), InvalidArgument);
}
