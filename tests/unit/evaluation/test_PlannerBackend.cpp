/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The exploration loop's planner backends (PlannerBackend.h): the factory, and for each backend its distances, goals
// and paths on a small known map, checked against independent computations.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ExplorationTestMaps.h"
#include "srm/Exceptions.h"
#include "srm/GridSearch.h"
#include "srm/evaluation/PlannerBackend.h"

using namespace srm;
using namespace srm::evaluation;
using srm::test::KnownMap;

namespace
{
    GoalFilter everything(double information = 100.0)
    {
        GoalFilter f;
        f.blacklisted = [](const Position &) { return false; };
        f.information = [information](const Position &) { return information; };
        f.minInformation = 10.0;
        return f;
    }

    /** A frontier cluster of the cells of the column x = \a column, rows [y0, y1). */
    FrontierCluster column(const GridGeometry &g, int column, int y0, int y1)
    {
        FrontierCluster c;
        for (int y = y0; y < y1; ++y)
            c.cells.push_back(Index(column, y));
        c.centroid = g.cellCenter(Index(column, (y0 + y1) / 2));
        return c;
    }

    /** A road map along y = 1.5 through the door: vertices every 0.5 m from x = 0.5 to 3.5, Valid edges. */
    RoadMap corridorRoadMap()
    {
        RoadMap rm;
        for (int k = 0; k <= 6; ++k)
            rm.addVertex(Position(0.5 + 0.5 * k, 1.5));
        for (std::size_t k = 0; k + 1 < rm.vertexCount(); ++k)
            rm.addEdge(k, k + 1, EdgeValidity::Valid);
        return rm;
    }

    const Position kRobot(0.5, 0.8);
}  // namespace

TEST(PlannerBackend, FactoryKnowsEveryNameAndRefusesOthers)
{
    KnownMap map;
    RoadMap rm;
    const auto names = plannerBackendNames();
    ASSERT_GE(names.size(), 5u);
    EXPECT_EQ(names[0], "srm");
    EXPECT_EQ(names[1], "grid");
    for (const std::string &n : names)
    {
        const auto b = createPlannerBackend(n, map.context, rm, BackendOptions());
        EXPECT_EQ(b->name(), n);
        EXPECT_EQ(b->failureIsFinal(), n == "grid") << n;
        EXPECT_EQ(b->hasRelaxedDistances(), n == "srm") << n;
    }
    try
    {
        createPlannerBackend("bogus", map.context, rm, BackendOptions());
        FAIL() << "no exception";
    }
    catch (const InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("'bogus'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("srm, grid, rrtstar"), std::string::npos) << e.what();
    }
    EXPECT_THROW(SamplingBackend(map.context, "grid", BackendOptions()), InvalidArgument);
}

TEST(GridBackend, DistancesAreTheGridSearchOverCellsWithThePlanningClearance)
{
    KnownMap map;
    GridBackend backend(map.context);
    ASSERT_TRUE(backend.computeDistances(kRobot, false));
    const GridGeometry &g = map.grid.geometry();
    // Independent: GridSearch over the cells whose clearance admits the planning radius.
    GridSearch search(g);
    search.run({g.linear(*g.worldToCell(kRobot))}, [&](const Index &c)
               { return map.grid.state(c) == CellState::Free && map.field.distance(c) >= map.context.planRadius(); });
    for (int y = 0; y < g.height; y += 3)
        for (int x = 0; x < g.width; x += 3)
        {
            const std::size_t c = g.linear(Index(x, y));
            EXPECT_EQ(backend.distance(c), search.distance(c)) << x << ", " << y;
        }
    // Beyond the door: reached, and no shorter than the straight line.
    const std::size_t beyond = g.linear(*g.worldToCell(Position(3.0, 0.8)));
    EXPECT_TRUE(std::isfinite(backend.distance(beyond)));
    EXPECT_GE(backend.distance(beyond), (Position(3.0, 0.8) - kRobot).norm());
    // In the wall: not reached.
    EXPECT_FALSE(std::isfinite(backend.distance(g.linear(*g.worldToCell(Position(2.02, 0.8))))));

    KnownMap closed(srm::test::roomWithDoor(false));
    GridBackend shut(closed.context);
    shut.computeDistances(kRobot, false);
    EXPECT_FALSE(std::isfinite(shut.distance(beyond)));
}

TEST(GridBackend, GoalIsTheNearestReachableCellThatPromisesEnough)
{
    KnownMap map;
    GridBackend backend(map.context);
    backend.computeDistances(kRobot, false);
    const GridGeometry &g = map.grid.geometry();
    const FrontierCluster cluster = column(g, 60, 10, 50);  // beyond the door, x = 3.0 m
    const GoalChoice choice = backend.goalFor(cluster, everything());
    ASSERT_TRUE(choice.goal);
    EXPECT_FALSE(choice.atRobot);
    // The nearest reached cell of the cluster (the first of the ones tried).
    double nearest = std::numeric_limits<double>::infinity();
    for (const Index &c : cluster.cells)
        nearest = std::min(nearest, backend.distance(g.linear(c)));
    EXPECT_DOUBLE_EQ(choice.goal->distance, nearest);
    EXPECT_DOUBLE_EQ(backend.distance(g.linear(*g.worldToCell(choice.goal->position))), nearest);
    EXPECT_DOUBLE_EQ(choice.goal->information, 100.0);

    // Too little information: no goal. Everything blacklisted: no goal.
    EXPECT_FALSE(backend.goalFor(cluster, everything(5.0)).goal);
    GoalFilter none = everything();
    none.blacklisted = [](const Position &) { return true; };
    EXPECT_FALSE(backend.goalFor(cluster, none).goal);

    // A cluster at the robot's own cell: the robot stands there (and has scanned).
    const Index here = *g.worldToCell(kRobot);
    const GoalChoice at = backend.goalFor(column(g, here.x(), here.y(), here.y() + 1), everything());
    EXPECT_FALSE(at.goal);
    EXPECT_TRUE(at.atRobot);
}

TEST(GridBackend, PlansAValidShortcutPathThroughTheDoor)
{
    KnownMap map;
    GridBackend backend(map.context);
    backend.computeDistances(kRobot, false);
    planners::TargetCandidate target;
    target.position = Position(3.2, 0.8);
    const auto path = backend.plan(kRobot, target);
    ASSERT_TRUE(path);
    ASSERT_GE(path->size(), 3u);  // it has to turn at the door
    EXPECT_EQ(path->front(), kRobot);
    EXPECT_LT((path->back() - target.position).norm(), 0.05);
    EXPECT_EQ(map.invalidSamples(*path), 0u);

    KnownMap closed(srm::test::roomWithDoor(false));
    GridBackend shut(closed.context);
    shut.computeDistances(kRobot, false);
    EXPECT_FALSE(shut.plan(kRobot, target));
}

TEST(GridBackend, ThroughUnknownReachesWhatOnlyUnobservedCellsLeadTo)
{
    // The door's cells never observed: beyond it is reached only through Unknown cells.
    MapFile unseenDoor = srm::test::roomWithDoor(true);
    for (int y = 20; y < 40; ++y)
        for (int x = 37; x < 44; ++x)
            if (x != 40 || (y >= 24 && y < 36))
                unseenDoor.data[unseenDoor.geometry.linear(Index(x, y))] = -1;
    KnownMap map(unseenDoor);
    const GridGeometry &g = map.grid.geometry();
    ASSERT_EQ(map.grid.state(*g.worldToCell(Position(2.02, 1.5))), CellState::Unknown);
    const FrontierCluster cluster = column(g, 60, 10, 50);  // beyond the door, x = 3.0 m
    const std::size_t beyond = g.linear(*g.worldToCell(Position(3.0, 0.8)));

    GridBackend planning(map.context), recovery(map.context, GridBackend::Clearance::Execution);
    GridBackend unknown(map.context, GridBackend::Clearance::ThroughUnknown);
    EXPECT_EQ(planning.name(), "grid");
    EXPECT_EQ(recovery.name(), "grid-recovery");
    EXPECT_EQ(unknown.name(), "grid-unknown");
    for (GridBackend *b : {&planning, &recovery})
    {
        b->computeDistances(kRobot, false);
        EXPECT_FALSE(std::isfinite(b->distance(beyond))) << b->name();
        EXPECT_FALSE(b->goalFor(cluster, everything()).goal) << b->name();
    }
    unknown.computeDistances(kRobot, false);
    // Independent: GridSearch over the cells that are not Occupied and keep the execution clearance.
    GridSearch search(g);
    search.run({g.linear(*g.worldToCell(kRobot))}, [&](const Index &c)
               { return map.grid.state(c) != CellState::Occupied && map.field.distance(c) >= map.context.execRadius(); });
    EXPECT_TRUE(std::isfinite(unknown.distance(beyond)));
    for (int y = 0; y < g.height; y += 3)
        for (int x = 0; x < g.width; x += 3)
        {
            const std::size_t c = g.linear(Index(x, y));
            EXPECT_EQ(std::isfinite(unknown.distance(c)), std::isfinite(search.distance(c))) << x << ", " << y;
        }
    const GoalChoice choice = unknown.goalFor(cluster, everything());
    ASSERT_TRUE(choice.goal);
    const auto path = unknown.plan(kRobot, *choice.goal);
    ASSERT_TRUE(path);
    EXPECT_EQ(path->front(), kRobot);
    EXPECT_LT((path->back() - choice.goal->position).norm(), 0.05);
    // Through the unobserved door, valid on the map as it really is (door open), and never in an Occupied cell.
    KnownMap truth;
    EXPECT_EQ(truth.invalidSamples(*path), 0u);
    bool crossesUnknown = false;
    for (std::size_t k = 0; k + 1 < path->size(); ++k)
        for (int s = 0; s <= 100; ++s)
        {
            const Position p = (*path)[k] + ((*path)[k + 1] - (*path)[k]) * (s / 100.0);
            const CellState st = map.grid.state(*g.worldToCell(p));
            EXPECT_NE(st, CellState::Occupied);
            crossesUnknown = crossesUnknown || st == CellState::Unknown;
        }
    EXPECT_TRUE(crossesUnknown);
}

TEST(SamplingBackend, PlansValidPathsAndEqualSeedsGiveEqualPaths)
{
    planners::TargetCandidate target;
    target.position = Position(3.2, 0.8);
    for (const std::string name : {"rrtconnect", "rrtstar", "rrt"})
    {
        std::vector<Position> first;
        for (int run = 0; run < 2; ++run)
        {
            KnownMap map;
            BackendOptions o;
            o.iterations = 5000;
            o.planningTime = 10.0;
            SamplingBackend backend(map.context, name, o);
            backend.computeDistances(kRobot, false);
            const auto path = backend.plan(kRobot, target);
            ASSERT_TRUE(path) << name;
            EXPECT_EQ(path->front(), kRobot);
            EXPECT_LT((path->back() - target.position).norm(), 1e-9) << name;
            EXPECT_EQ(map.invalidSamples(*path), 0u) << name;
            if (run == 0)
                first = *path;
            else
                EXPECT_EQ(*path, first) << name << ": same seed, different path";
        }
    }
}

TEST(RoadMapBackend, DistancesAreDijkstraOnTheRoadMapFromTheVerticesTheRobotReaches)
{
    KnownMap map;
    RoadMap rm = corridorRoadMap();
    RoadMapBackend backend(map.context, rm, BackendOptions());
    EXPECT_EQ(backend.prepare(), 0u);  // every edge is Valid already
    ASSERT_TRUE(backend.computeDistances(kRobot, false));
    const auto &d = backend.vertexDistances();
    ASSERT_EQ(d.size(), rm.vertexCount());
    // Independent: sources are the first 5 (query connections) of the 6 nearest vertices that a free motion from
    // the robot reaches, and every vertex within 3 m that one reaches; a vertex's distance is the least straight
    // offset to a source plus the path length on G.
    std::vector<std::size_t> sources;
    const auto nearest = rm.nearestK(kRobot, 6);
    for (const std::size_t s : nearest)
        if (sources.size() < 5 && map.context.motionAllowed(kRobot, rm.vertex(s).position, true))
            sources.push_back(s);
    for (std::size_t v = 0; v < rm.vertexCount(); ++v)
        if (std::find(nearest.begin(), nearest.end(), v) == nearest.end() &&
            (rm.vertex(v).position - kRobot).norm() <= 3.0 &&
            map.context.motionAllowed(kRobot, rm.vertex(v).position, true))
            sources.push_back(v);
    ASSERT_FALSE(sources.empty());
    for (std::size_t v = 0; v < rm.vertexCount(); ++v)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const std::size_t s : sources)
            if (const auto p = rm.dijkstra(s, v))
                best = std::min(best, (rm.vertex(s).position - kRobot).norm() + p->cost);
        EXPECT_NEAR(d[v], best, 1e-9) << v;
    }

    // Goal: the cluster's cell nearest by way of G, a cell joining its 10 nearest vertices (2 x query connections)
    // by a free motion, as the planner joins a query state, or the robot directly.
    const GridGeometry &g = map.grid.geometry();
    const FrontierCluster cluster = column(g, 70, 20, 40);
    double expected = std::numeric_limits<double>::infinity();
    Position expectedCell(0.0, 0.0);
    for (const Index &cell : cluster.cells)
    {
        const Position p = g.cellCenter(cell);
        if (!map.context.fitsForPlanning(p))
            continue;
        double via = map.context.motionAllowed(kRobot, p, true) ? (p - kRobot).norm()
                                                                 : std::numeric_limits<double>::infinity();
        for (const std::size_t v : rm.nearestK(p, 10))
            if (map.context.motionAllowed(rm.vertex(v).position, p, true))
                via = std::min(via, d[v] + (rm.vertex(v).position - p).norm());
        if (via < expected)
        {
            expected = via;
            expectedCell = p;
        }
    }
    ASSERT_TRUE(std::isfinite(expected));
    const GoalChoice choice = backend.goalFor(cluster, everything());
    ASSERT_TRUE(choice.goal);
    EXPECT_NEAR(choice.goal->distance, expected, 1e-9);
    EXPECT_EQ(choice.goal->position, expectedCell);
    ASSERT_TRUE(choice.goal->vertex);  // reached through a vertex: the robot does not see the cell
    // Too little information, or everything blacklisted: no goal.
    EXPECT_FALSE(backend.goalFor(cluster, everything(5.0)).goal);
    GoalFilter none = everything();
    none.blacklisted = [](const Position &) { return true; };
    EXPECT_FALSE(backend.goalFor(cluster, none).goal);

    // The strategy's distances between candidates are distances on G.
    // The strategy's distances between candidates are distances on G between the vertices they are reached
    // through, plus the straight joins.
    planners::TargetCandidate a, b;
    a.vertex = 0;
    a.position = rm.vertex(0).position + Position(0.0, 0.1);
    b.vertex = 6;
    b.position = rm.vertex(6).position;
    EXPECT_NEAR(backend.distanceBetween()(a, b), 3.1, 1e-9);
}

TEST(RoadMapBackend, PlansAValidPathOnTheRoadMapAndKeepsWhatItLearnt)
{
    KnownMap map;
    RoadMap rm = corridorRoadMap();
    rm.addVertex(Position(2.025, 0.5));  // a vertex in the wall's line, joined by an edge through the wall
    rm.addEdge(1, 7, EdgeValidity::Unchecked);
    rm.addVertex(Position(3.5, 0.6));  // an edge that crosses the wall below the door, marked Valid (checked on an
    rm.addEdge(0, 8, EdgeValidity::Valid);  // older map): it must be checked again
    RoadMapBackend backend(map.context, rm, BackendOptions());
    EXPECT_EQ(backend.prepare(), 2u);  // the edge into the wall settled Invalid, the Valid one revoked
    EXPECT_EQ(rm.edge(1, 7)->validity, EdgeValidity::Invalid);
    EXPECT_EQ(rm.edge(0, 8)->validity, EdgeValidity::Invalid);
    EXPECT_EQ(rm.edge(0, 1)->validity, EdgeValidity::Valid);  // free: stays
    backend.computeDistances(kRobot, false);
    planners::TargetCandidate target;
    target.position = rm.vertex(6).position;
    target.vertex = 6;
    const auto path = backend.plan(kRobot, target);
    ASSERT_TRUE(path);
    EXPECT_EQ(path->front(), kRobot);
    EXPECT_LT((path->back() - target.position).norm(), 1e-9);
    EXPECT_EQ(map.invalidSamples(*path), 0u);
    // The query's start and goal vertices are not left in G; what it learnt is (the road map is G itself).
    EXPECT_EQ(rm.vertexCount(), 9u);
}

TEST(GridBackend, FromAPlaceTooTightForPlanningTheSearchStartsAtTheEscapePoint)
{
    // 0.1 m from the wall: the robot's cell and all its neighbours are below the 0.2 m planning clearance, so a search
    // from its own cell reaches nothing (and the run would end "explored").
    KnownMap map;
    const Position tight(1.93, 0.8);
    ASSERT_FALSE(map.context.fitsForPlanning(tight));
    GridBackend backend(map.context);
    ASSERT_TRUE(backend.computeDistances(tight, false));
    const GridGeometry &g = map.grid.geometry();
    const double d = backend.distance(g.linear(*g.worldToCell(Position(1.0, 0.8))));
    ASSERT_TRUE(std::isfinite(d));
    EXPECT_GE(d, 0.93 - 0.05);
    planners::TargetCandidate target;
    target.position = Position(1.0, 0.8);
    const auto path = backend.plan(tight, target);
    ASSERT_TRUE(path);
    ASSERT_GE(path->size(), 2u);
    EXPECT_EQ(path->front(), tight);
    EXPECT_TRUE(map.context.motionAllowed(path->at(0), path->at(1)));  // the escape motion
    EXPECT_EQ(map.invalidSamples(std::vector<Position>(path->begin() + 1, path->end())), 0u);
}
