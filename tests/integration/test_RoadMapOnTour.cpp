/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// A road map built from a recorded sequence of scans on a test map (Alg. 1 on the partial map, unknown space free,
// edges unchecked): no vertex lies in occupied space, and after the lazy repairs of the queried paths every edge on
// those paths is valid on the ground truth.
//
// For each of the four embedded maps at 0.05 m, the scripted tour is replayed to 50 % and then to 100 %.
//   - After every scan, each new vertex is checked by brute force: it is at least robotRadius from every cell the
//     partial map holds Occupied (the checker's rule), and every ground-truth obstacle cell (occupied or unknown in
//     the map) nearer than robotRadius - half a cell diagonal is still Unknown in the partial map. Alg. 1 treats
//     unknown space as free, so a vertex can be grown next to the still unseen face of a wall: those vertices are
//     counted and reported, not failed (they are a few percent of all).
//   - At 50 % and 100 %: no vertex lies in a ground-truth obstacle cell; the edges the ground truth blocks are
//     counted, and so are those of them that the partial map still accepts.
//   - 50 random vertex pairs are queried with RoadMap::findPath() and a segment checker on the ground truth (the
//     world's distance field). Every edge of every returned path must be Valid, pass the ground-truth checker, and
//     pass an independent fine check: samples every 0.01 m, brute-force distance to the obstacle cell centres
//     >= robotRadius - half a cell diagonal; planners::countInvalidPathSamples() on the whole path must agree.
//   - The repairs (edges deleted because the ground truth blocks them, counted by the edge count before and after
//     the queries) must happen at least once per map. Alg. 1 grows a tree, so a repair cuts the only path of its
//     query: queries with repairs mostly fail, and the returned paths are those that needed none.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"

namespace ev = srm::evaluation;
namespace ob = ompl::base;
using srm::Index;
using srm::Position;

namespace
{
    constexpr double robotRadius = 0.2;
    constexpr double resolution = 0.05;
    constexpr int queriesPerCheckpoint = 50;

    /** Brute-force clearance of a point: distance to the nearest obstacle cell centre of the world within
        \a window cells, or +infinity; 0 inside an obstacle cell or outside the grid. */
    double bruteClearance(const ev::World &world, const Position &p, int window)
    {
        const auto &g = world.geometry();
        const auto cell = g.worldToCell(p);
        if (!cell || world.isObstacle(*cell))
            return 0.0;
        double best = std::numeric_limits<double>::infinity();
        for (int dy = -window; dy <= window; ++dy)
            for (int dx = -window; dx <= window; ++dx)
            {
                const Index c = *cell + Index(dx, dy);
                if (g.contains(c) && world.isObstacle(c))
                    best = std::min(best, (g.cellCenter(c) - p).norm());
            }
        return best;
    }

    /** Smallest brute-force clearance over samples every \a step metres of the segment a-b (both ends). */
    double segmentClearance(const ev::World &world, const Position &a, const Position &b, int window,
                            double step = 0.01)
    {
        const double n = std::max(1.0, std::ceil((b - a).norm() / step));
        double worst = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= static_cast<int>(n); ++k)
            worst = std::min(worst, bruteClearance(world, a + (b - a) * (k / n), window));
        return worst;
    }

    struct Checkpoint
    {
        double fraction{0.0};
        std::size_t steps{0};
        std::size_t vertices{0};
        std::size_t edges{0};
        double minVertexClearance{std::numeric_limits<double>::infinity()};
        std::size_t closeVertices{0};           ///< nearer than r - tolerance to a ground-truth obstacle cell
        std::size_t edgesInvalidOnTruth{0};     ///< before the queries
        std::size_t edgesInvalidViaUnknown{0};  ///< of those: passing the partial-map checker (blocked by unseen cells)
        std::size_t found{0};
        std::size_t repairs{0};  ///< edges deleted by the queries
        std::size_t repairsOnFoundPaths{0};
        std::size_t pathEdges{0};
        std::size_t badPathEdges{0};
        double minPathClearance{std::numeric_limits<double>::infinity()};
    };

    class RoadMapOnTour : public ::testing::TestWithParam<std::string>
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    };
}  // namespace

TEST_P(RoadMapOnTour, VerticesClearAndQueriedPathsValidOnGroundTruth)
{
    const std::string name = GetParam();
    const ev::RenderedMap rendered = ev::renderEmbeddedMap(name, resolution);
    const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
    const auto t0 = std::chrono::steady_clock::now();
    const ev::ScriptedTour tour(world);
    const auto t1 = std::chrono::steady_clock::now();

    ev::TourRecorderOptions options;
    options.seed = 2024;
    options.robotRadius = robotRadius;
    ev::TourRecorder recorder(world, tour, options);

    // Ground truth: the world's distance field (obstacles: occupied and unknown cells), through the same grid
    // segment checker the growth uses; the grid only lends its geometry.
    const srm::OccupancyGrid truthGrid = srm::OccupancyGrid::fromMap(rendered.map);
    const srm::SegmentChecker truth = srm::makeGridSegmentChecker(truthGrid, world.distanceField(), robotRadius);

    // For planners::countInvalidPathSamples(): a plane over the map.
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    const auto &g = world.geometry();
    bounds.setLow(0, g.origin.x());
    bounds.setLow(1, g.origin.y());
    bounds.setHigh(0, g.maxCorner().x());
    bounds.setHigh(1, g.maxCorner().y());
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);

    const double tolerance = srm::planners::gridCheckerTolerance(g.resolution);  // half a cell diagonal
    const int window = static_cast<int>(std::ceil(robotRadius / g.resolution)) + 2;
    ompl::RNG rng(77);
    std::vector<Checkpoint> checkpoints;
    double replaySeconds = 0.0;

    std::size_t grownNextToUnseenWalls = 0;
    const auto checkNewVertices = [&](std::size_t first)
    {
        const srm::RoadMap &rm = recorder.roadMap();
        for (std::size_t v = std::max<std::size_t>(first, 1); v < rm.vertexCount(); ++v)  // 0: the robot's start
        {
            const Position p = rm.vertex(v).position;
            const auto cell = g.worldToCell(p);
            ASSERT_TRUE(cell) << name << ": vertex " << v << " outside the grid";
            EXPECT_GE(recorder.field().distance(*cell), robotRadius) << name << ": vertex " << v;
            bool close = false;
            for (int dy = -window; dy <= window; ++dy)
                for (int dx = -window; dx <= window; ++dx)
                {
                    const Index c = *cell + Index(dx, dy);
                    if (!g.contains(c) || !world.isObstacle(c) ||
                        (g.cellCenter(c) - p).norm() >= robotRadius - tolerance)
                        continue;
                    close = true;
                    EXPECT_EQ(recorder.grid().state(c), srm::CellState::Unknown)
                        << name << ": vertex " << v << " at (" << p.x() << ", " << p.y() << ") near obstacle cell ("
                        << c.x() << ", " << c.y() << "), which the partial map holds "
                        << static_cast<int>(recorder.grid().state(c));
                }
            grownNextToUnseenWalls += close ? 1 : 0;
        }
    };

    for (const double fraction : {0.5, 1.0})
    {
        const auto r0 = std::chrono::steady_clock::now();
        const std::size_t target = tour.poseCountAt(fraction);
        while (recorder.stepsDone() < target)
        {
            const std::size_t before = recorder.roadMap().vertexCount();
            ASSERT_TRUE(recorder.step());
            checkNewVertices(before);
        }
        replaySeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
        srm::RoadMap &rm = recorder.roadMap();
        Checkpoint cp;
        cp.fraction = fraction;
        cp.steps = recorder.stepsDone();
        cp.vertices = rm.vertexCount();
        cp.edges = rm.edgeCount();

        // Vertices: none in an obstacle cell of the ground truth.
        for (std::size_t v = 0; v < rm.vertexCount(); ++v)
        {
            const Position p = rm.vertex(v).position;
            const double c = bruteClearance(world, p, window);
            cp.minVertexClearance = std::min(cp.minVertexClearance, c);
            cp.closeVertices += c < robotRadius - tolerance ? 1 : 0;
            EXPECT_FALSE(world.isObstacle(p))
                << name << ": vertex " << v << " at (" << p.x() << ", " << p.y() << ") in an obstacle cell";
        }

        // Edges the ground truth blocks, before any query; those the partial map still accepts run through space
        // the robot has not seen (or has seen wrongly).
        for (const auto &[u, v] : rm.edges())
        {
            const Position a = rm.vertex(u).position, b = rm.vertex(v).position;
            if (!truth(a, b))
            {
                ++cp.edgesInvalidOnTruth;
                cp.edgesInvalidViaUnknown += recorder.segmentChecker()(a, b) ? 1 : 0;
            }
        }

        // Random queries with lazy repair on the ground truth.
        const int last = static_cast<int>(rm.vertexCount()) - 1;
        ASSERT_GT(last, 10);
        const std::size_t edgesBefore = rm.edgeCount();
        for (int q = 0; q < queriesPerCheckpoint; ++q)
        {
            const auto a = static_cast<std::size_t>(rng.uniformInt(0, last));
            auto b = static_cast<std::size_t>(rng.uniformInt(0, last - 1));
            b += b >= a ? 1 : 0;
            const auto path = rm.findPath(a, b, truth);
            if (!path)
                continue;
            ++cp.found;
            cp.repairsOnFoundPaths += path->repairs;
            ASSERT_EQ(path->vertices.front(), a);
            ASSERT_EQ(path->vertices.back(), b);
            {
                ompl::geometric::PathGeometric geometric(si);
                for (const std::size_t v : path->vertices)
                {
                    ob::ScopedState<> s(space);
                    s[0] = rm.vertex(v).position.x();
                    s[1] = rm.vertex(v).position.y();
                    geometric.append(s.get());
                }
                EXPECT_EQ(srm::planners::countInvalidPathSamples(geometric, rendered.map, robotRadius, tolerance, 0.01),
                          0u)
                    << name << ": path " << a << " -> " << b;
            }
            for (std::size_t k = 0; k + 1 < path->vertices.size(); ++k)
            {
                const std::size_t u = path->vertices[k], v = path->vertices[k + 1];
                const auto *e = rm.edge(u, v);
                ASSERT_NE(e, nullptr);
                EXPECT_EQ(e->validity, srm::EdgeValidity::Valid);
                const Position pa = rm.vertex(u).position, pb = rm.vertex(v).position;
                EXPECT_TRUE(truth(pa, pb));
                const double c = segmentClearance(world, pa, pb, window);
                cp.minPathClearance = std::min(cp.minPathClearance, c);
                ++cp.pathEdges;
                if (c < robotRadius - tolerance)
                {
                    ++cp.badPathEdges;
                    ADD_FAILURE() << name << ": edge " << u << " - " << v << " only " << c << " m from an obstacle";
                }
            }
        }
        cp.repairs = edgesBefore - rm.edgeCount();
        EXPECT_GT(cp.found, 0u) << name << " at " << fraction;
        checkpoints.push_back(cp);
    }

    std::printf(
        "[ RoadMapOnTour ] %s: %zu waypoints, %zu poses, tour %.1f m (%.3f s), replay %.2f s; "
        "%zu vertices grown next to unseen walls\n",
        name.c_str(), tour.waypoints().size(), tour.poses().size(), tour.length(),
        std::chrono::duration<double>(t1 - t0).count(), replaySeconds, grownNextToUnseenWalls);
    std::size_t repairs = 0;
    for (const Checkpoint &cp : checkpoints)
    {
        std::printf(
            "[ RoadMapOnTour ]   %3.0f%%: %zu scans, %zu vertices (%zu nearer than r - tol to a wall, min %.3f m), "
            "%zu edges, %zu blocked on the truth (%zu still accepted by the partial map); queries %zu/%d "
            "found, %zu repairs (%zu on found paths), %zu path edges, min path clearance %.3f m\n",
            100.0 * cp.fraction, cp.steps, cp.vertices, cp.closeVertices, cp.minVertexClearance, cp.edges,
            cp.edgesInvalidOnTruth, cp.edgesInvalidViaUnknown, cp.found, queriesPerCheckpoint, cp.repairs,
            cp.repairsOnFoundPaths, cp.pathEdges, cp.minPathClearance);
        repairs += cp.repairs;
        RecordProperty("repairs_" + std::to_string(static_cast<int>(100.0 * cp.fraction)),
                       static_cast<int>(cp.repairs));
    }
    RecordProperty("replay_seconds", std::to_string(replaySeconds));
    RecordProperty("vertices_next_to_unseen_walls", static_cast<int>(grownNextToUnseenWalls));
    // Edges grown through space that later turned out blocked exist on every map (see the counts above); with
    // these seeds the queries meet some of them on every map.
    EXPECT_GT(repairs, 0u) << name << ": no query needed a repair";
}

INSTANTIATE_TEST_SUITE_P(EmbeddedMaps, RoadMapOnTour, ::testing::Values("map1", "map2", "map3", "map4"));
