/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// GridMap, GridValidityChecker and GridMotionValidator.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/planners/GridMotionValidator.h"
#include "srm/planners/GridValidityChecker.h"

namespace ob = ompl::base;
using srm::GridGeometry;
using srm::Index;
using srm::Position;
using srm::planners::GridMap;
using srm::planners::GridMotionValidator;
using srm::planners::GridValidityChecker;
using srm::planners::UnknownCells;

namespace
{
    struct QuietOmpl
    {
        QuietOmpl()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    } quietOmpl;

    GridGeometry makeGeometry(int w, int h, double res = 0.05, Position origin = Position(0.0, 0.0))
    {
        GridGeometry g;
        g.resolution = res;
        g.origin = origin;
        g.width = w;
        g.height = h;
        return g;
    }

    /** \brief Obstacle flags with the inclusive cell box [x0, x1] x [y0, y1] set. */
    void fillBox(const GridGeometry &g, std::vector<std::uint8_t> &obs, int x0, int y0, int x1, int y1)
    {
        for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
            for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x)
                obs[g.linear(Index(x, y))] = 1;
    }

    ob::SpaceInformationPtr makeSpace(const GridGeometry &g, bool se2 = false)
    {
        ob::RealVectorBounds b(2);
        b.setLow(0, g.origin.x());
        b.setLow(1, g.origin.y());
        b.setHigh(0, g.maxCorner().x());
        b.setHigh(1, g.maxCorner().y());
        ob::StateSpacePtr space;
        if (se2)
        {
            auto s = std::make_shared<ob::SE2StateSpace>();
            s->setBounds(b);
            space = s;
        }
        else
        {
            auto s = std::make_shared<ob::RealVectorStateSpace>(2);
            s->setBounds(b);
            space = s;
        }
        return std::make_shared<ob::SpaceInformation>(space);
    }

    void setXY(ob::State *s, const Position &p)
    {
        s->as<ob::RealVectorStateSpace::StateType>()->values[0] = p.x();
        s->as<ob::RealVectorStateSpace::StateType>()->values[1] = p.y();
    }

    /** \brief Brute force: distance from the centre of p's cell to the nearest obstacle centre [m]. */
    double bruteDistance(const GridGeometry &g, const std::vector<std::uint8_t> &obs, const Position &p)
    {
        const Index c = *g.worldToCell(p);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < obs.size(); ++i)
            if (obs[i] != 0)
                best = std::min(best, (g.cellCenter(g.fromLinear(i)) - g.cellCenter(c)).norm());
        return best;
    }

    /** \brief A map 8 m x 4 m with a one-cell wall at x in [4.0, 4.05), full height. */
    struct WallMap
    {
        GridGeometry g = makeGeometry(160, 80);
        std::vector<std::uint8_t> obs = std::vector<std::uint8_t>(g.cellCount(), 0);
        WallMap()
        {
            fillBox(g, obs, 80, 0, 80, 79);
        }
    };
}  // namespace

// ------------------------------------------------------------------------------------------------ GridMap

TEST(GridMap, RejectsInconsistentInput)
{
    const GridGeometry g = makeGeometry(10, 10);
    EXPECT_THROW(GridMap(g, std::vector<std::uint8_t>(99, 0)), srm::InvalidArgument);
    EXPECT_THROW(GridMap(makeGeometry(0, 10), std::vector<std::uint8_t>()), srm::InvalidArgument);
    EXPECT_THROW(GridMap(g, std::vector<std::uint8_t>(100, 0), 0.0), srm::InvalidArgument);
    try
    {
        GridMap(g, std::vector<std::uint8_t>(7, 0));
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("7 obstacle flags"), std::string::npos) << e.what();
    }
}

TEST(GridMap, FromMapFileTreatsUnknownAsObstacle)
{
    srm::MapFile map;
    map.geometry = makeGeometry(4, 1);
    map.data = {0, 100, -1, 0};
    const GridMap m = GridMap::fromMapFile(map);
    EXPECT_FALSE(m.isObstacle(Index(0, 0)));
    EXPECT_TRUE(m.isObstacle(Index(1, 0)));
    EXPECT_TRUE(m.isObstacle(Index(2, 0)));
    EXPECT_FALSE(m.isObstacle(Index(3, 0)));
    EXPECT_DOUBLE_EQ(m.distance(Index(3, 0)), 0.05);
    EXPECT_FALSE(m.isView());
}

TEST(GridMap, FromOccupancyGridUnknownPolicy)
{
    srm::OccupancyGrid grid(makeGeometry(5, 1));  // all unknown
    grid.setLogOdds(Index(0, 0), srm::logOdds(0.2));
    grid.setLogOdds(Index(1, 0), srm::logOdds(0.9));
    ASSERT_EQ(grid.state(Index(0, 0)), srm::CellState::Free);
    ASSERT_EQ(grid.state(Index(1, 0)), srm::CellState::Occupied);
    const GridMap optimistic = GridMap::fromOccupancyGrid(grid);
    const GridMap conservative = GridMap::fromOccupancyGrid(grid, UnknownCells::Obstacle);
    EXPECT_FALSE(optimistic.isObstacle(Index(0, 0)));
    EXPECT_TRUE(optimistic.isObstacle(Index(1, 0)));
    EXPECT_FALSE(optimistic.isObstacle(Index(4, 0)));
    EXPECT_DOUBLE_EQ(optimistic.distance(Index(4, 0)), 3 * 0.05);
    EXPECT_TRUE(conservative.isObstacle(Index(4, 0)));
    EXPECT_FALSE(conservative.isObstacle(Index(0, 0)));
    EXPECT_DOUBLE_EQ(conservative.distance(Index(0, 0)), 0.05);
}

TEST(GridMap, ViewFollowsTheLiveGrid)
{
    const GridGeometry g = makeGeometry(20, 20);
    srm::OccupancyGrid grid(g);
    srm::DistanceField field(g, 1.0);
    auto obstacle = [&grid](const Index &c) { return grid.state(c) == srm::CellState::Occupied; };
    field.compute(obstacle);
    const GridMap view = GridMap::view(grid, field);
    EXPECT_TRUE(view.isView());
    auto si = makeSpace(g);
    GridValidityChecker checker(si, view, 0.12);
    const Position p = g.cellCenter(Index(10, 10));
    EXPECT_TRUE(checker.isValidPosition(p));  // unknown space is free in a view
    grid.setLogOdds(Index(11, 10), srm::logOdds(0.9));
    field.update(obstacle, Index(11, 10), Index(11, 10));
    EXPECT_FALSE(checker.isValidPosition(p));
    EXPECT_NEAR(checker.clearanceAt(p), 0.05 - 0.12, 1e-12);

    srm::DistanceField other(makeGeometry(10, 10), 1.0);
    EXPECT_THROW(GridMap::view(grid, other), srm::InvalidArgument);
}

// ------------------------------------------------------------------------------------------------ checker

TEST(GridValidityChecker, FreeOccupiedOutOfBoundsAndNearWall)
{
    const GridGeometry g = makeGeometry(40, 40, 0.05, Position(1.0, -2.0));
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    fillBox(g, obs, 20, 0, 20, 39);  // wall x in [2.0, 2.05)
    auto si = makeSpace(g);
    GridValidityChecker checker(si, GridMap(g, obs), 0.12);
    EXPECT_EQ(si->getStateSpace()->getType(), ob::STATE_SPACE_REAL_VECTOR);
    ob::ScopedState<> s(si);
    auto at = [&](double x, double y)
    {
        setXY(s.get(), Position(x, y));
        return checker.isValid(s.get());
    };
    EXPECT_TRUE(at(1.3, -1.0));           // free, far from the wall
    EXPECT_FALSE(at(2.02, -1.0));         // in the wall
    EXPECT_FALSE(at(0.99, -1.0));         // left of the map
    EXPECT_FALSE(at(1.5, -2.01));         // below the map
    EXPECT_FALSE(at(3.0, -1.0));          // right of the map (max corner is outside: cells are half-open)
    EXPECT_FALSE(at(1.5, std::nan("")));  // not finite
    EXPECT_FALSE(at(1.92, -1.0));         // cell 18: 0.10 m to the wall's centres, < 0.12
    EXPECT_TRUE(at(1.87, -1.0));          // cell 17: 0.15 m
    EXPECT_TRUE(at(2.17, -1.0));          // cell 23 on the other side: 0.15 m
    EXPECT_FALSE(at(2.12, -1.0));         // cell 22: 0.10 m

    setXY(s.get(), Position(1.87, -1.0));
    EXPECT_NEAR(checker.clearance(s.get()), 0.15 - 0.12, 1e-12);
    double d = 0.0;
    EXPECT_TRUE(checker.isValid(s.get(), d));
    EXPECT_NEAR(d, 0.03, 1e-12);
    setXY(s.get(), Position(2.02, -1.0));
    EXPECT_NEAR(checker.clearance(s.get()), -0.12, 1e-12);
    EXPECT_FALSE(checker.isValid(s.get(), d));
    EXPECT_NEAR(d, -0.12, 1e-12);
    setXY(s.get(), Position(0.5, -1.0));
    EXPECT_NEAR(checker.clearance(s.get()), -0.12, 1e-12);
    EXPECT_EQ(checker.getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::APPROXIMATE);
}

TEST(GridValidityChecker, PointRobotOnlyRejectsObstacleCells)
{
    const GridGeometry g = makeGeometry(10, 10);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    fillBox(g, obs, 5, 5, 5, 5);
    GridValidityChecker checker(makeSpace(g), GridMap(g, obs), 0.0);
    EXPECT_FALSE(checker.isValidPosition(g.cellCenter(Index(5, 5))));
    EXPECT_TRUE(checker.isValidPosition(g.cellCenter(Index(5, 6))));
    // Cell (5, 5) covers [0.25, 0.30) x [0.25, 0.30).
    EXPECT_FALSE(checker.isValidPosition(Position(0.2501, 0.2999)));
    EXPECT_TRUE(checker.isValidPosition(Position(0.3001, 0.2999)));
    EXPECT_TRUE(checker.isValidPosition(Position(0.2499, 0.27)));
}

TEST(GridValidityChecker, ClearanceMatchesBruteForce)
{
    const GridGeometry g = makeGeometry(60, 50, 0.05, Position(-1.0, 0.5));
    ompl::RNG rng(7);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    for (int k = 0; k < 8; ++k)
    {
        const int x = rng.uniformInt(0, g.width - 1), y = rng.uniformInt(0, g.height - 1);
        fillBox(g, obs, x, y, x + rng.uniformInt(0, 6), y + rng.uniformInt(0, 6));
    }
    const double r = 0.12;  // not a distance between cell centres: no ties
    auto si = makeSpace(g);
    GridValidityChecker checker(si, GridMap(g, obs), r);
    ob::ScopedState<> s(si);
    int valid = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Position p(rng.uniformReal(g.origin.x(), g.maxCorner().x() - 1e-9),
                         rng.uniformReal(g.origin.y(), g.maxCorner().y() - 1e-9));
        setXY(s.get(), p);
        const double expected = bruteDistance(g, obs, p) - r;
        const bool onObstacle = obs[g.linear(*g.worldToCell(p))] != 0;
        EXPECT_NEAR(checker.clearance(s.get()), onObstacle ? -r : expected, 1e-9) << p.transpose();
        EXPECT_EQ(checker.isValid(s.get()), expected >= 0.0) << p.transpose();
        valid += checker.isValid(s.get()) ? 1 : 0;
    }
    EXPECT_GT(valid, 200);
    EXPECT_LT(valid, 1900);
}

TEST(GridValidityChecker, UncheckedCellTestAgreesWithIsCellValid)
{
    // Radii at and between cell-centre distances (ties included), with a truncated and an untruncated field.
    const GridGeometry g = makeGeometry(40, 30, 0.05);
    ompl::RNG rng(11);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    for (int k = 0; k < 6; ++k)
    {
        const int x = rng.uniformInt(0, g.width - 1), y = rng.uniformInt(0, g.height - 1);
        fillBox(g, obs, x, y, x + rng.uniformInt(0, 4), y + rng.uniformInt(0, 4));
    }
    auto si = makeSpace(g);
    for (const double maxDistance : {0.4, 2.0})
        for (const double r : {0.0, 0.05, 0.0707106781186548, 0.1, 0.12, 0.15, 0.2, 0.35, 0.4})
        {
            GridValidityChecker checker(si, GridMap(g, obs, maxDistance), r);
            int valid = 0;
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const Index c(x, y);
                    ASSERT_EQ(checker.isCellValidUnchecked(c), checker.isCellValid(c))
                        << "cell " << x << ", " << y << " radius " << r << " max distance " << maxDistance;
                    valid += checker.isCellValid(c) ? 1 : 0;
                }
            EXPECT_GT(valid, 0) << r;
        }
}

TEST(GridValidityChecker, SE2StatesIgnoreYaw)
{
    const GridGeometry g = makeGeometry(40, 40);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    fillBox(g, obs, 10, 10, 25, 12);
    const GridMap map(g, obs);
    auto siRv = makeSpace(g);
    auto siSe2 = makeSpace(g, true);
    GridValidityChecker rv(siRv, map, 0.2);
    GridValidityChecker se2(siSe2, map, 0.2);
    EXPECT_EQ(se2.spaceType(), srm::planners::PlanarSpaceType::SE2);
    ob::ScopedState<ob::SE2StateSpace> s(siSe2);
    ob::ScopedState<> r(siRv);
    ompl::RNG rng(3);
    for (int i = 0; i < 500; ++i)
    {
        const Position p(rng.uniformReal(0.0, 2.0), rng.uniformReal(0.0, 2.0));
        setXY(r.get(), p);
        s->setXY(p.x(), p.y());
        for (const double yaw : {0.0, 1.0, -2.5})
        {
            s->setYaw(yaw);
            EXPECT_EQ(se2.isValid(s.get()), rv.isValid(r.get()));
            EXPECT_EQ(se2.clearance(s.get()), rv.clearance(r.get()));
        }
    }
}

TEST(GridValidityChecker, RejectsBadArguments)
{
    const GridGeometry g = makeGeometry(10, 10);
    const GridMap map(g, std::vector<std::uint8_t>(g.cellCount(), 0), 0.3);
    auto si = makeSpace(g);
    EXPECT_THROW(GridValidityChecker(si, map, -0.1), srm::InvalidArgument);
    EXPECT_THROW(GridValidityChecker(si, map, std::nan("")), srm::InvalidArgument);
    EXPECT_THROW(GridValidityChecker(si, map, 0.5), srm::InvalidArgument);  // field truncated at 0.3
    EXPECT_NO_THROW(GridValidityChecker(si, map, 0.3));
    auto so2 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SO2StateSpace>());
    EXPECT_THROW(GridValidityChecker(so2, map, 0.1), srm::InvalidArgument);
    auto rv1 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(1));
    EXPECT_THROW(GridValidityChecker(rv1, map, 0.1), srm::InvalidArgument);
}

// ------------------------------------------------------------------------------------------------ motions

TEST(GridMotionValidator, ThinWallIsNeverCrossed)
{
    const WallMap w;
    for (const double r : {0.0, 0.1})
    {
        auto si = makeSpace(w.g);
        auto checker = std::make_shared<GridValidityChecker>(si, GridMap(w.g, w.obs), r);
        si->setStateValidityChecker(checker);
        auto mv = std::make_shared<GridMotionValidator>(si);  // finds the grid checker in si
        si->setMotionValidator(mv);
        si->setup();
        ompl::RNG rng(11);
        ob::ScopedState<> a(si), b(si), last(si);
        // The first column the robot may not enter: the wall (column 80, x = 4.0) for a point, column 79
        // (x = 3.95) for r = 0.1, whose centre is 0.05 m from the wall's.
        const double barrier = r > 0.0 ? 3.95 : 4.0;
        for (int i = 0; i < 1000; ++i)
        {
            setXY(a.get(), Position(rng.uniformReal(0.1, 3.5), rng.uniformReal(0.0, 3.999)));
            setXY(b.get(), Position(rng.uniformReal(4.5, 7.9), rng.uniformReal(0.0, 3.999)));
            ASSERT_TRUE(checker->isValid(a.get()));
            ASSERT_TRUE(checker->isValid(b.get()));
            const bool forward = rng.uniform01() < 0.5;
            const ob::State *s1 = forward ? a.get() : b.get();
            const ob::State *s2 = forward ? b.get() : a.get();
            ASSERT_FALSE(si->checkMotion(s1, s2)) << "r " << r << " trial " << i;

            std::pair<ob::State *, double> lastValid(last.get(), -1.0);
            ASSERT_FALSE(mv->checkMotion(s1, s2, lastValid));
            ASSERT_GT(lastValid.second, 0.0);
            ASSERT_LT(lastValid.second, 1.0);
            const Position p = checker->position(last.get());
            // Just before the barrier: inside the last valid column, within a hundredth of a cell of its edge.
            if (forward)
            {
                EXPECT_LT(p.x(), barrier);
                EXPECT_GT(p.x(), barrier - 0.01 * 0.05 - 1e-9);
            }
            else
            {
                const double other = r > 0.0 ? 4.1 : 4.05;  // left edge of the first valid column right of the wall
                EXPECT_GE(p.x(), other);
                EXPECT_LT(p.x(), other + 0.01 * 0.05 + 1e-9);
            }
            EXPECT_TRUE(checker->isValid(last.get()));
            EXPECT_TRUE(mv->checkMotion(s1, last.get()));
            // The state is where the returned fraction puts it.
            ob::ScopedState<> expected(si);
            si->getStateSpace()->interpolate(s1, s2, lastValid.second, expected.get());
            EXPECT_LT(si->distance(expected.get(), last.get()), 1e-12);
        }
        EXPECT_EQ(mv->getInvalidMotionCount(), 2000u);
    }
}

TEST(GridMotionValidator, CoarseDiscreteMotionValidatorJumpsTheWall)
{
    // Motivation: OMPL's DiscreteMotionValidator samples every longestValidSegmentFraction * maximum extent
    // (default 1%: 0.089 m on this 8 m x 4 m map), so it steps over a 0.05 m wall on about 40% of crossings.
    const WallMap w;
    auto si = makeSpace(w.g);
    auto checker = std::make_shared<GridValidityChecker>(si, GridMap(w.g, w.obs), 0.0);
    si->setStateValidityChecker(checker);
    si->setup();  // OMPL's default motion validator: DiscreteMotionValidator
    ASSERT_NE(std::dynamic_pointer_cast<ob::DiscreteMotionValidator>(si->getMotionValidator()), nullptr);
    GridMotionValidator grid(si, checker);
    ompl::RNG rng(5);
    ob::ScopedState<> a(si), b(si);
    int jumped = 0;
    for (int i = 0; i < 1000; ++i)
    {
        setXY(a.get(), Position(rng.uniformReal(0.1, 3.5), rng.uniformReal(0.0, 3.999)));
        setXY(b.get(), Position(rng.uniformReal(4.5, 7.9), rng.uniformReal(0.0, 3.999)));
        jumped += si->checkMotion(a.get(), b.get()) ? 1 : 0;
        EXPECT_FALSE(grid.checkMotion(a.get(), b.get()));
    }
    std::printf("DiscreteMotionValidator at OMPL's default resolution accepted %d of 1000 wall crossings\n", jumped);
    EXPECT_GT(jumped, 100);
}

TEST(GridMotionValidator, FreeMotionsAreAccepted)
{
    const WallMap w;
    auto si = makeSpace(w.g);
    auto checker = std::make_shared<GridValidityChecker>(si, GridMap(w.g, w.obs), 0.1);
    GridMotionValidator mv(si, checker);
    ompl::RNG rng(2);
    ob::ScopedState<> a(si), b(si), last(si);
    for (int i = 0; i < 1000; ++i)
    {
        // Both in the left half, away from the wall's band (x < 3.95).
        setXY(a.get(), Position(rng.uniformReal(0.0, 3.9499), rng.uniformReal(0.0, 3.999)));
        setXY(b.get(), Position(rng.uniformReal(0.0, 3.9499), rng.uniformReal(0.0, 3.999)));
        EXPECT_TRUE(mv.checkMotion(a.get(), b.get()));
        std::pair<ob::State *, double> lastValid(last.get(), -1.0);
        EXPECT_TRUE(mv.checkMotion(a.get(), b.get(), lastValid));
        EXPECT_EQ(lastValid.second, -1.0);  // untouched on success
    }
    // Along cell edges, through cell corners, zero length.
    setXY(a.get(), Position(0.5, 0.5));
    setXY(b.get(), Position(3.5, 0.5));
    EXPECT_TRUE(mv.checkMotion(a.get(), b.get()));
    setXY(b.get(), Position(3.5, 3.5));
    EXPECT_TRUE(mv.checkMotion(a.get(), b.get()));
    EXPECT_TRUE(mv.checkMotion(a.get(), a.get()));
    EXPECT_EQ(mv.getValidMotionCount(), 2003u);
    EXPECT_EQ(mv.getInvalidMotionCount(), 0u);
}

TEST(GridMotionValidator, MotionLeavingTheMapIsInvalid)
{
    const GridGeometry g = makeGeometry(40, 40);  // 2 m x 2 m, no obstacles
    auto si = makeSpace(g);
    auto checker =
        std::make_shared<GridValidityChecker>(si, GridMap(g, std::vector<std::uint8_t>(g.cellCount(), 0)), 0.1);
    GridMotionValidator mv(si, checker);
    ob::ScopedState<> a(si), b(si), last(si);
    setXY(a.get(), Position(1.0, 1.0));
    setXY(b.get(), Position(3.0, 1.0));
    EXPECT_FALSE(mv.checkMotion(a.get(), b.get()));
    std::pair<ob::State *, double> lastValid(last.get(), -1.0);
    EXPECT_FALSE(mv.checkMotion(a.get(), b.get(), lastValid));
    EXPECT_NEAR(lastValid.second, 0.5, 1e-3);
    EXPECT_LT(lastValid.second, 0.5);
    EXPECT_TRUE(checker->isValid(last.get()));
    setXY(b.get(), Position(2.0, 1.0));  // exactly on the max edge: outside (cells are half-open)
    EXPECT_FALSE(mv.checkMotion(a.get(), b.get()));
    setXY(b.get(), Position(1.9999, 1.0));
    EXPECT_TRUE(mv.checkMotion(a.get(), b.get()));
}

TEST(GridMotionValidator, InvalidStartGivesTimeZero)
{
    const WallMap w;
    auto si = makeSpace(w.g);
    auto checker = std::make_shared<GridValidityChecker>(si, GridMap(w.g, w.obs), 0.0);
    GridMotionValidator mv(si, checker);
    ob::ScopedState<> a(si), b(si), last(si);
    setXY(a.get(), Position(4.02, 1.0));  // in the wall
    setXY(b.get(), Position(1.0, 1.0));
    std::pair<ob::State *, double> lastValid(last.get(), -1.0);
    EXPECT_FALSE(mv.checkMotion(a.get(), b.get(), lastValid));
    EXPECT_EQ(lastValid.second, 0.0);
    EXPECT_EQ(checker->position(last.get()), Position(4.02, 1.0));
    std::pair<ob::State *, double> noState(nullptr, -1.0);
    setXY(a.get(), Position(3.0, 1.0));
    setXY(b.get(), Position(5.0, 1.0));
    EXPECT_FALSE(mv.checkMotion(a.get(), b.get(), noState));
    EXPECT_NEAR(noState.second, 0.5, 1e-3);
}

TEST(GridMotionValidator, RequiresAGridChecker)
{
    const GridGeometry g = makeGeometry(10, 10);
    auto si = makeSpace(g);
    si->setStateValidityChecker([](const ob::State *) { return true; });
    EXPECT_THROW(GridMotionValidator{si}, srm::InvalidArgument);
    EXPECT_THROW(GridMotionValidator(si, nullptr), srm::InvalidArgument);
}

TEST(GridMotionValidator, AgreesWithCellTraversalOnRandomMaps)
{
    // Every motion is valid exactly when every cell its segment crosses is valid (and both ends are inside).
    const GridGeometry g = makeGeometry(80, 60, 0.05, Position(0.3, -0.7));
    ompl::RNG rng(19);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    for (int k = 0; k < 15; ++k)
    {
        const int x = rng.uniformInt(0, g.width - 1), y = rng.uniformInt(0, g.height - 1);
        fillBox(g, obs, x, y, x + rng.uniformInt(0, 4), y + rng.uniformInt(0, 4));
    }
    auto si = makeSpace(g);
    auto checker = std::make_shared<GridValidityChecker>(si, GridMap(g, obs), 0.07);
    GridMotionValidator mv(si, checker);
    ob::ScopedState<> a(si), b(si);
    int valid = 0;
    for (int i = 0; i < 500; ++i)
    {
        Position pa, pb;
        do
            pa = Position(rng.uniformReal(0.3, 4.3), rng.uniformReal(-0.7, 2.3));
        while (!checker->isValidPosition(pa));
        pb = pa + Position(rng.uniformReal(-1.0, 1.0), rng.uniformReal(-1.0, 1.0));
        setXY(a.get(), pa);
        setXY(b.get(), pb);
        // Dense sampling: every 1/100 of a cell must be valid if the motion is.
        const bool ok = mv.checkMotion(a.get(), b.get());
        const int n = static_cast<int>(std::ceil((pb - pa).norm() / (0.01 * g.resolution))) + 1;
        bool dense = true;
        for (int j = 0; j <= n && dense; ++j)
            dense = checker->isValidPosition(pa + (static_cast<double>(j) / n) * (pb - pa));
        if (ok)
        {
            EXPECT_TRUE(dense) << pa.transpose() << " -> " << pb.transpose();
        }
        // The converse can fail only when the segment clips a cell corner between two samples.
        valid += ok ? 1 : 0;
    }
    EXPECT_GT(valid, 25);
}
