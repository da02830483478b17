/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// makeGridSetup(), state conversions and the independent path check.

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/planners/FootprintValidityChecker.h"
#include "srm/planners/GridMotionValidator.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using srm::GridGeometry;
using srm::Index;
using srm::MapFile;
using srm::Position;
using namespace srm::planners;

namespace
{
    struct QuietOmpl
    {
        QuietOmpl()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            ompl::RNG::setSeed(42);
        }
    } quietOmpl;

    /** \brief A 4 m x 3 m map at 0.05 m, origin (-0.5, 0.25): border walls, an inner wall at x in [2.0, 2.05)
        with a gap at y in [1.2, 1.8) (none when \a gap is false), and an unknown patch [0, 0.5) x [2.5, 3.0) away
        from the route. */
    MapFile wallWithGap(bool gap = true)
    {
        MapFile m;
        m.geometry.resolution = 0.05;
        m.geometry.origin = Position(-0.5, 0.25);
        m.geometry.width = 80;
        m.geometry.height = 60;
        m.data.assign(m.geometry.cellCount(), 0);
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x)
            {
                const bool border = x == 0 || y == 0 || x == 79 || y == 59;
                const bool wall = x == 50 && !(gap && y >= 19 && y < 31);
                const bool unknown = x >= 10 && x < 20 && y >= 45 && y < 55;
                m.data[m.geometry.linear(Index(x, y))] =
                    border || wall ? std::int8_t{100} : (unknown ? std::int8_t{-1} : std::int8_t{0});
            }
        return m;
    }

    og::SimpleSetupPtr solveGapQuery(const MapFile &truth, double r, const GridSetupOptions &options, double time = 5.0)
    {
        auto ss = makeGridSetup(GridMap::fromMapFile(truth), r, options);
        const auto &space = ss->getStateSpace();
        ss->setStartAndGoalStates(toState(space, Position(0.5, 0.8)), toState(space, Position(2.8, 0.8)));
        ss->solve(time);
        return ss;
    }
}  // namespace

TEST(GridSetup, ConfiguresSpaceCheckersAndResolution)
{
    const MapFile truth = wallWithGap();
    auto ss = makeGridSetup(GridMap::fromMapFile(truth), 0.15);
    const auto &si = ss->getSpaceInformation();
    EXPECT_TRUE(si->isSetup());
    ASSERT_EQ(si->getStateSpace()->getType(), ob::STATE_SPACE_REAL_VECTOR);
    const auto &b = si->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    EXPECT_DOUBLE_EQ(b.low[0], -0.5);
    EXPECT_DOUBLE_EQ(b.low[1], 0.25);
    EXPECT_DOUBLE_EQ(b.high[0], 3.5);
    EXPECT_DOUBLE_EQ(b.high[1], 3.25);
    auto checker = std::dynamic_pointer_cast<GridValidityChecker>(si->getStateValidityChecker());
    ASSERT_NE(checker, nullptr);
    EXPECT_DOUBLE_EQ(checker->robotRadius(), 0.15);
    auto mv = std::dynamic_pointer_cast<GridMotionValidator>(si->getMotionValidator());
    ASSERT_NE(mv, nullptr);
    EXPECT_EQ(mv->checker(), checker);
    EXPECT_NEAR(si->getStateValidityCheckingResolution() * si->getMaximumExtent(), 0.025, 1e-12);
    EXPECT_NE(std::dynamic_pointer_cast<og::RRTConnect>(ss->getPlanner()), nullptr);

    GridSetupOptions o;
    o.se2 = true;
    o.checkingStep = 0.01;
    o.planner = [](const ob::SpaceInformationPtr &s) { return std::make_shared<og::PRM>(s); };
    auto se2 = makeGridSetup(GridMap::fromMapFile(truth), 0.15, o);
    EXPECT_EQ(se2->getStateSpace()->getType(), ob::STATE_SPACE_SE2);
    EXPECT_NEAR(se2->getSpaceInformation()->getStateValidityCheckingResolution() *
                    se2->getSpaceInformation()->getMaximumExtent(),
                0.01, 1e-12);
    EXPECT_NE(std::dynamic_pointer_cast<og::PRM>(se2->getPlanner()), nullptr);

    o.footprint = Footprint::disc(0.15);
    auto fp = makeGridSetup(GridMap::fromMapFile(truth), 0.0, o);
    EXPECT_NE(std::dynamic_pointer_cast<FootprintValidityChecker>(fp->getStateValidityChecker()), nullptr);
    EXPECT_NE(std::dynamic_pointer_cast<ob::DiscreteMotionValidator>(fp->getSpaceInformation()->getMotionValidator()),
              nullptr);

    GridSetupOptions bad;
    bad.checkingStep = -1.0;
    EXPECT_THROW(makeGridSetup(GridMap::fromMapFile(truth), 0.15, bad), srm::InvalidArgument);
    EXPECT_THROW(makeGridSetup(GridMap::fromMapFile(truth), -0.15), srm::InvalidArgument);
}

TEST(GridSetup, RRTConnectPathThroughTheGapPassesTheIndependentCheck)
{
    const MapFile truth = wallWithGap();
    const double r = 0.15, tolerance = gridCheckerTolerance(truth.geometry.resolution);
    for (const bool se2 : {false, true})
    {
        GridSetupOptions o;
        o.se2 = se2;
        auto ss = solveGapQuery(truth, r, o);
        ASSERT_TRUE(ss->haveExactSolutionPath()) << "se2 " << se2;
        og::PathGeometric path = ss->getSolutionPath();
        EXPECT_EQ(countInvalidPathSamples(path, truth, r, tolerance), 0u) << "se2 " << se2;
        // The route goes through the gap: the path crosses x = 2.025 between y = 1.2 + r and 1.8 - r.
        const auto points = pathPositions(path);
        bool throughGap = false;
        for (std::size_t i = 0; i + 1 < points.size(); ++i)
        {
            const Position &a = points[i], &b = points[i + 1];
            if ((a.x() - 2.025) * (b.x() - 2.025) <= 0.0 && a.x() != b.x())
            {
                const double y = a.y() + (2.025 - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
                throughGap = throughGap || (y > 1.2 + r - 0.05 && y < 1.8 - r + 0.05);
            }
        }
        EXPECT_TRUE(throughGap);

        ss->simplifySolution();
        og::PathGeometric simplified = ss->getSolutionPath();
        EXPECT_EQ(countInvalidPathSamples(simplified, truth, r, tolerance), 0u) << "se2 " << se2;
        simplified.interpolate();
        EXPECT_EQ(countInvalidPathSamples(simplified, truth, r, tolerance), 0u) << "se2 " << se2;
        EXPECT_EQ(countInvalidPathSamples(simplified, GridMap::fromMapFile(truth), r, tolerance), 0u);
    }
}

TEST(GridSetup, FootprintSetupPathPassesWithoutTolerance)
{
    // FCL's disc touches no obstacle cell at the checked states, which puts them at least r + half a cell from
    // every obstacle cell centre; between two checked states (half a cell apart) the centre line can come closer
    // by less than a millimetre.
    const MapFile truth = wallWithGap();
    GridSetupOptions o;
    o.footprint = Footprint::disc(0.15);
    auto ss = solveGapQuery(truth, 0.0, o);
    ASSERT_TRUE(ss->haveExactSolutionPath());
    ss->simplifySolution();
    EXPECT_EQ(countInvalidPathSamples(ss->getSolutionPath(), truth, 0.15, 0.0), 0u);
}

TEST(GridSetup, NoPathThroughAClosedWall)
{
    const MapFile truth = wallWithGap(false);
    auto ss = solveGapQuery(truth, 0.0, GridSetupOptions(), 0.5);
    EXPECT_FALSE(ss->haveExactSolutionPath());
}

TEST(GridSetup, ViewOfALiveGrid)
{
    GridGeometry g;
    g.resolution = 0.05;
    g.width = 40;
    g.height = 40;
    srm::OccupancyGrid grid(g);
    srm::DistanceField field(g, 2.0);
    auto ss = makeGridSetup(grid, field, 0.1);
    const auto &space = ss->getStateSpace();
    auto s = toState(space, Position(1.0, 1.0));
    EXPECT_TRUE(ss->getSpaceInformation()->isValid(s.get()));
    grid.setLogOdds(Index(20, 20), srm::logOdds(0.9));
    field.compute([&grid](const Index &c) { return grid.state(c) == srm::CellState::Occupied; });
    EXPECT_FALSE(ss->getSpaceInformation()->isValid(s.get()));
}

TEST(GridSetup, StateConversionsRoundTrip)
{
    auto rv = std::make_shared<ob::RealVectorStateSpace>(2);
    auto s = toState(rv, Position(1.25, -3.5), 2.0);
    EXPECT_EQ(s[0], 1.25);
    EXPECT_EQ(s[1], -3.5);
    EXPECT_EQ(fromState(*rv, s.get()), Position(1.25, -3.5));
    EXPECT_EQ(poseFromState(*rv, s.get()).yaw, 0.0);

    auto rv3 = std::make_shared<ob::RealVectorStateSpace>(3);
    auto s3 = toState(rv3, Position(1.0, 2.0));
    EXPECT_EQ(s3[2], 0.0);
    EXPECT_EQ(fromState(*rv3, s3.get()), Position(1.0, 2.0));

    auto se2 = std::make_shared<ob::SE2StateSpace>();
    auto t = toState(se2, Position(0.5, 0.75), -1.0);
    EXPECT_EQ(t->as<ob::SE2StateSpace::StateType>()->getYaw(), -1.0);
    const srm::Pose2D p = poseFromState(*se2, t.get());
    EXPECT_EQ(p.x, 0.5);
    EXPECT_EQ(p.y, 0.75);
    EXPECT_EQ(p.yaw, -1.0);

    auto so2 = std::make_shared<ob::SO2StateSpace>();
    ob::ScopedState<> u(so2);
    EXPECT_THROW(fromState(*so2, u.get()), srm::InvalidArgument);
    EXPECT_THROW(toState(so2, Position(0.0, 0.0)), srm::InvalidArgument);
}

TEST(GridSetup, IndependentCheckCountsSamplesNearObstacles)
{
    const MapFile truth = wallWithGap();
    auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
    og::PathGeometric path(si);
    path.append(toState(si->getStateSpace(), Position(1.0025, 0.825)).get());
    path.append(toState(si->getStateSpace(), Position(3.0025, 0.825)).get());
    // Along a row of cell centres, samples every 0.01 m at x = 1.0025, 1.0125, ... (none on a cell edge or at a
    // tie): 5 in the wall cell [2.0, 2.05); for r = 0.15, 30 closer than 0.15 to its centre x = 2.025; with a
    // tolerance of 0.05, 20.
    EXPECT_EQ(countInvalidPathSamples(path, truth, 0.0, 0.0), 5u);
    EXPECT_EQ(countInvalidPathSamples(path, truth, 0.15, 0.0), 30u);
    EXPECT_EQ(countInvalidPathSamples(path, truth, 0.15, 0.05), 20u);
    // Through the unknown patch [0.0, 0.5) x [2.5, 3.0): unknown counts as an obstacle.
    og::PathGeometric unknown(si);
    unknown.append(toState(si->getStateSpace(), Position(-0.1975, 2.7)).get());
    unknown.append(toState(si->getStateSpace(), Position(0.8025, 2.7)).get());
    EXPECT_EQ(countInvalidPathSamples(unknown, truth, 0.0, 0.0), 50u);
    // Leaving the map.
    og::PathGeometric out(si);
    out.append(toState(si->getStateSpace(), Position(3.0, 1.5)).get());
    out.append(toState(si->getStateSpace(), Position(4.0, 1.5)).get());
    EXPECT_GE(countInvalidPathSamples(out, truth, 0.0, 0.0), 50u);
    EXPECT_THROW(countInvalidPathSamples(path, truth, 0.15, 0.0, 0.0), srm::InvalidArgument);
    EXPECT_THROW(countInvalidPathSamples(path, truth, -0.15, 0.0), srm::InvalidArgument);
}

TEST(GridSetup, SettleKnownEdgesDecidesWhatTheMapKnows)
{
    // 2 m x 2 m at 0.05 m: the lower half known (Free, with a wall at x in [1.0, 1.05) up to y = 0.8), the upper half
    // Unknown.
    GridGeometry g;
    g.resolution = 0.05;
    g.width = 40;
    g.height = 40;
    srm::OccupancyGrid grid(g);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x)
            grid.setLogOdds(Index(x, y), srm::logOdds(x == 20 && y < 16 ? 0.9 : 0.1));
    srm::DistanceField field(g, 2.0);
    field.compute([&grid](const Index &c) { return grid.state(c) == srm::CellState::Occupied; });
    auto ss = makeGridSetup(grid, field, 0.1);
    const auto &si = *ss->getSpaceInformation();

    srm::RoadMap roadMap;
    const std::size_t a = roadMap.addVertex(Position(0.3, 0.3)), b = roadMap.addVertex(Position(0.7, 0.3)),
                      c = roadMap.addVertex(Position(1.5, 0.3)), d = roadMap.addVertex(Position(0.3, 1.6)),
                      e = roadMap.addVertex(Position(1.5, 0.6)), f = roadMap.addVertex(Position(0.7, 0.5));
    roadMap.addEdge(a, b);                                // known Free: Valid
    roadMap.addEdge(b, c);                                // through the wall: Invalid
    roadMap.addEdge(a, d);                                // into the Unknown half, free: stays Unchecked
    roadMap.addEdge(b, e, srm::EdgeValidity::Valid);      // through the wall, but Valid: not looked at
    roadMap.addEdge(b, f, srm::EdgeValidity::Invalid);    // Invalid stays Invalid
    const SettledEdges settled = settleKnownEdges(roadMap, grid, si);
    EXPECT_EQ(settled.invalid, 1u);
    EXPECT_EQ(settled.valid, 1u);
    EXPECT_EQ(settled.unchecked, 1u);
    EXPECT_EQ(roadMap.edge(a, b)->validity, srm::EdgeValidity::Valid);
    EXPECT_EQ(roadMap.edge(b, c)->validity, srm::EdgeValidity::Invalid);
    EXPECT_EQ(roadMap.edge(a, d)->validity, srm::EdgeValidity::Unchecked);
    EXPECT_EQ(roadMap.edge(b, e)->validity, srm::EdgeValidity::Valid);
    EXPECT_EQ(roadMap.edge(b, f)->validity, srm::EdgeValidity::Invalid);
    // The Invalid edge no longer joins c to the rest: a search from a finds no path to c.
    EXPECT_FALSE(roadMap.dijkstra(a, c).has_value());
    EXPECT_TRUE(roadMap.dijkstra(a, d).has_value());

    // Idempotent: a second pass decides nothing new.
    const SettledEdges again = settleKnownEdges(roadMap, grid, si);
    EXPECT_EQ(again.invalid, 0u);
    EXPECT_EQ(again.valid, 0u);
    EXPECT_EQ(again.unchecked, 1u);
}
