/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "srm/Exceptions.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/MapSpec.h"

using namespace srm;
using namespace srm::evaluation;

namespace
{
    // Paper, Table I.
    const std::map<std::string, double> FOOTPRINTS{{"map1", 225.0}, {"map2", 300.0}, {"map3", 320.0}, {"map4", 260.0}};

    /** \brief Free cells reachable from \a start over 4-neighbours. */
    std::vector<std::uint8_t> reachable(const MapFile &map, const Index &start)
    {
        const GridGeometry &g = map.geometry;
        std::vector<std::uint8_t> seen(g.cellCount(), 0);
        std::vector<Index> stack{start};
        seen[g.linear(start)] = 1;
        while (!stack.empty())
        {
            const Index c = stack.back();
            stack.pop_back();
            for (const Index &n :
                 {Index(c.x() + 1, c.y()), Index(c.x() - 1, c.y()), Index(c.x(), c.y() + 1), Index(c.x(), c.y() - 1)})
                if (g.contains(n) && !seen[g.linear(n)] && map.data[g.linear(n)] == 0)
                {
                    seen[g.linear(n)] = 1;
                    stack.push_back(n);
                }
        }
        return seen;
    }

    bool isConnectionCell(const RenderedMap &r, std::size_t i)
    {
        const RegionInfo *info = r.labels.region(r.labels.cells[i]);
        return r.map.data[i] == 0 && info && info->type == PlaceType::Connection;
    }

    /** \brief True when the connection cells enclose something: some other cell cannot be reached from the grid
        border without crossing a connection cell (4-neighbours), i.e. the corridors form a loop. */
    bool connectionsFormALoop(const RenderedMap &r)
    {
        const GridGeometry &g = r.map.geometry;
        std::vector<std::uint8_t> seen(g.cellCount(), 0);
        std::vector<Index> stack;
        for (int x = 0; x < g.width; ++x)
            for (const int y : {0, g.height - 1})
                stack.emplace_back(x, y);
        for (int y = 0; y < g.height; ++y)
            for (const int x : {0, g.width - 1})
                stack.emplace_back(x, y);
        while (!stack.empty())
        {
            const Index c = stack.back();
            stack.pop_back();
            if (!g.contains(c) || seen[g.linear(c)] || isConnectionCell(r, g.linear(c)))
                continue;
            seen[g.linear(c)] = 1;
            for (const Index &n :
                 {Index(c.x() + 1, c.y()), Index(c.x() - 1, c.y()), Index(c.x(), c.y() + 1), Index(c.x(), c.y() - 1)})
                stack.push_back(n);
        }
        for (std::size_t i = 0; i < g.cellCount(); ++i)
            if (!seen[i] && !isConnectionCell(r, i))
                return true;
        return false;
    }

    /** \brief Rooms no larger than \a maxArea [m^2]. */
    std::size_t smallRooms(const MapSpec &spec, double maxArea)
    {
        return static_cast<std::size_t>(std::count_if(
            spec.regions.begin(), spec.regions.end(),
            [&](const RegionSpec &r) { return r.type() == PlaceType::Room && regionArea(r) <= maxArea; }));
    }

    /** \brief Largest area [m^2] of a connected set of connection regions none of which has a room neighbour. */
    double largestConnectionOnlyArea(const MapSpec &spec)
    {
        const auto adjacency = regionAdjacency(spec);
        std::set<int> roomAttached;
        for (const auto &[a, b] : adjacency)
        {
            const bool roomA = spec.region(a)->type() == PlaceType::Room;
            const bool roomB = spec.region(b)->type() == PlaceType::Room;
            if (roomA)
                roomAttached.insert(b);
            if (roomB)
                roomAttached.insert(a);
        }
        std::set<int> candidates;
        for (const auto &r : spec.regions)
            if (r.type() == PlaceType::Connection && !roomAttached.count(r.id))
                candidates.insert(r.id);
        double best = 0.0;
        std::set<int> done;
        for (const int seed : candidates)
        {
            if (done.count(seed))
                continue;
            double area = 0.0;
            std::vector<int> stack{seed};
            done.insert(seed);
            while (!stack.empty())
            {
                const int id = stack.back();
                stack.pop_back();
                area += regionArea(*spec.region(id));
                for (const auto &[a, b] : adjacency)
                    for (const auto &[from, to] : {std::make_pair(a, b), std::make_pair(b, a)})
                        if (from == id && candidates.count(to) && !done.count(to))
                        {
                            done.insert(to);
                            stack.push_back(to);
                        }
            }
            best = std::max(best, area);
        }
        return best;
    }

    /** \brief Length [m] of the blind ends of a corridor rect: along its long axis, the stretch from each end to the
        nearest door or opening onto another connection; the shorter of the two. */
    double shorterDeadEnd(const MapSpec &spec, int regionId, const Rect &rect)
    {
        const bool alongX = rect.width() >= rect.height();
        const double lo = alongX ? rect.x0 : rect.y0;
        const double hi = alongX ? rect.x1 : rect.y1;
        double first = hi, last = lo;
        auto openings = [&](const Rect &o)
        {
            first = std::min(first, alongX ? o.x0 : o.y0);
            last = std::max(last, alongX ? o.x1 : o.y1);
        };
        auto touches = [](const Rect &a, const Rect &b)
        { return a.x0 <= b.x1 + 1e-6 && b.x0 <= a.x1 + 1e-6 && a.y0 <= b.y1 + 1e-6 && b.y0 <= a.y1 + 1e-6; };
        for (const auto &door : spec.doors)
            if ((door.connects[0] == regionId || door.connects[1] == regionId) && touches(door.rect, rect))
                openings(door.rect);
        for (const auto &other : spec.regions)
            if (other.id != regionId && other.type() == PlaceType::Connection)
                for (const auto &o : other.rects)
                    if (touches(o, rect))
                        openings(o);
        return std::min(first - lo, hi - last);
    }
}  // namespace

TEST(EmbeddedMaps, Names)
{
    EXPECT_EQ(embeddedMapNames(), (std::vector<std::string>{"map1", "map2", "map3", "map4"}));
    EXPECT_TRUE(isEmbeddedMap("map1"));
    EXPECT_TRUE(isEmbeddedMap("map4.yaml"));
    EXPECT_FALSE(isEmbeddedMap("map5"));
    EXPECT_FALSE(isEmbeddedMap(""));
    EXPECT_FALSE(embeddedMapSource("map2").empty());
}

TEST(EmbeddedMaps, UnknownNameListsTheKnownOnes)
{
    try
    {
        embeddedMapSpec("office");
        FAIL() << "no exception";
    }
    catch (const InvalidArgument &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("'office'"), std::string::npos) << what;
        EXPECT_NE(what.find("map1, map2, map3, map4"), std::string::npos) << what;
    }
    EXPECT_THROW(renderEmbeddedMap("map9"), InvalidArgument);
}

class EmbeddedMap : public testing::TestWithParam<std::string>
{
};

TEST_P(EmbeddedMap, ParsesAndHasThePaperFootprint)
{
    const std::string name = GetParam();
    const MapSpec spec = embeddedMapSpec(name);
    EXPECT_EQ(spec.name, name);
    EXPECT_EQ(spec.source, name + ".yaml");
    EXPECT_FALSE(spec.description.empty());
    const double expected = FOOTPRINTS.at(name);
    EXPECT_NEAR(spec.outline.area(), expected, 0.02 * expected);
    EXPECT_NEAR(spec.outline.area(), expected, 1e-9);  // exact, in fact

    const RenderedMap r = renderMap(spec, 0.05);
    EXPECT_NEAR(r.footprintArea, expected, 1e-9);
    const MapStatistics s = computeStatistics(r);
    EXPECT_NEAR(s.knownArea, expected, 1e-6);
    EXPECT_NEAR(s.freeArea, freeArea(spec), 0.05);
    EXPECT_GT(s.freeArea, 0.7 * expected);
    EXPECT_GE(s.roomCount, 4u);
    EXPECT_GE(countRegions(spec, PlaceType::Room), 4u);
    EXPECT_GE(countRegions(spec, PlaceType::Connection), 1u);
}

TEST_P(EmbeddedMap, DoorsCorridorsAndWallsKeepTheirLimits)
{
    const MapSpec spec = embeddedMapSpec(GetParam());
    for (const auto &door : spec.doors)
    {
        EXPECT_GE(door.width, 0.8 - 1e-9);
        EXPECT_LE(door.width, 1.0 + 1e-9);
        // Cut through one wall: the long side is the width, the short side the wall thickness.
        EXPECT_NEAR(door.rect.longSide(), door.width, 1e-9);
        EXPECT_GE(door.rect.shortSide(), 0.1 - 1e-9);
        EXPECT_LE(door.rect.shortSide(), 0.3 + 1e-9);
        EXPECT_NE(door.connects[0], door.connects[1]);
    }
    for (const auto &region : spec.regions)
        for (const auto &rect : region.rects)
        {
            if (region.kind == RegionKind::Corridor)
            {
                EXPECT_GE(rect.shortSide(), 1.5 - 1e-9) << region.name;
                EXPECT_LE(rect.shortSide(), 2.5 + 1e-9) << region.name;
            }
            // Outer walls 0.2 m.
            EXPECT_GE(rect.x0 - spec.outline.x0, 0.2 - 1e-9) << region.name;
            EXPECT_GE(rect.y0 - spec.outline.y0, 0.2 - 1e-9) << region.name;
            EXPECT_GE(spec.outline.x1 - rect.x1, 0.2 - 1e-9) << region.name;
            EXPECT_GE(spec.outline.y1 - rect.y1, 0.2 - 1e-9) << region.name;
        }

    // On the grid: within 0.1 m (two cells) of a free cell there is no free cell of another region, unless one of
    // them is a door cell or both are connections (an open boundary).
    const RenderedMap r = renderMap(spec, 0.05);
    const GridGeometry &g = r.map.geometry;
    const std::set<std::size_t> doors(r.doorCells.begin(), r.doorCells.end());
    std::size_t violations = 0;
    for (std::size_t i = 0; i < g.cellCount(); ++i)
    {
        if (r.map.data[i] != 0 || doors.count(i))
            continue;
        const Index c = g.fromLinear(i);
        for (const Index &d : {Index(1, 0), Index(2, 0), Index(0, 1), Index(0, 2)})
        {
            const Index n = c + d;
            if (!g.contains(n))
                continue;
            const std::size_t j = g.linear(n);
            if (r.map.data[j] != 0 || doors.count(j) || r.labels.cells[i] == r.labels.cells[j])
                continue;
            if (isConnectionCell(r, i) && isConnectionCell(r, j))
                continue;
            ++violations;
        }
    }
    EXPECT_EQ(violations, 0u);
}

TEST_P(EmbeddedMap, StartsInACorridorAndReachesEverything)
{
    const RenderedMap r = renderEmbeddedMap(GetParam());
    const GridGeometry &g = r.map.geometry;
    const auto start = g.worldToCell(r.start.position());
    ASSERT_TRUE(start.has_value());
    ASSERT_EQ(r.map.data[g.linear(*start)], 0);
    const RegionInfo *startRegion = r.labels.region(r.labels.cells[g.linear(*start)]);
    ASSERT_NE(startRegion, nullptr);
    EXPECT_EQ(startRegion->type, PlaceType::Connection);

    const auto seen = reachable(r.map, *start);
    std::set<int> labelsSeen;
    std::size_t unreachable = 0;
    for (std::size_t i = 0; i < g.cellCount(); ++i)
        if (r.map.data[i] == 0)
        {
            unreachable += seen[i] ? 0 : 1;
            EXPECT_NE(r.labels.cells[i], 0) << "free cell without a label";
            labelsSeen.insert(r.labels.cells[i]);
        }
    EXPECT_EQ(unreachable, 0u);
    EXPECT_EQ(labelsSeen.size(), r.labels.regions.size());
}

TEST_P(EmbeddedMap, ResolutionIndependent)
{
    const MapSpec spec = embeddedMapSpec(GetParam());
    const MapStatistics fine = computeStatistics(renderMap(spec, 0.05));
    const RenderedMap coarseMap = renderMap(spec, 0.1);
    const MapStatistics coarse = computeStatistics(coarseMap);
    EXPECT_NEAR(coarseMap.footprintArea, FOOTPRINTS.at(GetParam()), 1e-9);
    EXPECT_NEAR(coarse.knownArea, fine.knownArea, 1e-6);
    EXPECT_NEAR(coarse.freeArea, fine.freeArea, 0.02 * fine.freeArea);
    EXPECT_EQ(coarse.roomCount, fine.roomCount);
    // Walls 0.15 m thick survive at 0.1 m: everything is still connected.
    const auto start = coarseMap.map.geometry.worldToCell(coarseMap.start.position());
    ASSERT_TRUE(start.has_value());
    const auto seen = reachable(coarseMap.map, *start);
    for (std::size_t i = 0; i < seen.size(); ++i)
    {
        if (coarseMap.map.data[i] == 0)
        {
            EXPECT_TRUE(seen[i]) << "cell " << i;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, EmbeddedMap, testing::Values("map1", "map2", "map3", "map4"),
                         [](const testing::TestParamInfo<std::string> &param) { return param.param; });

// ------------------------------------------------------------------------ the layout features the maps cover

TEST(EmbeddedMaps, Map1HasACorridorLoop)
{
    EXPECT_TRUE(connectionsFormALoop(renderEmbeddedMap("map1")));
    // ... around rooms: the ring encloses the central block.
    const MapSpec spec = embeddedMapSpec("map1");
    EXPECT_TRUE(std::any_of(spec.regions.begin(), spec.regions.end(),
                            [](const RegionSpec &r) { return r.name == "library" && r.type() == PlaceType::Room; }));
}

TEST(EmbeddedMaps, Map2HasALongCorridorWithDeadEnds)
{
    const MapSpec spec = embeddedMapSpec("map2");
    bool found = false;
    for (const auto &region : spec.regions)
        if (region.kind == RegionKind::Corridor)
            for (const auto &rect : region.rects)
                if (rect.longSide() >= 12.0 && shorterDeadEnd(spec, region.id, rect) >= 1.5)
                    found = true;
    EXPECT_TRUE(found);
    EXPECT_FALSE(connectionsFormALoop(renderEmbeddedMap("map2")));
}

TEST(EmbeddedMaps, Map3HasManySmallRooms)
{
    const MapSpec spec = embeddedMapSpec("map3");
    EXPECT_GE(smallRooms(spec, 12.0), 8u);
    EXPECT_GE(countRegions(spec, PlaceType::Room), 16u);
}

TEST(EmbeddedMaps, Map4HasAConnectionOnlyWing)
{
    // The paper's Case 2: a connected part made of connections only, with no room attached.
    const MapSpec spec = embeddedMapSpec("map4");
    EXPECT_GE(largestConnectionOnlyArea(spec), 30.0);
    EXPECT_TRUE(std::any_of(spec.regions.begin(), spec.regions.end(),
                            [](const RegionSpec &r) { return r.kind == RegionKind::Hall; }));
}

TEST(EmbeddedMaps, OtherMapsHaveNoConnectionOnlyWing)
{
    // The features are where the files say they are.
    for (const std::string name : {"map1", "map2", "map3"})
        EXPECT_LT(largestConnectionOnlyArea(embeddedMapSpec(name)), 30.0) << name;
}
