/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// planPath(): one query on a grid with the SRM planner or an OMPL planner, optionally refined by CEM. Paths are
// checked against the ground truth independently (the robot's disc every centimetre along every segment).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/PathQuery.h"
#include "srm/evaluation/World.h"

using namespace srm;
using namespace srm::evaluation;

namespace
{
    struct Fixture
    {
        RenderedMap rendered = renderEmbeddedMap("map1", 0.1);
        World world{rendered.map, rendered.labels, "map1", rendered.start};
        Position start{rendered.start.x, rendered.start.y};
        /** A free place far from the start where the robot fits with the planning clearance. */
        Position goal = [this]
        {
            const GridGeometry &g = world.geometry();
            Position best = start;
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const Position p = g.cellCenter(Index(x, y));
                    if (world.discFits(p, 0.45) && (p - start).norm() > (best - start).norm())
                        best = p;
                }
            return best;
        }();
    };

    /** Whether the robot's disc fits the ground truth every centimetre along \a path. */
    bool collisionFree(const World &world, const std::vector<Position> &path, double radius)
    {
        for (std::size_t i = 1; i < path.size(); ++i)
        {
            const double l = (path[i] - path[i - 1]).norm();
            const int steps = std::max(1, static_cast<int>(std::ceil(l / 0.01)));
            for (int k = 0; k <= steps; ++k)
                if (!world.discFits(path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / steps), radius))
                    return false;
        }
        return true;
    }

    std::string message(const OccupancyGrid &grid, const Position &a, const Position &b, const PathQueryOptions &o)
    {
        try
        {
            planPath(grid, a, b, o);
        }
        catch (const InvalidArgument &e)
        {
            return e.what();
        }
        return "no exception";
    }
}  // namespace

TEST(PathQuery, EveryPlannerFindsACollisionFreePathOnAKnownMap)
{
    const Fixture f;
    const OccupancyGrid grid = OccupancyGrid::fromMap(f.rendered.map);
    ASSERT_GT((f.goal - f.start).norm(), 5.0);
    for (const std::string planner : {"srm", "rrtconnect", "rrtstar"})
    {
        PathQueryOptions o;
        o.planner = planner;
        o.planningTime = 10.0;
        const PathQueryResult r = planPath(grid, f.start, f.goal, o);
        ASSERT_TRUE(r.solved) << planner;
        ASSERT_GE(r.path.size(), 2u);
        EXPECT_LT((r.path.front() - f.start).norm(), 1e-9) << planner;
        EXPECT_LT((r.path.back() - f.goal).norm(), 1e-9) << planner;
        EXPECT_GE(r.length, (f.goal - f.start).norm() - 1e-9) << planner;
        EXPECT_TRUE(collisionFree(f.world, r.path, o.robotRadius)) << planner;
        EXPECT_FALSE(r.informationBefore.has_value());
    }
}

TEST(PathQuery, EqualSeedsGiveEqualPaths)
{
    const Fixture f;
    const OccupancyGrid grid = OccupancyGrid::fromMap(f.rendered.map);
    for (const std::string planner : {"srm", "rrtconnect"})
    {
        PathQueryOptions o;
        o.planner = planner;
        o.planningTime = 10.0;
        o.seed = 7;
        const auto a = planPath(grid, f.start, f.goal, o), b = planPath(grid, f.start, f.goal, o);
        ASSERT_TRUE(a.solved && b.solved) << planner;
        ASSERT_EQ(a.path.size(), b.path.size()) << planner;
        for (std::size_t i = 0; i < a.path.size(); ++i)
            EXPECT_EQ(a.path[i], b.path[i]) << planner << " point " << i;
    }
}

TEST(PathQuery, CemGathersAtLeastTheShortPathsInformationOnAPartialMap)
{
    const Fixture f;
    MapFile partial = f.rendered.map;  // the half of the map away from the start is not known yet
    const GridGeometry &g = partial.geometry;
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
            if ((g.cellCenter(Index(x, y)) - f.start).norm() > 0.5 * (f.goal - f.start).norm())
                partial.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) +
                             static_cast<std::size_t>(x)] = -1;
    const OccupancyGrid grid = OccupancyGrid::fromMap(partial);
    PathQueryOptions o;
    o.planningTime = 10.0;
    o.optimize = true;
    o.lambda = 0.05;
    o.optimizationTime = 30.0;
    const PathQueryResult r = planPath(grid, f.start, f.goal, o);
    ASSERT_TRUE(r.solved);
    ASSERT_TRUE(r.informationBefore && r.informationAfter);
    EXPECT_GT(*r.informationBefore, 0.0);
    EXPECT_GE(*r.informationAfter, *r.informationBefore - 1e-9);
    EXPECT_LT((r.path.front() - f.start).norm(), 1e-9);
    EXPECT_LT((r.path.back() - f.goal).norm(), 1e-9);
}

TEST(PathQuery, BadQueriesAreRefusedByName)
{
    const Fixture f;
    const OccupancyGrid grid = OccupancyGrid::fromMap(f.rendered.map);
    PathQueryOptions o;
    o.planner = "dijkstra";
    EXPECT_NE(message(grid, f.start, f.goal, o).find("unknown planner 'dijkstra' (known: srm, "), std::string::npos);
    o = PathQueryOptions();
    o.robotRadius = -1.0;
    EXPECT_NE(message(grid, f.start, f.goal, o).find("robotRadius"), std::string::npos);
    o = PathQueryOptions();
    EXPECT_NE(message(grid, Position(-50.0, 1.0), f.goal, o).find("the start (-50, 1) is outside"),
              std::string::npos);
    EXPECT_NE(message(grid, f.start, Position(0.05, 0.05), o).find("does not fit at the goal"), std::string::npos);
    EXPECT_NE(message(grid, f.start, Position(std::nan(""), 1.0), o).find("goal"), std::string::npos);
}
