/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PlanningContext: motion rules (valid motions, escapes), shortcutting and OMPL queries on a known map.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "ExplorationTestMaps.h"

using namespace srm;
using srm::test::KnownMap;

TEST(PlanningContext, MotionsAreCheckedWithTheirClearance)
{
    KnownMap map;
    const auto &c = map.context;
    EXPECT_TRUE(c.fitsForPlanning(Position(1.0, 1.0)));
    EXPECT_FALSE(c.fitsForPlanning(Position(1.85, 1.0)));  // 0.15 m from the wall: too near for planning
    EXPECT_TRUE(c.motionAllowed(Position(0.5, 1.5), Position(3.5, 1.5)));    // through the door's middle
    EXPECT_FALSE(c.motionAllowed(Position(0.5, 0.8), Position(3.5, 0.8)));   // through the wall
    // The grid checkers measure between cell centres: the cell at x in [1.85, 1.9) is 0.15 m from the wall's cells,
    // valid for execution (0.12 m) but not for planning (0.2 m).
    EXPECT_TRUE(c.motionAllowed(Position(1.86, 0.5), Position(1.86, 1.0)));
    EXPECT_FALSE(c.motionAllowed(Position(1.86, 0.5), Position(1.86, 1.0), true));
}

TEST(PlanningContext, FromATightPlaceOnlyMotionsThatGetNoNearerAreAllowed)
{
    KnownMap map;
    const auto &c = map.context;
    const Position tight(1.93, 0.8);  // 0.1 m from the wall's cells: invalid even for execution
    EXPECT_FALSE(c.motionAllowed(tight, Position(1.98, 0.8)));  // towards the wall
    EXPECT_TRUE(c.motionAllowed(tight, Position(1.5, 0.8)));    // away from it
    const auto escape = c.escapePoint(tight);
    ASSERT_TRUE(escape);
    EXPECT_TRUE(c.fitsForPlanning(*escape));
    EXPECT_LE((*escape - tight).norm(), 1.0);
    EXPECT_TRUE(c.motionAllowed(tight, *escape));
}

TEST(PlanningContext, ShortcutKeepsTheEndsAndOnlyValidMotions)
{
    KnownMap map;
    std::vector<Position> zigzag;
    for (int k = 0; k <= 20; ++k)
        zigzag.emplace_back(0.5 + 0.06 * k, 0.8 + (k % 2 == 0 ? 0.0 : 0.3));
    const auto s = map.context.shortcut(zigzag);
    EXPECT_EQ(s.front(), zigzag.front());
    EXPECT_EQ(s.back(), zigzag.back());
    EXPECT_LT(s.size(), zigzag.size());
    EXPECT_EQ(map.invalidSamples(s), 0u);
    for (std::size_t i = 1; i < s.size(); ++i)
        EXPECT_TRUE(map.context.motionAllowed(s[i - 1], s[i], true));
}

TEST(PlanningContext, SolveRunsAnOmplPlannerAndReportsFailures)
{
    KnownMap map;
    auto &c = map.context;
    const auto rrt = [&c]
    {
        auto p = std::make_shared<ompl::geometric::RRTConnect>(c.planSetup()->getSpaceInformation());
        return p;
    };
    bool after = false;
    const auto path = c.solve(rrt, Position(0.5, 0.8), Position(3.2, 0.8), 5.0, 0, [&after] { after = true; });
    ASSERT_TRUE(path);
    EXPECT_TRUE(after);
    EXPECT_EQ(map.invalidSamples(*path), 0u);

    KnownMap closed(srm::test::roomWithDoor(false));
    EXPECT_FALSE(closed.context.solve(
        [&closed] { return std::make_shared<ompl::geometric::RRTConnect>(closed.context.planSetup()->getSpaceInformation()); },
        Position(0.5, 0.8), Position(3.2, 0.8), 0.2, 0));
}

TEST(PlanningContext, ShortcutPullsADetourTautThroughTheDoor)
{
    // A road-map-like detour through the door (wall at x = 2.0 m, door y in [1.2, 1.8)): waypoints far off the
    // straight way. The shortcut path must be nearly as short as any valid path can be: every path from a to b
    // crosses the wall's line inside the door at a place where the robot fits, so the least |a - q| + |q - b| over
    // those places q (brute force, 1 mm apart) bounds every valid path's length from below.
    KnownMap map;
    const Position a(1.0, 0.5), b(3.0, 0.5);
    const std::vector<Position> detour{a, Position(1.2, 2.5), Position(1.6, 1.5), Position(2.4, 1.5), Position(2.8, 2.5), b};
    for (std::size_t i = 1; i < detour.size(); ++i)
        ASSERT_TRUE(map.context.motionAllowed(detour[i - 1], detour[i], true)) << i;
    const auto s = map.context.shortcut(detour);
    EXPECT_EQ(s.front(), a);
    EXPECT_EQ(s.back(), b);
    EXPECT_EQ(map.invalidSamples(s), 0u);
    for (std::size_t i = 1; i < s.size(); ++i)
        EXPECT_TRUE(map.context.motionAllowed(s[i - 1], s[i], true));
    double bound = std::numeric_limits<double>::infinity();
    for (double y = 1.2; y < 1.8; y += 0.001)
        if (map.context.fitsForPlanning(Position(2.025, y)))
            bound = std::min(bound, (Position(2.025, y) - a).norm() + (b - Position(2.025, y)).norm());
    ASSERT_TRUE(std::isfinite(bound));
    double length = 0.0;
    for (std::size_t i = 1; i < s.size(); ++i)
        length += (s[i] - s[i - 1]).norm();
    EXPECT_GE(length, bound - 1e-9);
    EXPECT_LE(length, 1.05 * bound) << "the detour's waypoints were kept (the greedy pass alone: 1.32 x)";
}
