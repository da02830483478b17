/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// NLoptPathOptimizer (COBYLA): the same variables, reward and constraints as CEM; runs, never worsens the input,
// returns valid paths within the length bound, honours the termination condition; compared with CEM on the corridor.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>

#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"
#include "srm/optimization/CEMPathOptimizer.h"
#include "srm/optimization/NLoptPathOptimizer.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace ev = srm::evaluation;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using srm::GridGeometry;
using srm::Index;
using srm::OccupancyGrid;
using srm::Pose2D;
using srm::Position;
using srm::planners::GridMap;
using namespace srm::optimization;

namespace
{
#ifdef NDEBUG
    /** \brief Release builds run the full workloads; Debug and sanitizer builds (tens of times slower) smaller ones
        with the same checks. */
    constexpr bool kOptimizedBuild = true;
#else
    constexpr bool kOptimizedBuild = false;
#endif

    struct QuietOmpl
    {
        QuietOmpl()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    } quietOmpl;

    constexpr double kRadius = 0.2;

    /** \brief 16 m x 8 m at 0.05 m: a known corridor (y in [3.4, 4.6], x in [0.5, 15.5], free cells at the lower
        clamping bound, walls one cell thick at the upper one) whose walls have three 1 m openings onto unexplored
        space (unknown cells): north at x in [4, 5] and [11, 12], south at x in [7.5, 8.5]. The map border is a known
        wall. Known cells are at the clamping bounds, so all the information lies in the unknown space. */
    OccupancyGrid corridorWithOpenings()
    {
        GridGeometry g;
        g.resolution = 0.05;
        g.width = 320;
        g.height = 160;
        OccupancyGrid grid(g);
        const double freeL = srm::logOdds(grid.sensorModel().clampingMin);
        const double wallL = srm::logOdds(grid.sensorModel().clampingMax);
        auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const Position c = g.cellCenter(Index(x, y));
                const bool border = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
                const bool corridor = in(c.x(), 0.5, 15.5) && in(c.y(), 3.4, 4.6);
                const bool northWall = in(c.y(), 4.6, 4.65) && in(c.x(), 0.45, 15.55);
                const bool southWall = in(c.y(), 3.35, 3.4) && in(c.x(), 0.45, 15.55);
                const bool endWall = (in(c.x(), 0.45, 0.5) || in(c.x(), 15.5, 15.55)) && in(c.y(), 3.35, 4.65);
                const bool opening =
                    (northWall && (in(c.x(), 4.0, 5.0) || in(c.x(), 11.0, 12.0))) || (southWall && in(c.x(), 7.5, 8.5));
                if (border || ((northWall || southWall || endWall) && !opening))
                    grid.setLogOdds(Index(x, y), wallL);
                else if (corridor)
                    grid.setLogOdds(Index(x, y), freeL);
            }
        return grid;
    }

    /** \brief The corridor's sensor: a full-circle lidar of 3.5 m range, like TurtleBot3's LDS-01. With a long range
        the union of the view cones through an opening, swept along the corridor, already covers most of the space
        behind it; with a short one, what lies beside an opening behind the wall is seen only from near it. */
    PathRewardOptions corridorRewardOptions()
    {
        PathRewardOptions o;
        o.rays.maxRange = 3.5;
        return o;
    }

    struct Scenario
    {
        OccupancyGrid grid;
        GridMap map;
        og::SimpleSetupPtr ss;
        PathRewardPtr reward;

        explicit Scenario(OccupancyGrid g, const PathRewardOptions &o = corridorRewardOptions())
          : grid(std::move(g))
          , map(GridMap::fromOccupancyGrid(grid))
          , ss(srm::planners::makeGridSetup(map, kRadius))
          , reward(std::make_shared<PathReward>(grid, o))
        {
        }

        const ob::SpaceInformationPtr &si() const
        {
            return ss->getSpaceInformation();
        }

        og::PathGeometric path(const std::vector<Position> &points) const
        {
            og::PathGeometric p(si());
            for (const Position &x : points)
                p.append(srm::planners::toState(si()->getStateSpace(), x).get());
            return p;
        }

        /** \brief Fine independent check (GridSetup.h): samples every 1 cm, brute force over obstacle cells. */
        std::size_t invalidSamples(const og::PathGeometric &p) const
        {
            return srm::planners::countInvalidPathSamples(
                p, map, kRadius, srm::planners::gridCheckerTolerance(map.geometry().resolution));
        }
    };

    /** \brief A sparse road-map-like path down the corridor: a zigzag of 8 via-points, ~6 % longer than the
        straight line. */
    std::vector<Position> corridorSparsePath()
    {
        std::vector<Position> p{Position(1.0, 4.0)};
        for (int i = 0; i < 8; ++i)
            p.emplace_back(2.5 + 1.5 * i, i % 2 == 0 ? 3.7 : 4.3);
        p.emplace_back(15.0, 4.0);
        return p;
    }

    /** \brief map1 after three scans along its south corridor. */
    OccupancyGrid scannedMap1()
    {
        const ev::RenderedMap rendered = ev::renderEmbeddedMap("map1", 0.05);
        const ev::World world(rendered.map);
        ev::LaserConfig config;
        config.rangeNoiseStdDev = 0.0;
        ev::Laser laser(config, 7);
        OccupancyGrid grid(rendered.map.geometry);
        for (const double x : {3.0, 7.5, 12.0})
            grid.integrateScan(laser.scan(world, Pose2D{x, 4.65, 0.0}));
        return grid;
    }

}  // namespace

TEST(NLoptOptions, ValidateNamesTheField)
{
    NLoptOptions o;
    EXPECT_NO_THROW(o.validate());
    o.initialStep = 0.0;
    try
    {
        o.validate();
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("initialStep"), std::string::npos) << e.what();
    }
    const Scenario s(corridorWithOpenings());
    EXPECT_THROW(NLoptPathOptimizer(s.si(), nullptr), srm::InvalidArgument);
    EXPECT_THROW(NLoptPathOptimizer(nullptr, s.reward), srm::InvalidArgument);
}

TEST(NLoptPathOptimizer, CorridorRunsAndNeverWorsens)
{
    const Scenario s(corridorWithOpenings());
    const og::PathGeometric sparse = s.path(corridorSparsePath());
    og::PathGeometric shortest = sparse;
    og::PathSimplifier(s.si()).simplifyMax(shortest);
    const PathEvaluation shortestEval = s.reward->evaluate(shortest);

    og::PathGeometric path = sparse;
    NLoptOptions o;
    o.maxEvaluations = kOptimizedBuild ? 1500 : 80;
    std::size_t observed = 0;
    o.observer = [&](const std::vector<Position> &p, double)
    {
        ++observed;
        EXPECT_LE(PathReward::pathLength(p), sparse.length() * (1 + 1e-12));
    };
    const PathOptimizationResult r = NLoptPathOptimizer(s.si(), s.reward, o).optimize(path, 30.0);

    og::PathGeometric cemPath = sparse;
    CEMOptions co;
    if (!kOptimizedBuild)
    {
        co.samplesPerIteration = 12;
        co.iterations = 5;
    }
    const PathOptimizationResult c = CEMPathOptimizer(s.si(), s.reward, co).optimize(cemPath, 30.0);
    std::printf(
        "[ corridor ] shortest: I %.1f, l %.2f, C %.2f | NLopt: I %.1f, l %.2f, C %.2f (%u evaluations, %zu "
        "feasible, %.2f s%s) | CEM: I %.1f, l %.2f, C %.2f (%.2f s)\n",
        shortestEval.information, shortestEval.length, shortestEval.reward, r.output.information, r.output.length,
        r.output.reward, r.iterations, r.samplesAccepted, r.time, r.converged ? ", converged" : "",
        c.output.information, c.output.length, c.output.reward, c.time);
    EXPECT_GT(r.iterations, 0u);
    EXPECT_EQ(observed, r.samplesAccepted);
    EXPECT_LE(r.output.reward, r.input.reward);
    EXPECT_LE(r.output.length, r.lengthBound * (1 + 1e-12));
    EXPECT_EQ(s.invalidSamples(path), 0u);
    EXPECT_NEAR(s.reward->evaluate(path).reward, r.output.reward, 1e-12);
    ASSERT_EQ(r.bestRewardPerIteration.size(), r.iterations);
    for (std::size_t i = 1; i < r.bestRewardPerIteration.size(); ++i)
        EXPECT_LE(r.bestRewardPerIteration[i], r.bestRewardPerIteration[i - 1]);
    if (r.improved)
    {
        EXPECT_LT(r.output.reward, r.input.reward);
    }
}

TEST(NLoptPathOptimizer, NeverWorseOnPartialMapPaths)
{
    const Scenario s(scannedMap1(), PathRewardOptions());
    const std::vector<std::vector<Position>> inputs{
        {Position(2.0, 4.65), Position(4.0, 4.3), Position(6.0, 5.0), Position(9.0, 4.4), Position(12.0, 4.9)},
        {Position(7.5, 4.65), Position(5.8, 4.2), Position(5.75, 3.0), Position(5.0, 2.0)},
    };
    NLoptOptions o;
    o.maxEvaluations = kOptimizedBuild ? 400 : 50;
    for (const auto &input : inputs)
    {
        og::PathGeometric path = s.path(input);
        ASSERT_EQ(s.invalidSamples(path), 0u);
        const PathOptimizationResult r = NLoptPathOptimizer(s.si(), s.reward, o).optimize(path, 30.0);
        std::printf(
            "[ map1 ] NLopt C %.2f -> %.2f, I %.1f -> %.1f, l %.2f -> %.2f (bound %.2f), %u evaluations, "
            "%.2f s\n",
            r.input.reward, r.output.reward, r.input.information, r.output.information, r.input.length, r.output.length,
            r.lengthBound, r.iterations, r.time);
        EXPECT_LE(r.output.reward, r.input.reward);
        EXPECT_LE(r.output.length, r.lengthBound * (1 + 1e-12));
        EXPECT_EQ(s.invalidSamples(path), 0u);
    }
    // Nothing to vary with two states.
    og::PathGeometric two = s.path({Position(2.0, 4.65), Position(12.0, 4.65)});
    const PathOptimizationResult r2 = NLoptPathOptimizer(s.si(), s.reward).optimize(two, 1.0);
    EXPECT_FALSE(r2.improved);
    EXPECT_EQ(r2.iterations, 0u);
}

TEST(NLoptPathOptimizer, Deterministic)
{
    const Scenario s(corridorWithOpenings());
    NLoptOptions o;
    o.maxEvaluations = kOptimizedBuild ? 150 : 30;
    auto run = [&]
    {
        og::PathGeometric path = s.path(corridorSparsePath());
        NLoptPathOptimizer(s.si(), s.reward, o).optimize(path, ob::plannerNonTerminatingCondition());
        return srm::planners::pathPositions(path);
    };
    const auto a = run(), b = run();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], b[i]) << i;
}

TEST(NLoptPathOptimizer, TightTerminationReturnsPromptlyWithAValidPath)
{
    const Scenario s(corridorWithOpenings());
    int calls = 0;
    const ob::PlannerTerminationCondition afterTen([&] { return ++calls > 10; });
    og::PathGeometric path = s.path(corridorSparsePath());
    const PathOptimizationResult r = NLoptPathOptimizer(s.si(), s.reward).optimize(path, afterTen);
    EXPECT_TRUE(r.terminated);
    EXPECT_LE(r.iterations, 10u);
    EXPECT_EQ(s.invalidSamples(path), 0u);
    EXPECT_LE(r.output.reward, r.input.reward);

    og::PathGeometric timed = s.path(corridorSparsePath());
    const auto t0 = std::chrono::steady_clock::now();
    const PathOptimizationResult rt = NLoptPathOptimizer(s.si(), s.reward).optimize(timed, 0.02);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(elapsed, kOptimizedBuild ? 1.0 : 5.0);
    EXPECT_EQ(s.invalidSamples(timed), 0u);
    EXPECT_LE(rt.output.reward, rt.input.reward);

    og::PathGeometric untouched = s.path(corridorSparsePath());
    const PathOptimizationResult r0 =
        NLoptPathOptimizer(s.si(), s.reward).optimize(untouched, ob::plannerAlwaysTerminatingCondition());
    EXPECT_TRUE(r0.terminated);
    EXPECT_FALSE(r0.improved);
    EXPECT_EQ(r0.iterations, 0u);
}
