/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PlanningContext: motion rules (valid motions, escapes), shortcutting and OMPL queries on a known map.

#include <gtest/gtest.h>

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
