/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/RayTracing.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/Render.h"
#include "srm/evaluation/World.h"

using srm::GridGeometry;
using srm::Index;
using srm::InvalidArgument;
using srm::MapFile;
using srm::Position;
using srm::evaluation::computeReferenceTour;
using srm::evaluation::DistanceMatrix;
using srm::evaluation::gridPathDistances;
using srm::evaluation::improveTourTwoOpt;
using srm::evaluation::nearestNeighbourTour;
using srm::evaluation::openTourLength;
using srm::evaluation::ReferenceTourOptions;
using srm::evaluation::ReferenceTour;
using srm::evaluation::reachableFreeArea;
using srm::evaluation::reachableFreeCells;
using srm::evaluation::reachablePlacementCells;
using srm::evaluation::World;

namespace
{
    constexpr std::int8_t kFree = 0, kOccupied = 100;
    constexpr double kInf = std::numeric_limits<double>::infinity();

    /** A w x h m map at \a res, all walls; carve() opens rectangles. */
    MapFile wallMap(double w, double h, double res)
    {
        MapFile m;
        m.geometry.resolution = res;
        m.geometry.width = static_cast<int>(std::lround(w / res));
        m.geometry.height = static_cast<int>(std::lround(h / res));
        m.data.assign(m.geometry.cellCount(), kOccupied);
        return m;
    }

    /** Free every cell whose centre lies in [x0, x1] x [y0, y1] [m]; returns the number of cells freed. */
    std::size_t carve(MapFile &m, double x0, double y0, double x1, double y1)
    {
        std::size_t n = 0;
        for (int y = 0; y < m.geometry.height; ++y)
            for (int x = 0; x < m.geometry.width; ++x)
            {
                const Position c = m.geometry.cellCenter(Index(x, y));
                auto &v = m.data[m.geometry.linear(Index(x, y))];
                if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1 && v != kFree)
                {
                    v = kFree;
                    ++n;
                }
            }
        return n;
    }

    std::size_t count(const std::vector<std::uint8_t> &mask)
    {
        return static_cast<std::size_t>(std::count(mask.begin(), mask.end(), std::uint8_t{1}));
    }

    bool inRect(const GridGeometry &g, std::size_t i, double x0, double y0, double x1, double y1)
    {
        const Position c = g.cellCenter(g.fromLinear(i));
        return c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1;
    }

    template <class F>
    void expectInvalidArgument(F &&f, const std::vector<std::string> &fragments)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception thrown";
        }
        catch (const InvalidArgument &e)
        {
            for (const auto &s : fragments)
                EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << "'" << s << "' not in: " << e.what();
        }
    }

    /** Room A [0.5, 3.5]^2, corridor [3.5, 13.5] x [1, 2], room B [13.5, 16.5] x [0.5, 3.5], at 0.05 m. */
    World twoRoomWorld()
    {
        MapFile m = wallMap(17.0, 4.0, 0.05);
        carve(m, 0.5, 0.5, 3.5, 3.5);
        carve(m, 3.4, 1.0, 13.6, 2.0);
        carve(m, 13.5, 0.5, 16.5, 3.5);
        return World(m);
    }

    double polylineLength(const std::vector<Position> &path)
    {
        double l = 0.0;
        for (std::size_t i = 1; i < path.size(); ++i)
            l += (path[i] - path[i - 1]).norm();
        return l;
    }

    /** Every cell traverseSegment() visits along a segment, either way round. */
    void segmentCells(const GridGeometry &g, const Position &a, const Position &b,
                      const std::function<void(const Index &)> &visit)
    {
        const auto f = [&](const Index &c, double, double)
        {
            visit(c);
            return true;
        };
        srm::traverseSegment(g, a, b, f);
        srm::traverseSegment(g, b, a, f);
    }

    /** The path is a polyline from the start's cell centre over reachable placements (checked for every cell the
        traversal visits and at sample points every resolution / 20), its length is the tour length, and the
        viewpoints are corners of it, in order. */
    void expectValidPath(const World &world, const Position &start, const ReferenceTour &r, double robotRadius)
    {
        const GridGeometry &g = world.geometry();
        const auto placements = reachablePlacementCells(world, start, robotRadius);
        ASSERT_FALSE(r.path.empty());
        EXPECT_EQ(r.path.front(), g.cellCenter(*g.worldToCell(start)));
        std::size_t bad = 0;
        for (std::size_t i = 0; i < r.path.size(); ++i)
        {
            const auto cell = g.worldToCell(r.path[i]);
            ASSERT_TRUE(cell.has_value());
            EXPECT_EQ(placements[g.linear(*cell)], 1) << "path point " << i;
            EXPECT_NEAR((r.path[i] - g.cellCenter(*cell)).norm(), 0.0, 1e-9) << "path point " << i;
            if (i == 0)
                continue;
            segmentCells(g, r.path[i - 1], r.path[i],
                         [&](const Index &c) { bad += placements[g.linear(c)] == 1 ? 0 : 1; });
            const double length = (r.path[i] - r.path[i - 1]).norm();
            const int samples = static_cast<int>(std::ceil(20.0 * length / g.resolution));
            for (int k = 0; k <= samples; ++k)
            {
                const Position p = r.path[i - 1] + (r.path[i] - r.path[i - 1]) * (static_cast<double>(k) / samples);
                const auto c = g.worldToCell(p);
                bad += c && placements[g.linear(*c)] == 1 ? 0 : 1;
            }
        }
        EXPECT_EQ(bad, 0u) << "path samples or cells outside the reachable placements";
        EXPECT_NEAR(polylineLength(r.path), r.tourLength, 1e-6);
        std::size_t k = 0;
        for (std::size_t v = 1; v < r.viewpointCells.size(); ++v)
        {
            const Position c = g.cellCenter(r.viewpointCells[v]);
            while (k < r.path.size() && (r.path[k] - c).norm() > 1e-9)
                ++k;
            EXPECT_LT(k, r.path.size()) << "viewpoint " << v << " not on the path in order";
        }
    }

    /** Brute force: the reachable free cells seen from the centre of every cell the path passes through and from
        the start, each view cast ray by ray with traverseSegment() (ReferenceTour.h's model). */
    std::vector<std::uint8_t> seenAlongPath(const World &world, const Position &start, const ReferenceTour &r,
                                            const ReferenceTourOptions &o)
    {
        const GridGeometry &g = world.geometry();
        const auto reachable = reachableFreeCells(world, start, o.robotRadius);
        const int beams =
            o.beams > 0 ? o.beams : std::max(8, static_cast<int>(std::ceil(2.0 * M_PI * o.sensorRange / g.resolution)));
        std::vector<std::uint8_t> seen(g.cellCount(), 0);
        const auto cast = [&](const Position &origin)
        {
            for (int b = 0; b < beams; ++b)
            {
                const double a = 2.0 * M_PI / beams * b;
                srm::traverseSegment(g, origin, origin + o.sensorRange * Position(std::cos(a), std::sin(a)),
                                     [&](const Index &c, double, double)
                                     {
                                         if (world.isObstacle(c))
                                             return false;
                                         if (reachable[g.linear(c)] != 0)
                                             seen[g.linear(c)] = 1;
                                         return true;
                                     });
            }
        };
        cast(start);
        std::vector<std::uint8_t> onPath(g.cellCount(), 0);
        onPath[g.linear(*g.worldToCell(r.path.front()))] = 1;
        for (std::size_t i = 1; i < r.path.size(); ++i)
            segmentCells(g, r.path[i - 1], r.path[i], [&](const Index &c) { onPath[g.linear(c)] = 1; });
        for (std::size_t i = 0; i < onPath.size(); ++i)
            if (onPath[i] != 0)
                cast(g.cellCenter(g.fromLinear(i)));
        return seen;
    }

    /** The result's coverage equals the brute-force one and meets the target. */
    void expectCoverageAlongPath(const World &world, const Position &start, const ReferenceTour &r,
                                 const ReferenceTourOptions &o)
    {
        ASSERT_FALSE(r.path.empty());
        const auto seen = seenAlongPath(world, start, r, o);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < seen.size(); ++i)
            differ += seen[i] == r.seen[i] ? 0 : 1;
        EXPECT_EQ(differ, 0u) << "cells where the result's seen differs from the brute-force recomputation";
        EXPECT_EQ(count(seen), r.seenCells);
        EXPECT_DOUBLE_EQ(r.coverage, static_cast<double>(r.seenCells) / static_cast<double>(r.reachableCells));
        EXPECT_GE(static_cast<double>(r.seenCells), o.coverageTarget * static_cast<double>(r.visibleCells) - 1e-9);
        EXPECT_LE(r.visibleCells, r.reachableCells);
    }

    /** A corridor 30 m x 1 m with 1 m x 1 m niches on its north side every 4 m, at 0.05 m. */
    World nicheCorridorWorld()
    {
        MapFile m = wallMap(32.0, 4.0, 0.05);
        carve(m, 0.5, 1.0, 30.5, 2.0);
        for (double x = 2.0; x < 30.0; x += 4.0)
            carve(m, x, 1.9, x + 1.0, 3.0);
        return World(m);
    }
}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Reachable cells

TEST(ReachableFreeCells, EnclosedRoomIsExcluded)
{
    MapFile m = wallMap(7.0, 4.0, 0.05);
    const std::size_t a = carve(m, 0.5, 0.5, 3.5, 3.5);
    const std::size_t b = carve(m, 4.0, 0.5, 6.5, 3.5);  // enclosed by walls
    ASSERT_GT(b, 0u);
    const World world(m);
    const auto cells = reachableFreeCells(world, Position(2.0, 2.0), 0.2);
    EXPECT_EQ(count(cells), a);
    for (std::size_t i = 0; i < cells.size(); ++i)
    {
        if (cells[i] != 0)
        {
            EXPECT_TRUE(inRect(world.geometry(), i, 0.5, 0.5, 3.5, 3.5));
        }
    }
    EXPECT_NEAR(reachableFreeArea(world, Position(2.0, 2.0), 0.2), 9.0, 1e-9);
    // From inside the other room, the other way round.
    EXPECT_EQ(count(reachableFreeCells(world, Position(5.0, 2.0), 0.2)), b);
}

TEST(ReachableFreeCells, NookNarrowerThanTheRobotIsIncluded)
{
    MapFile m = wallMap(5.0, 4.0, 0.05);
    const std::size_t room = carve(m, 0.5, 0.5, 3.5, 3.5);
    const std::size_t nook = carve(m, 3.4, 1.9, 4.0, 2.1);  // 0.2 m wide, 0.5 m deep: too narrow for r = 0.2
    ASSERT_EQ(nook, 4u * 10u);
    const World world(m);
    const Position start(2.0, 2.0);
    const auto cells = reachableFreeCells(world, start, 0.2);
    EXPECT_EQ(count(cells), room + nook);
    const auto placements = reachablePlacementCells(world, start, 0.2);
    for (std::size_t i = 0; i < cells.size(); ++i)
    {
        if (inRect(world.geometry(), i, 3.5, 1.9, 4.0, 2.1))
        {
            EXPECT_EQ(cells[i], 1);
            EXPECT_EQ(placements[i], 0);  // the robot cannot enter the nook
        }
        if (placements[i] != 0)
        {
            EXPECT_EQ(cells[i], 1);  // placements are reachable free cells
            EXPECT_TRUE(world.discFits(world.geometry().cellCenter(world.geometry().fromLinear(i)), 0.2));
        }
    }
}

TEST(ReachableFreeCells, RoomBehindAGapNarrowerThanTheRobotCounts)
{
    // The definition: free cells 4-connected through free cells to a placement count, even a whole room the
    // robot cannot enter (it sees into it through the gap).
    MapFile m = wallMap(7.0, 4.0, 0.05);
    const std::size_t a = carve(m, 0.5, 0.5, 3.5, 3.5);
    const std::size_t b = carve(m, 4.0, 0.5, 6.5, 3.5);
    const std::size_t gap = carve(m, 3.4, 1.9, 4.1, 2.1);
    const World world(m);
    EXPECT_EQ(count(reachableFreeCells(world, Position(2.0, 2.0), 0.2)), a + b + gap);
    // A point robot drives through.
    const auto placements0 = reachablePlacementCells(world, Position(2.0, 2.0), 0.0);
    EXPECT_EQ(count(placements0), a + b + gap);
}

TEST(ReachableFreeCells, BadInputsThrowNamingTheValue)
{
    MapFile m = wallMap(4.0, 4.0, 0.05);
    carve(m, 0.5, 0.5, 3.5, 3.5);
    const World world(m);
    expectInvalidArgument([&] { reachableFreeCells(world, Position(-1.0, 2.0), 0.2); },
                          {"start", "(-1, 2)", "outside the grid"});
    expectInvalidArgument([&] { reachableFreeCells(world, Position(0.6, 2.0), 0.2); },
                          {"robotRadius = 0.2", "does not fit", "(0.6, 2)"});
    expectInvalidArgument([&] { reachableFreeArea(world, Position(0.1, 0.1), 0.0); }, {"does not fit"});
    expectInvalidArgument([&] { reachablePlacementCells(world, Position(2.0, 2.0), -1.0); }, {"robotRadius = -1"});
    expectInvalidArgument([&] { reachableFreeCells(world, Position(2.0, 2.0), std::nan("")); }, {"robotRadius = nan"});
}

// ---------------------------------------------------------------------------------------------------------------
// Grid distances

TEST(GridPathDistances, ExactStepLengths)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.width = 10;
    g.height = 10;
    const std::vector<std::uint8_t> all(g.cellCount(), 1);
    const auto d = gridPathDistances(g, all, Index(0, 0));
    EXPECT_DOUBLE_EQ(d[g.linear(Index(0, 0))], 0.0);
    EXPECT_NEAR(d[g.linear(Index(3, 0))], 0.3, 1e-12);
    EXPECT_NEAR(d[g.linear(Index(3, 3))], 0.3 * std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(d[g.linear(Index(3, 1))], 0.1 * (2.0 + std::sqrt(2.0)), 1e-12);
    EXPECT_NEAR(d[g.linear(Index(9, 4))], 0.1 * (5.0 + 4.0 * std::sqrt(2.0)), 1e-12);
}

TEST(GridPathDistances, MatchesBruteForceRelaxation)
{
    std::mt19937 rng(7);
    for (int trial = 0; trial < 5; ++trial)
    {
        GridGeometry g;
        g.resolution = 0.05;
        g.width = 15;
        g.height = 12;
        std::vector<std::uint8_t> passable(g.cellCount());
        std::bernoulli_distribution open(0.7);
        for (auto &p : passable)
            p = open(rng) ? 1 : 0;
        const Index source(7, 6);
        passable[g.linear(source)] = 1;
        const auto d = gridPathDistances(g, passable, source);

        // Bellman-Ford style relaxation to a fixed point, in cell units.
        std::vector<double> ref(g.cellCount(), kInf);
        ref[g.linear(source)] = 0.0;
        for (bool changed = true; changed;)
        {
            changed = false;
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const std::size_t i = g.linear(Index(x, y));
                    if (passable[i] == 0)
                        continue;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const Index nb(x + dx, y + dy);
                            if ((dx == 0 && dy == 0) || !g.contains(nb) || passable[g.linear(nb)] == 0)
                                continue;
                            // No corner cutting: a diagonal step needs both cells beside it passable.
                            if (dx != 0 && dy != 0 &&
                                (passable[g.linear(Index(x + dx, y))] == 0 || passable[g.linear(Index(x, y + dy))] == 0))
                                continue;
                            const double c = ref[g.linear(nb)] + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
                            if (c < ref[i] - 1e-12)
                            {
                                ref[i] = c;
                                changed = true;
                            }
                        }
                }
        }
        for (std::size_t i = 0; i < ref.size(); ++i)
        {
            if (std::isinf(ref[i]))
            {
                EXPECT_TRUE(std::isinf(d[i])) << "cell " << i;
            }
            else
            {
                EXPECT_NEAR(d[i], ref[i] * g.resolution, 1e-9) << "cell " << i;
            }
        }
    }
}

TEST(GridPathDistances, BadInputsThrowNamingTheValue)
{
    GridGeometry g;
    g.width = 4;
    g.height = 3;
    std::vector<std::uint8_t> passable(g.cellCount(), 1);
    passable[g.linear(Index(1, 1))] = 0;
    expectInvalidArgument([&] { gridPathDistances(g, std::vector<std::uint8_t>(5, 1), Index(0, 0)); },
                          {"5 cells", "12"});
    expectInvalidArgument([&] { gridPathDistances(g, passable, Index(4, 0)); }, {"(4, 0)", "outside"});
    expectInvalidArgument([&] { gridPathDistances(g, passable, Index(1, 1)); }, {"(1, 1)", "not passable"});
}

// ---------------------------------------------------------------------------------------------------------------
// Tours

namespace
{
    DistanceMatrix euclidean(const std::vector<Position> &p)
    {
        DistanceMatrix d(p.size(), std::vector<double>(p.size()));
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < p.size(); ++j)
                d[i][j] = (p[i] - p[j]).norm();
        return d;
    }
}  // namespace

TEST(ReferenceTourWithGrid, NearestNeighbourOnALine)
{
    const DistanceMatrix d = euclidean({Position(0, 0), Position(5, 0), Position(1, 0), Position(2, 0)});
    EXPECT_EQ(nearestNeighbourTour(d, 0), (std::vector<std::size_t>{0, 2, 3, 1}));
    EXPECT_DOUBLE_EQ(openTourLength(d, {0, 2, 3, 1}), 5.0);
    EXPECT_DOUBLE_EQ(openTourLength(d, {0}), 0.0);
    EXPECT_TRUE(nearestNeighbourTour(DistanceMatrix{}, 0).empty());
}

TEST(ReferenceTourWithGrid, TwoOptUncrossesAndKeepsTheStart)
{
    // On a line, 0 -> 2 -> 1 -> 3 has length 2 + 1 + 2 = 5; the best open path from 0 is 0 1 2 3 (length 3).
    const DistanceMatrix d = euclidean({Position(0, 0), Position(1, 0), Position(2, 0), Position(3, 0)});
    std::vector<std::size_t> order{0, 2, 1, 3};
    EXPECT_GT(improveTourTwoOpt(d, order), 0u);
    EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3}));
    // The end of an open path may move: 0 3 2 1 -> reverse the tail.
    order = {0, 3, 2, 1};
    improveTourTwoOpt(d, order);
    EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(ReferenceTourWithGrid, TwoOptNeverMakesATourLonger)
{
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int trial = 0; trial < 50; ++trial)
    {
        const std::size_t n = 2 + static_cast<std::size_t>(trial % 15);
        std::vector<Position> p(n);
        for (auto &q : p)
            q = Position(u(rng), u(rng));
        DistanceMatrix d = euclidean(p);
        if (trial % 2 == 1)  // also non-metric symmetric matrices
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j)
                    d[i][j] = d[j][i] = u(rng);
        for (int variant = 0; variant < 2; ++variant)
        {
            std::vector<std::size_t> order(n);
            std::iota(order.begin(), order.end(), std::size_t{0});
            if (variant == 0)
                order = nearestNeighbourTour(d, 0);
            else
                std::shuffle(order.begin() + 1, order.end(), rng);
            const double before = openTourLength(d, order);
            std::vector<std::size_t> improved = order;
            improveTourTwoOpt(d, improved);
            EXPECT_LE(openTourLength(d, improved), before + 1e-12);
            EXPECT_EQ(improved.front(), order.front());
            std::vector<std::size_t> sorted = improved;
            std::sort(sorted.begin(), sorted.end());
            std::vector<std::size_t> all(n);
            std::iota(all.begin(), all.end(), std::size_t{0});
            EXPECT_EQ(sorted, all);
        }
    }
}

TEST(ReferenceTourWithGrid, BadMatrixThrows)
{
    expectInvalidArgument([] { nearestNeighbourTour(DistanceMatrix{{0.0, 1.0}, {1.0}}, 0); }, {"row 1", "1 entries"});
    expectInvalidArgument([] { nearestNeighbourTour(DistanceMatrix{{0.0}}, 3); }, {"first = 3"});
}

// ---------------------------------------------------------------------------------------------------------------
// The reference tour

TEST(ReferenceTour, SingleRoomNeedsOnlyTheStart)
{
    MapFile m = wallMap(5.0, 5.0, 0.05);
    carve(m, 0.5, 0.5, 4.5, 4.5);  // 4 m x 4 m, all within 2.9 m of the centre
    const World world(m);
    const Position start(2.5, 2.5);
    const ReferenceTour r = computeReferenceTour(world, start);
    ASSERT_EQ(r.viewpoints.size(), 1u);
    EXPECT_EQ(r.viewpoints.front(), start);
    EXPECT_EQ(r.tourLength, 0.0);
    EXPECT_GE(r.coverage, 0.99);
    EXPECT_EQ(r.reachableCells, 80u * 80u);
    EXPECT_EQ(r.seenCells, count(r.seen));
    EXPECT_NEAR(r.reachableArea, 16.0, 1e-9);
    EXPECT_GT(r.candidates, 50u);
    EXPECT_EQ(r.path.size(), 1u);
}

TEST(ReferenceTour, TwoRoomsJoinedByACorridor)
{
    const World world = twoRoomWorld();
    const Position start(2.0, 1.5);
    const ReferenceTour r = computeReferenceTour(world, start);
    ASSERT_GE(r.viewpoints.size(), 2u);
    EXPECT_GE(r.coverage, 0.99);
    EXPECT_LE(r.coverage, 1.0);
    EXPECT_EQ(r.visibleCells, r.reachableCells);  // every free cell is in sight of some candidate
    EXPECT_GE(static_cast<double>(r.seenCells), 0.99 * static_cast<double>(r.reachableCells));
    // Hand bound: the far half of room B (x > 15, 1.5 m x 3 m = 4.5 m^2 of about 28 m^2, so more than the 1 %
    // the target leaves out) must be partly seen. Its cells are at least 15 - 2 = 13 m from the start, so some
    // path cell lies within 8 m of one, i.e. at least 13 - 8 = 5 m (Euclidean) from the start; the tour is at
    // least that long, and the path reaches x >= 15 - 8 = 7 (the path, not a viewpoint: the robot sees while it
    // drives).
    EXPECT_GE(r.tourLength, 5.0);
    double maxX = 0.0;
    for (const auto &p : r.path)
        maxX = std::max(maxX, p.x());
    EXPECT_GE(maxX, 7.0);
    // And no detour: driving once through the corridor into room B (about 14 m) sees everything.
    EXPECT_LE(r.tourLength, 16.0);
    EXPECT_NEAR(r.reachableArea, 9.0 + 10.0 + 9.0, 0.2);
    expectValidPath(world, start, r, 0.2);
}

TEST(ReferenceTour, TourLengthIsThePathLengthAndAtMostTheGridDistances)
{
    // Changed with the along-path model: legs are strings pulled over the grid paths, so the tour is at most
    // the sum of the grid distances between consecutive viewpoints and at least the straight-line one.
    for (const Position &start : {Position(2.0, 1.5), Position(15.0, 2.0)})
    {
        const World world = twoRoomWorld();
        const ReferenceTour r = computeReferenceTour(world, start);
        const GridGeometry &g = world.geometry();
        const auto placements = reachablePlacementCells(world, start, 0.2);
        double grid = 0.0, straight = 0.0;
        for (std::size_t i = 1; i < r.viewpointCells.size(); ++i)
        {
            grid += gridPathDistances(g, placements, r.viewpointCells[i - 1])[g.linear(r.viewpointCells[i])];
            straight += (g.cellCenter(r.viewpointCells[i]) - g.cellCenter(r.viewpointCells[i - 1])).norm();
        }
        EXPECT_NEAR(polylineLength(r.path), r.tourLength, 1e-9);
        EXPECT_LE(r.tourLength, grid + 1e-9);
        EXPECT_GE(r.tourLength, straight - 1e-9);
        EXPECT_LE(r.tourLength, r.constructedLength + 1e-9);
        ReferenceTourOptions noPath;
        noPath.computePath = false;
        const ReferenceTour q = computeReferenceTour(world, start, noPath);
        EXPECT_TRUE(q.path.empty());
        EXPECT_EQ(q.tourLength, r.tourLength);
    }
}

TEST(ReferenceTour, CoverageAlongThePathMatchesBruteForce)
{
    // The incremental, cached coverage of the path against casting every path cell's view again, ray by ray.
    {
        const World world = twoRoomWorld();
        const Position start(2.0, 1.5);
        const ReferenceTourOptions o;
        const ReferenceTour r = computeReferenceTour(world, start, o);
        expectCoverageAlongPath(world, start, r, o);
        EXPECT_GT(r.viewsCast, 0u);
    }
    {
        srm::evaluation::LaserConfig laser;  // 720 beams, as the CLI calls it
        const ReferenceTourOptions o = ReferenceTourOptions::fromLaser(laser, 0.2);
        const auto rendered = srm::evaluation::renderEmbeddedMap("map2", 0.1);
        const World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        const Position start = world.start()->position();
        const ReferenceTour r = computeReferenceTour(world, start, o);
        expectCoverageAlongPath(world, start, r, o);
        expectValidPath(world, start, r, 0.2);
    }
    {
        const World world = nicheCorridorWorld();
        ReferenceTourOptions o;
        o.beams = 90;  // few beams: far cells between the rays, seen only from other path cells
        o.sensorRange = 5.0;
        const ReferenceTour r = computeReferenceTour(world, Position(1.0, 1.5), o);
        expectCoverageAlongPath(world, Position(1.0, 1.5), r, o);
    }
}

TEST(ReferenceTour, LocalSearchNeverLengthensTheTour)
{
    std::vector<std::pair<World, Position>> cases;
    cases.emplace_back(twoRoomWorld(), Position(2.0, 1.5));
    cases.emplace_back(nicheCorridorWorld(), Position(1.0, 1.5));
    for (const std::string name : {"map1", "map3"})
    {
        const auto rendered = srm::evaluation::renderEmbeddedMap(name, 0.1);
        cases.emplace_back(World(rendered.map, rendered.labels, rendered.name, rendered.start),
                           rendered.start.position());
    }
    for (const auto &[world, start] : cases)
    {
        ReferenceTourOptions unpruned;
        unpruned.improvementRounds = 0;
        const ReferenceTour r0 = computeReferenceTour(world, start, unpruned);
        const ReferenceTour r = computeReferenceTour(world, start);
        EXPECT_EQ(r0.rounds, 0u);
        EXPECT_EQ(r0.prunedViewpoints + r0.movedViewpoints + r0.twoOptMoves + r0.orOptMoves, 0u);
        EXPECT_EQ(r0.viewpoints.size(), r0.constructedViewpoints + 1);
        EXPECT_NEAR(r0.tourLength, r0.constructedLength, 1e-6);
        EXPECT_NEAR(r.constructedLength, r0.tourLength, 1e-6);  // the same construction
        EXPECT_LE(r.tourLength, r0.tourLength + 1e-9) << world.name();
        EXPECT_EQ(r.viewpoints.size() + r.prunedViewpoints, r0.viewpoints.size()) << world.name();
        for (const ReferenceTour *x : {&r0, &r})
        {
            EXPECT_GE(static_cast<double>(x->seenCells), 0.99 * static_cast<double>(x->visibleCells) - 1e-9);
            expectValidPath(world, start, *x, 0.2);
        }
    }
}

TEST(ReferenceTour, DrivingThroughACorridorOnceSeesEverything)
{
    // Every niche is in full view from the corridor in front of it: one drive east, never turning back, sees it
    // all. A stop-and-look tour would need a viewpoint per niche; the path needs none of them.
    const World world = nicheCorridorWorld();
    const Position start(1.0, 1.5);
    const ReferenceTour r = computeReferenceTour(world, start);
    EXPECT_GE(r.coverage, 0.99);
    ASSERT_GE(r.path.size(), 2u);
    for (std::size_t i = 1; i < r.path.size(); ++i)
    {
        EXPECT_GE(r.path[i].x(), r.path[i - 1].x() - 1e-9) << "turns back at path point " << i;
    }
    // The last niche (x in [26, 27]) is 26 m from the start: the path must get within 8 m of its far corner
    // and needs no more than the corridor's length, and a single viewpoint at its end (the local search drops the
    // others: the drive past them sees what they see).
    EXPECT_GE(r.path.back().x(), 27.0 - 8.0);
    EXPECT_LE(r.tourLength, 30.5 - 1.0);
    EXPECT_EQ(r.viewpoints.size(), 2u);
    expectValidPath(world, start, r, 0.2);
    expectCoverageAlongPath(world, start, r, ReferenceTourOptions());
}

TEST(ReferenceTour, CellsNoViewReachesAreNotDemanded)
{
    // A slot one cell wide (narrower than the robot) leaves the room and bends: its cells past the bend are
    // reachable free cells (4-connected to the room) that no ray from the room reaches.
    MapFile m = wallMap(6.0, 6.0, 0.05);
    carve(m, 0.5, 0.5, 3.5, 3.5);
    const std::size_t stem = carve(m, 3.4, 2.0, 5.0, 2.05);     // east, one cell high
    const std::size_t bend = carve(m, 4.95, 2.0, 5.0, 5.5);     // then north, one cell wide
    ASSERT_GT(stem, 0u);
    ASSERT_GT(bend, 50u);
    const World world(m);
    const Position start(2.0, 2.0);
    const ReferenceTour r = computeReferenceTour(world, start);
    EXPECT_LT(r.visibleCells, r.reachableCells);
    EXPECT_LT(r.coverage, 0.99);  // of the reachable free cells
    EXPECT_GE(static_cast<double>(r.seenCells), 0.99 * static_cast<double>(r.visibleCells));
    EXPECT_LT(r.tourLength, 4.0);  // no chase after what cannot be seen
    expectCoverageAlongPath(world, start, r, ReferenceTourOptions());
}

TEST(ReferenceTour, LowerTargetNeedsNoMoreViewpoints)
{
    const World world = twoRoomWorld();
    ReferenceTourOptions o;
    o.coverageTarget = 0.5;
    const ReferenceTour low = computeReferenceTour(world, Position(2.0, 1.5), o);
    const ReferenceTour high = computeReferenceTour(world, Position(2.0, 1.5));
    EXPECT_GE(low.coverage, 0.5);
    EXPECT_LE(low.viewpoints.size(), high.viewpoints.size());
    EXPECT_LE(low.tourLength, high.tourLength + 1e-9);
}

TEST(ReferenceTour, IsDeterministic)
{
    const World world = twoRoomWorld();
    const ReferenceTour a = computeReferenceTour(world, Position(2.0, 1.5));
    const ReferenceTour b = computeReferenceTour(world, Position(2.0, 1.5));
    EXPECT_EQ(a.viewpoints, b.viewpoints);
    EXPECT_EQ(a.tourLength, b.tourLength);
    EXPECT_EQ(a.coverage, b.coverage);
    EXPECT_EQ(a.candidates, b.candidates);
    EXPECT_EQ(a.seen, b.seen);
    EXPECT_EQ(a.path, b.path);
}

TEST(ReferenceTour, BadInputsThrowNamingTheValue)
{
    const World world = twoRoomWorld();
    const Position start(2.0, 1.5);
    const auto with = [](auto set)
    {
        ReferenceTourOptions o;
        set(o);
        return o;
    };
    expectInvalidArgument([&]
                          { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.robotRadius = -0.1; })); },
                          {"robotRadius = -0.1"});
    expectInvalidArgument([&] { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.sensorRange = 0.0; })); },
                          {"sensorRange = 0"});
    expectInvalidArgument([&] { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.beams = -1; })); },
                          {"beams = -1"});
    expectInvalidArgument(
        [&] { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.viewpointSpacing = kInf; })); },
        {"viewpointSpacing = inf"});
    expectInvalidArgument([&]
                          { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.coverageTarget = 1.5; })); },
                          {"coverageTarget = 1.5"});
    expectInvalidArgument(
        [&] { computeReferenceTour(world, start, with([](ReferenceTourOptions &o) { o.improvementRounds = -1; })); },
        {"improvementRounds = -1"});
    expectInvalidArgument([&] { computeReferenceTour(world, Position(20.0, 1.5)); }, {"start", "(20, 1.5)", "outside"});
    expectInvalidArgument([&] { computeReferenceTour(world, Position(5.0, 3.0)); }, {"(5, 3)", "does not fit"});
}

TEST(ReferenceTour, OptionsFromLaser)
{
    srm::evaluation::LaserConfig laser;
    laser.maxRange = 5.0;
    laser.beams = 180;
    const ReferenceTourOptions o = ReferenceTourOptions::fromLaser(laser, 0.25);
    EXPECT_EQ(o.sensorRange, 5.0);
    EXPECT_EQ(o.beams, 180);
    EXPECT_EQ(o.robotRadius, 0.25);
    EXPECT_NO_THROW(o.validate());
}

/** The reference tour on the embedded maps; prints tour length, viewpoints and time per map. The resolution is 0.1 m unless
    SRM_REFERENCE_RESOLUTION says otherwise; with SRM_REFERENCE_FIGURES=<dir> it writes <dir>/reference_<map>.png. */
TEST(ReferenceTour, EmbeddedMaps)
{
    double resolution = 0.1;
    if (const char *env = std::getenv("SRM_REFERENCE_RESOLUTION"))
        resolution = std::atof(env);
    const char *figures = std::getenv("SRM_REFERENCE_FIGURES");
    for (const std::string &name : srm::evaluation::embeddedMapNames())
    {
        const auto rendered = srm::evaluation::renderEmbeddedMap(name, resolution);
        const World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        ASSERT_TRUE(world.start().has_value());
        const Position start = world.start()->position();
        const ReferenceTour r = computeReferenceTour(world, start);
        std::printf(
            "reference tour %s @ %.3f m/cell: tour %.2f m (constructed %.2f m), %zu viewpoints (+ start), coverage %.4f of "
            "%.1f m^2, %zu candidates, %zu rounds: %zu dropped, %zu moved, %zu 2-opt, %zu or-opt, %zu views, %.2f s\n",
            name.c_str(), resolution, r.tourLength, r.constructedLength, r.viewpoints.size() - 1, r.coverage,
            r.reachableArea, r.candidates, r.rounds, r.prunedViewpoints, r.movedViewpoints, r.twoOptMoves,
            r.orOptMoves, r.viewsCast, r.seconds);
        EXPECT_GE(r.coverage, 0.99) << name;
        EXPECT_GE(r.viewpoints.size(), 3u) << name;
        EXPECT_GT(r.tourLength, 10.0) << name;
        EXPECT_NEAR(r.reachableArea, world.freeArea(), 1e-6) << name;  // the embedded maps are connected
        expectValidPath(world, start, r, 0.2);

        if (figures)
        {
            auto canvas = srm::evaluation::previewCanvas(rendered, {resolution >= 0.1 ? 4 : 2, true, false, true});
            const GridGeometry &g = world.geometry();
            const auto reachable = reachableFreeCells(world, start, 0.2);
            for (std::size_t i = 0; i < reachable.size(); ++i)
                if (reachable[i] != 0 && r.seen[i] == 0)
                    canvas.blendCell(g.fromLinear(i), {230, 0, 0}, 0.8);
            canvas.drawPolyline(r.path, {20, 60, 200}, 2.0);
            for (std::size_t v = 1; v < r.viewpoints.size(); ++v)
                canvas.drawDisc(r.viewpoints[v], 0.15, {255, 140, 0});
            canvas.drawDisc(start, 0.2, srm::evaluation::colors::START);
            std::filesystem::create_directories(figures);
            canvas.save(std::string(figures) + "/reference_" + name + ".png");
        }
    }
}
