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
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Oracle.h"
#include "srm/evaluation/Render.h"
#include "srm/evaluation/World.h"

using srm::GridGeometry;
using srm::Index;
using srm::InvalidArgument;
using srm::MapFile;
using srm::Position;
using srm::evaluation::computeOracleTour;
using srm::evaluation::DistanceMatrix;
using srm::evaluation::gridPathDistances;
using srm::evaluation::improveTourTwoOpt;
using srm::evaluation::nearestNeighbourTour;
using srm::evaluation::openTourLength;
using srm::evaluation::OracleOptions;
using srm::evaluation::OracleResult;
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

    /** The path is a chain of 8-neighbour steps over reachable placements whose length is the tour length. */
    void expectValidPath(const World &world, const Position &start, const OracleResult &r, double robotRadius)
    {
        const GridGeometry &g = world.geometry();
        const auto placements = reachablePlacementCells(world, start, robotRadius);
        ASSERT_FALSE(r.path.empty());
        for (std::size_t i = 0; i < r.path.size(); ++i)
        {
            const auto cell = g.worldToCell(r.path[i]);
            ASSERT_TRUE(cell.has_value());
            EXPECT_EQ(placements[g.linear(*cell)], 1) << "path point " << i;
            if (i > 0)
            {
                EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), std::sqrt(2.0) * g.resolution + 1e-9);
            }
        }
        EXPECT_NEAR(polylineLength(r.path), r.tourLength, 1e-6);
        // Every viewpoint lies on the path, in order.
        std::size_t k = 0;
        for (std::size_t v = 1; v < r.viewpointCells.size(); ++v)
        {
            const Position c = g.cellCenter(r.viewpointCells[v]);
            while (k < r.path.size() && (r.path[k] - c).norm() > 1e-9)
                ++k;
            EXPECT_LT(k, r.path.size()) << "viewpoint " << v << " not on the path in order";
        }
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

TEST(OracleTour, NearestNeighbourOnALine)
{
    const DistanceMatrix d = euclidean({Position(0, 0), Position(5, 0), Position(1, 0), Position(2, 0)});
    EXPECT_EQ(nearestNeighbourTour(d, 0), (std::vector<std::size_t>{0, 2, 3, 1}));
    EXPECT_DOUBLE_EQ(openTourLength(d, {0, 2, 3, 1}), 5.0);
    EXPECT_DOUBLE_EQ(openTourLength(d, {0}), 0.0);
    EXPECT_TRUE(nearestNeighbourTour(DistanceMatrix{}, 0).empty());
}

TEST(OracleTour, TwoOptUncrossesAndKeepsTheStart)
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

TEST(OracleTour, TwoOptNeverMakesATourLonger)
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

TEST(OracleTour, BadMatrixThrows)
{
    expectInvalidArgument([] { nearestNeighbourTour(DistanceMatrix{{0.0, 1.0}, {1.0}}, 0); }, {"row 1", "1 entries"});
    expectInvalidArgument([] { nearestNeighbourTour(DistanceMatrix{{0.0}}, 3); }, {"first = 3"});
}

// ---------------------------------------------------------------------------------------------------------------
// The oracle

TEST(Oracle, SingleRoomNeedsOnlyTheStart)
{
    MapFile m = wallMap(5.0, 5.0, 0.05);
    carve(m, 0.5, 0.5, 4.5, 4.5);  // 4 m x 4 m, all within 2.9 m of the centre
    const World world(m);
    const Position start(2.5, 2.5);
    const OracleResult r = computeOracleTour(world, start);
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

TEST(Oracle, TwoRoomsJoinedByACorridor)
{
    const World world = twoRoomWorld();
    const Position start(2.0, 1.5);
    const OracleResult r = computeOracleTour(world, start);
    ASSERT_GE(r.viewpoints.size(), 2u);
    EXPECT_GE(r.coverage, 0.99);
    EXPECT_LE(r.coverage, 1.0);
    EXPECT_GE(static_cast<double>(r.seenCells), 0.99 * static_cast<double>(r.reachableCells));
    // Hand bound: the far half of room B (x > 15, 1.5 m x 3 m = 4.5 m^2 of about 28 m^2, so more than the 1 %
    // the target leaves out) must be partly seen. Its cells are at least 15 - 2 = 13 m from the start, so some
    // viewpoint lies within 8 m of one, i.e. at least 13 - 8 = 5 m (Euclidean) from the start; the tour is at
    // least that long, and some viewpoint has x >= 15 - 8 = 7.
    EXPECT_GE(r.tourLength, 5.0);
    double maxX = 0.0;
    for (const auto &v : r.viewpoints)
        maxX = std::max(maxX, v.x());
    EXPECT_GE(maxX, 7.0);
    // And no detour: going to the middle of room B and back into room A's corners is never needed; 2 x 15 m is
    // a generous upper bound for this heuristic.
    EXPECT_LE(r.tourLength, 30.0);
    EXPECT_NEAR(r.reachableArea, 9.0 + 10.0 + 9.0, 0.2);
    expectValidPath(world, start, r, 0.2);
}

TEST(Oracle, TourLengthIsTheSumOfGridDistances)
{
    const World world = twoRoomWorld();
    const Position start(2.0, 1.5);
    const OracleResult r = computeOracleTour(world, start);
    const auto placements = reachablePlacementCells(world, start, 0.2);
    double sum = 0.0;
    for (std::size_t i = 1; i < r.viewpointCells.size(); ++i)
        sum += gridPathDistances(world.geometry(), placements,
                                 r.viewpointCells[i - 1])[world.geometry().linear(r.viewpointCells[i])];
    EXPECT_NEAR(sum, r.tourLength, 1e-9);
}

TEST(Oracle, LowerTargetNeedsNoMoreViewpoints)
{
    const World world = twoRoomWorld();
    OracleOptions o;
    o.coverageTarget = 0.5;
    const OracleResult low = computeOracleTour(world, Position(2.0, 1.5), o);
    const OracleResult high = computeOracleTour(world, Position(2.0, 1.5));
    EXPECT_GE(low.coverage, 0.5);
    EXPECT_LE(low.viewpoints.size(), high.viewpoints.size());
    EXPECT_LE(low.tourLength, high.tourLength + 1e-9);
}

TEST(Oracle, IsDeterministic)
{
    const World world = twoRoomWorld();
    const OracleResult a = computeOracleTour(world, Position(2.0, 1.5));
    const OracleResult b = computeOracleTour(world, Position(2.0, 1.5));
    EXPECT_EQ(a.viewpoints, b.viewpoints);
    EXPECT_EQ(a.tourLength, b.tourLength);
    EXPECT_EQ(a.coverage, b.coverage);
    EXPECT_EQ(a.candidates, b.candidates);
    EXPECT_EQ(a.seen, b.seen);
    EXPECT_EQ(a.path, b.path);
}

TEST(Oracle, BadInputsThrowNamingTheValue)
{
    const World world = twoRoomWorld();
    const Position start(2.0, 1.5);
    const auto with = [](auto set)
    {
        OracleOptions o;
        set(o);
        return o;
    };
    expectInvalidArgument([&]
                          { computeOracleTour(world, start, with([](OracleOptions &o) { o.robotRadius = -0.1; })); },
                          {"robotRadius = -0.1"});
    expectInvalidArgument([&] { computeOracleTour(world, start, with([](OracleOptions &o) { o.sensorRange = 0.0; })); },
                          {"sensorRange = 0"});
    expectInvalidArgument([&] { computeOracleTour(world, start, with([](OracleOptions &o) { o.beams = -1; })); },
                          {"beams = -1"});
    expectInvalidArgument(
        [&] { computeOracleTour(world, start, with([](OracleOptions &o) { o.viewpointSpacing = kInf; })); },
        {"viewpointSpacing = inf"});
    expectInvalidArgument([&]
                          { computeOracleTour(world, start, with([](OracleOptions &o) { o.coverageTarget = 1.5; })); },
                          {"coverageTarget = 1.5"});
    expectInvalidArgument([&] { computeOracleTour(world, Position(20.0, 1.5)); }, {"start", "(20, 1.5)", "outside"});
    expectInvalidArgument([&] { computeOracleTour(world, Position(5.0, 3.0)); }, {"(5, 3)", "does not fit"});
}

TEST(Oracle, OptionsFromLaser)
{
    srm::evaluation::LaserConfig laser;
    laser.maxRange = 5.0;
    laser.beams = 180;
    const OracleOptions o = OracleOptions::fromLaser(laser, 0.25);
    EXPECT_EQ(o.sensorRange, 5.0);
    EXPECT_EQ(o.beams, 180);
    EXPECT_EQ(o.robotRadius, 0.25);
    EXPECT_NO_THROW(o.validate());
}

/** The oracle on the embedded maps; prints tour length, viewpoints and time per map. The resolution is 0.1 m unless
    SRM_ORACLE_RESOLUTION says otherwise; with SRM_ORACLE_FIGURES=<dir> it writes <dir>/oracle_<map>.png. */
TEST(Oracle, EmbeddedMaps)
{
    double resolution = 0.1;
    if (const char *env = std::getenv("SRM_ORACLE_RESOLUTION"))
        resolution = std::atof(env);
    const char *figures = std::getenv("SRM_ORACLE_FIGURES");
    for (const std::string &name : srm::evaluation::embeddedMapNames())
    {
        const auto rendered = srm::evaluation::renderEmbeddedMap(name, resolution);
        const World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        ASSERT_TRUE(world.start().has_value());
        const Position start = world.start()->position();
        const OracleResult r = computeOracleTour(world, start);
        std::printf(
            "oracle %s @ %.3f m/cell: tour %.2f m, %zu viewpoints (+ start), coverage %.4f of %.1f m^2, "
            "%zu candidates, %zu pruned, %zu 2-opt moves, %.2f s\n",
            name.c_str(), resolution, r.tourLength, r.viewpoints.size() - 1, r.coverage, r.reachableArea, r.candidates,
            r.prunedViewpoints, r.twoOptMoves, r.seconds);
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
            canvas.save(std::string(figures) + "/oracle_" + name + ".png");
        }
    }
}
