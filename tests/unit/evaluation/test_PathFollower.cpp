/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PathFollower: turning in place, then driving, at the robot's limits; blocked motions; recorded poses.

#include <cmath>

#include <gtest/gtest.h>

#include "ExplorationTestMaps.h"
#include "srm/Exceptions.h"
#include "srm/evaluation/PathFollower.h"

using namespace srm;
using namespace srm::evaluation;
using srm::test::KnownMap;

namespace
{
    struct Follower
    {
        KnownMap map;
        World world{map.truth};
        RobotModel robot;
        std::vector<TrajectoryPoint> trajectory;
        std::size_t collisions{0};
        PathFollower follower{robot, world, map.context, Pose2D{0.5, 0.8, 0.0}, trajectory, collisions};
    };
}  // namespace

TEST(PathFollower, DrivesStraightAtMaxSpeedAndRecordsWaypoints)
{
    Follower f;
    f.follower.follow({Position(0.5, 0.8), Position(1.0, 0.8), Position(1.5, 0.8)});
    EXPECT_EQ(f.follower.advance(1.5), PathFollower::Outcome::Moved);  // 0.75 m at 0.5 m/s
    EXPECT_NEAR(f.follower.position().x(), 1.25, 1e-12);
    EXPECT_EQ(f.trajectory.size(), 1u);  // the waypoint at x = 1.0
    EXPECT_EQ(f.follower.advance(10.0), PathFollower::Outcome::Arrived);
    EXPECT_NEAR(f.follower.pathLength(), 1.0, 1e-12);
    EXPECT_NEAR(f.follower.travelTime(), 2.0, 1e-12);  // the arrival does not use the rest of the step
    EXPECT_EQ(f.trajectory.size(), 2u);
    EXPECT_EQ(f.collisions, 0u);
}

TEST(PathFollower, TurnsInPlaceFirst)
{
    Follower f;
    f.follower.follow({Position(0.5, 0.8), Position(0.5, 1.3)});  // a quarter turn, then 0.5 m
    EXPECT_EQ(f.follower.advance(1.0), PathFollower::Outcome::Moved);  // turning at 1 rad/s takes pi/2 s
    EXPECT_NEAR(f.follower.pose().yaw, 1.0, 1e-12);
    EXPECT_EQ(f.follower.position(), Position(0.5, 0.8));
    EXPECT_EQ(f.follower.advance(10.0), PathFollower::Outcome::Arrived);
    EXPECT_NEAR(f.follower.pose().yaw, M_PI / 2, 1e-12);
    EXPECT_NEAR(f.follower.travelTime(), M_PI / 2 + 1.0, 1e-12);
}

TEST(PathFollower, StopsBeforeAMotionTheMapForbids)
{
    Follower f;
    f.follower.follow({Position(0.5, 0.8), Position(3.5, 0.8)});  // through the wall
    EXPECT_TRUE(f.follower.remainingPathBlocked());
    EXPECT_EQ(f.follower.advance(100.0), PathFollower::Outcome::Blocked);
    EXPECT_EQ(f.follower.position(), Position(0.5, 0.8));
    EXPECT_EQ(f.follower.pathLength(), 0.0);
    f.follower.stop();
    EXPECT_FALSE(f.follower.hasPath());
}

TEST(PathFollower, SegmentFitsTruthIsAnIndependentCheck)
{
    Follower f;
    EXPECT_TRUE(segmentFitsTruth(f.world, Position(0.5, 1.5), Position(3.5, 1.5), 0.2, 0.01));
    EXPECT_FALSE(segmentFitsTruth(f.world, Position(0.5, 0.8), Position(3.5, 0.8), 0.2, 0.01));
    EXPECT_EQ(countTrajectoryCollisions(f.world, {{0.0, Pose2D{0.5, 0.8, 0.0}}, {1.0, Pose2D{3.5, 0.8, 0.0}}}, 0.2),
              1u);
    EXPECT_THROW(countTrajectoryCollisions(f.world, {}, 0.2, 0.0), InvalidArgument);
}
