/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Footprint and FootprintValidityChecker, and its agreement with the grid checker for a disc.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/planners/FootprintValidityChecker.h"
#include "srm/planners/GridMotionValidator.h"
#include "srm/planners/GridValidityChecker.h"

namespace ob = ompl::base;
using srm::GridGeometry;
using srm::Index;
using srm::Pose2D;
using srm::Position;
using srm::planners::Footprint;
using srm::planners::FootprintValidityChecker;
using srm::planners::GridMap;
using srm::planners::GridMotionValidator;
using srm::planners::GridValidityChecker;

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

    void fillBox(const GridGeometry &g, std::vector<std::uint8_t> &obs, int x0, int y0, int x1, int y1)
    {
        for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
            for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x)
                obs[g.linear(Index(x, y))] = 1;
    }

    /** \brief Random rectangles of obstacle cells. */
    std::vector<std::uint8_t> randomMap(const GridGeometry &g, ompl::RNG &rng, int rectangles, int maxSide)
    {
        std::vector<std::uint8_t> obs(g.cellCount(), 0);
        for (int k = 0; k < rectangles; ++k)
        {
            const int x = rng.uniformInt(0, g.width - 1), y = rng.uniformInt(0, g.height - 1);
            fillBox(g, obs, x, y, x + rng.uniformInt(0, maxSide - 1), y + rng.uniformInt(0, maxSide - 1));
        }
        return obs;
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

    Pose2D pose(double x, double y, double yaw = 0.0)
    {
        Pose2D p;
        p.x = x;
        p.y = y;
        p.yaw = yaw;
        return p;
    }
}  // namespace

// ------------------------------------------------------------------------------------------------ Footprint

TEST(Footprint, RejectsInvalidShapes)
{
    EXPECT_THROW(Footprint::disc(0.0), srm::InvalidArgument);
    EXPECT_THROW(Footprint::disc(-1.0), srm::InvalidArgument);
    EXPECT_THROW(Footprint::rectangle(0.5, 0.0), srm::InvalidArgument);
    EXPECT_THROW(Footprint::rectangle(0.5, 0.2, Position(std::nan(""), 0.0)), srm::InvalidArgument);
    EXPECT_THROW(Footprint::polygon({Position(0, 0), Position(1, 0)}), srm::InvalidArgument);
    // Collinear vertex, reflex corner, self-intersecting star.
    EXPECT_THROW(Footprint::polygon({Position(0, 0), Position(0.5, 0), Position(1, 0), Position(0, 1)}),
                 srm::InvalidArgument);
    try
    {
        Footprint::polygon({Position(0, 0), Position(1, 0), Position(0.3, 0.3), Position(0, 1)});
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("not strictly convex"), std::string::npos) << e.what();
    }
    std::vector<Position> star;
    for (int i = 0; i < 5; ++i)
        star.emplace_back(std::cos(i * 4.0 * M_PI / 5.0), std::sin(i * 4.0 * M_PI / 5.0));
    EXPECT_THROW(Footprint::polygon(star), srm::InvalidArgument);
}

TEST(Footprint, PolygonIsStoredCounterClockwise)
{
    const Footprint f = Footprint::polygon({Position(0, 0), Position(0, 1), Position(1, 0)});  // clockwise
    ASSERT_EQ(f.vertices().size(), 3u);
    double area2 = 0.0;
    for (std::size_t i = 0; i < 3; ++i)
    {
        const Position &a = f.vertices()[i], &b = f.vertices()[(i + 1) % 3];
        area2 += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_GT(area2, 0.0);
    EXPECT_DOUBLE_EQ(f.boundingRadius(), 1.0);
    EXPECT_DOUBLE_EQ(Footprint::disc(0.3).boundingRadius(), 0.3);
    EXPECT_DOUBLE_EQ(Footprint::rectangle(0.6, 0.8).boundingRadius(), 0.5);
    EXPECT_EQ(Footprint::rectangle(0.6, 0.8).kind(), Footprint::Kind::Rectangle);
}

// ------------------------------------------------------------------------------------------------ checker

TEST(FootprintValidityChecker, BoxesCoverExactlyTheObstacleCells)
{
    const GridGeometry g = makeGeometry(60, 50, 0.05, Position(-0.4, 0.35));
    ompl::RNG rng(4);
    const auto obs = randomMap(g, rng, 12, 10);
    auto si = makeSpace(g);
    FootprintValidityChecker checker(si, GridMap(g, obs), Footprint::disc(0.001));
    const auto cells = static_cast<std::size_t>(std::count(obs.begin(), obs.end(), std::uint8_t{1}));
    EXPECT_GT(checker.boxCount(), 0u);
    EXPECT_LT(checker.boxCount(), cells / 5);
    for (std::size_t i = 0; i < obs.size(); ++i)
    {
        const Position c = g.cellCenter(g.fromLinear(i));
        EXPECT_EQ(checker.isValidPose(pose(c.x(), c.y())), obs[i] == 0) << i;
    }
}

TEST(FootprintValidityChecker, DiscClearanceOfOneCell)
{
    const GridGeometry g = makeGeometry(40, 40);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    fillBox(g, obs, 20, 20, 20, 20);  // [1.0, 1.05] x [1.0, 1.05]
    auto si = makeSpace(g);
    FootprintValidityChecker checker(si, GridMap(g, obs), Footprint::disc(0.1));
    EXPECT_EQ(checker.getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
    EXPECT_NEAR(checker.clearanceAt(pose(1.5, 1.025)), 0.35, 1e-6);
    EXPECT_NEAR(checker.clearanceAt(pose(1.5, 1.5)), std::hypot(0.45, 0.45) - 0.1, 1e-6);
    EXPECT_TRUE(checker.isValidPose(pose(1.151, 1.025)));
    EXPECT_FALSE(checker.isValidPose(pose(1.149, 1.025)));
    EXPECT_LT(checker.clearanceAt(pose(1.12, 1.025)), 0.0);
    EXPECT_NEAR(checker.clearanceAt(pose(1.12, 1.025)), -0.03, 1e-4);  // penetration depth
    EXPECT_FALSE(checker.isValidPose(pose(-0.01, 1.0)));               // outside the map
    EXPECT_FALSE(checker.isValidPose(pose(2.0, 1.0)));
    EXPECT_LT(checker.clearanceAt(pose(-0.01, 1.0)), 0.0);
    ob::ScopedState<> s(si);
    setXY(s.get(), Position(1.5, 1.025));
    double d = 0.0;
    EXPECT_TRUE(checker.isValid(s.get(), d));
    EXPECT_NEAR(d, 0.35, 1e-6);
    EXPECT_NEAR(checker.clearance(s.get()), 0.35, 1e-6);

    FootprintValidityChecker empty(si, GridMap(g, std::vector<std::uint8_t>(g.cellCount(), 0)), Footprint::disc(0.1));
    EXPECT_EQ(empty.boxCount(), 0u);
    EXPECT_TRUE(empty.isValidPose(pose(1.0, 1.0)));
    EXPECT_EQ(empty.clearanceAt(pose(1.0, 1.0)), std::numeric_limits<double>::infinity());
}

TEST(FootprintValidityChecker, RectangleRotatesWithSE2Yaw)
{
    const GridGeometry g = makeGeometry(40, 40);
    std::vector<std::uint8_t> obs(g.cellCount(), 0);
    fillBox(g, obs, 20, 0, 20, 39);  // wall x in [1.0, 1.05]
    const GridMap map(g, obs);
    const Footprint rect = Footprint::rectangle(0.6, 0.2);
    auto si = makeSpace(g, true);
    FootprintValidityChecker checker(si, map, rect);
    ob::ScopedState<ob::SE2StateSpace> s(si);
    s->setXY(0.8, 1.0);
    s->setYaw(0.0);  // front edge at x = 1.1: in the wall
    EXPECT_FALSE(checker.isValid(s.get()));
    s->setYaw(M_PI / 2);  // x extent 0.7 .. 0.9
    EXPECT_TRUE(checker.isValid(s.get()));
    EXPECT_NEAR(checker.clearance(s.get()), 0.1, 1e-6);
    s->setYaw(M_PI);
    EXPECT_FALSE(checker.isValid(s.get()));

    // A real vector state places the footprint with yaw 0.
    auto siRv = makeSpace(g);
    FootprintValidityChecker rv(siRv, map, rect);
    ob::ScopedState<> r(siRv);
    setXY(r.get(), Position(0.8, 1.0));
    EXPECT_FALSE(rv.isValid(r.get()));
    setXY(r.get(), Position(0.69, 1.0));
    EXPECT_TRUE(rv.isValid(r.get()));

    // An offset rectangle, entirely behind the reference point: valid right next to the wall at yaw 0.
    FootprintValidityChecker behind(si, map, Footprint::rectangle(0.6, 0.2, Position(-0.35, 0.0)));
    s->setXY(0.99, 1.0);
    s->setYaw(0.0);
    EXPECT_TRUE(behind.isValid(s.get()));
    s->setYaw(M_PI);
    EXPECT_FALSE(behind.isValid(s.get()));
}

TEST(FootprintValidityChecker, PolygonMatchesRectangle)
{
    // The same shape as fcl::Box (rectangle) and as an extruded fcl::Convex (polygon).
    const GridGeometry g = makeGeometry(80, 80);
    ompl::RNG rng(8);
    const GridMap map(g, randomMap(g, rng, 15, 12));
    auto si = makeSpace(g, true);
    FootprintValidityChecker box(si, map, Footprint::rectangle(0.5, 0.3, Position(0.1, 0.05)));
    FootprintValidityChecker convex(
        si, map,
        Footprint::polygon({Position(-0.15, -0.1), Position(0.35, -0.1), Position(0.35, 0.2), Position(-0.15, 0.2)}));
    int disagreements = 0, valid = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Pose2D p = pose(rng.uniformReal(0.0, 4.0), rng.uniformReal(0.0, 4.0), rng.uniformReal(-M_PI, M_PI));
        const double cb = box.clearanceAt(p), cc = convex.clearanceAt(p);
        const bool vb = box.isValidPose(p), vc = convex.isValidPose(p);
        valid += vb ? 1 : 0;
        if (vb != vc)
        {
            ++disagreements;
            EXPECT_LT(std::abs(cb), 1e-6);  // only when touching
        }
        if (cb > 0.0 && cc > 0.0)
        {
            EXPECT_NEAR(cb, cc, 1e-5);
        }
    }
    EXPECT_EQ(disagreements, 0);
    EXPECT_GT(valid, 200);
}

TEST(FootprintValidityChecker, RebuildFollowsAViewMap)
{
    const GridGeometry g = makeGeometry(20, 20);
    srm::OccupancyGrid grid(g);
    srm::DistanceField field(g, 1.0);
    auto si = makeSpace(g);
    FootprintValidityChecker checker(si, GridMap::view(grid, field), Footprint::disc(0.1));
    EXPECT_TRUE(checker.isValidPose(pose(0.5, 0.5)));
    grid.setLogOdds(Index(11, 10), srm::logOdds(0.9));  // [0.55, 0.6] x [0.5, 0.55]
    EXPECT_TRUE(checker.isValidPose(pose(0.5, 0.5)));   // snapshot
    checker.rebuild();
    EXPECT_FALSE(checker.isValidPose(pose(0.5, 0.5)));
    EXPECT_EQ(checker.boxCount(), 1u);
}

// ------------------------------------------------------------------------------------------------ grid vs FCL

namespace
{
    /** \brief The random map of the comparison: 200 x 200 cells at 0.05 m, random rectangles. */
    struct ComparisonMap
    {
        GridGeometry g = makeGeometry(200, 200, 0.05, Position(-3.0, 1.5));
        std::vector<std::uint8_t> obs;
        explicit ComparisonMap(ompl::RNG &rng)
        {
            obs = randomMap(g, rng, 60, 25);
        }
    };
}  // namespace

TEST(FootprintValidityChecker, DiscAgreesWithGridCheckerOutsideTheBand)
{
    ompl::RNG rng(2024);
    const ComparisonMap m(rng);
    const GridMap map(m.g, m.obs);
    const double r = 0.18, diagonal = std::sqrt(2.0) * m.g.resolution;
    auto si = makeSpace(m.g);
    GridValidityChecker grid(si, map, r);
    FootprintValidityChecker fcl(si, map, Footprint::disc(r));
    ob::ScopedState<> s(si);
    int band = 0, outside = 0, validBoth = 0;
    for (int i = 0; i < 5000; ++i)
    {
        setXY(s.get(), Position(rng.uniformReal(-3.0, 7.0), rng.uniformReal(1.5, 11.5)));
        const bool vg = grid.isValid(s.get()), vf = fcl.isValid(s.get());
        const double cg = grid.clearance(s.get());
        if (vg != vf)
        {
            if (std::abs(cg) < diagonal)
                ++band;
            else
                ++outside;
        }
        if (vg && vf)
        {
            ++validBoth;
            EXPECT_LE(std::abs(cg - fcl.clearance(s.get())), diagonal + 1e-9);
        }
    }
    std::printf(
        "disc r = %.2f, %zu boxes: %d of 5000 states disagree, all within |clearance| < %.4f m; %d outside; "
        "%d valid for both\n",
        r, fcl.boxCount(), band, diagonal, outside, validBoth);
    ::testing::Test::RecordProperty("band_disagreements", band);
    EXPECT_EQ(outside, 0);
    EXPECT_GT(validBoth, 1000);
    EXPECT_LT(validBoth, 4500);
    EXPECT_LT(band, 250);  // a thin band: a few percent of the states
}

TEST(FootprintValidityChecker, DiscMotionsAgreeWithGridMotionValidatorOutsideTheBand)
{
    ompl::RNG rng(77);
    const ComparisonMap m(rng);
    const GridMap map(m.g, m.obs);
    const double r = 0.18, res = m.g.resolution, diagonal = std::sqrt(2.0) * res;
    auto siGrid = makeSpace(m.g);
    auto grid = std::make_shared<GridValidityChecker>(siGrid, map, r);
    siGrid->setStateValidityChecker(grid);
    siGrid->setMotionValidator(std::make_shared<GridMotionValidator>(siGrid, grid));
    siGrid->setup();
    auto siFcl = makeSpace(m.g);
    auto fcl = std::make_shared<FootprintValidityChecker>(siFcl, map, Footprint::disc(r));
    siFcl->setStateValidityChecker(fcl);
    const double step = 0.005;  // a tenth of a cell
    siFcl->setStateValidityCheckingResolution(step / siFcl->getMaximumExtent());
    siFcl->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(siFcl));
    siFcl->setup();

    ob::ScopedState<> a(siGrid), b(siGrid);
    int band = 0, outside = 0, valid = 0;
    const int motions = 2000;
    for (int i = 0; i < motions; ++i)
    {
        Position pa;
        do
        {
            pa = Position(rng.uniformReal(-3.0, 7.0), rng.uniformReal(1.5, 11.5));
            setXY(a.get(), pa);
        } while (!grid->isValid(a.get()) || !fcl->isValid(a.get()));
        Position pb;
        do
            pb = pa + Position(rng.uniformReal(-0.5, 0.5), rng.uniformReal(-0.5, 0.5));
        while (!m.g.worldToCell(pb));
        setXY(b.get(), pb);
        const bool vg = siGrid->checkMotion(a.get(), b.get());
        const bool vf = siFcl->checkMotion(a.get(), b.get());
        valid += vg && vf ? 1 : 0;
        if (vg == vf)
            continue;
        // The grid's smallest clearance along the motion: over every cell the segment crosses.
        double minClearance = std::numeric_limits<double>::infinity();
        srm::traverseSegment(m.g, pa, pb,
                             [&](const Index &c, double, double)
                             {
                                 minClearance = std::min(minClearance, map.isObstacle(c) ? -r : map.distance(c) - r);
                                 return true;
                             });
        if (std::abs(minClearance) < diagonal)
            ++band;
        else
            ++outside;
    }
    std::printf(
        "disc r = %.2f: %d of %d short motions disagree (grid traversal vs FCL every %.3f m), all within "
        "|clearance| < %.4f m; %d outside; %d valid for both\n",
        r, band, motions, step, diagonal, outside, valid);
    ::testing::Test::RecordProperty("band_motion_disagreements", band);
    EXPECT_EQ(outside, 0);
    EXPECT_GT(valid, motions / 5);
    EXPECT_LT(band, motions / 5);
}
