/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PathReward: the exact reward C(P) = -I(P, t) exp(-lambda l(P)), its scan schedule, and the fast evaluation's
// error against the exact one; PathConstraints and subdividePath().

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace ev = srm::evaluation;
namespace og = ompl::geometric;
using srm::GainRays;
using srm::GridGeometry;
using srm::Index;
using srm::OccupancyGrid;
using srm::Pose2D;
using srm::Position;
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

    /** \brief map1 (0.05 m) after three noiseless laser scans along its south corridor (y = 4.65 m): a realistic
        partial map, known corridor, partly seen rooms behind the doors, unknown elsewhere. */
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

    const OccupancyGrid &map1Grid()
    {
        static const OccupancyGrid grid = scannedMap1();
        return grid;
    }

    double kendallTau(const std::vector<double> &a, const std::vector<double> &b)
    {
        double concordant = 0.0, discordant = 0.0;
        for (std::size_t i = 0; i < a.size(); ++i)
            for (std::size_t j = i + 1; j < a.size(); ++j)
            {
                const double s = (a[i] - a[j]) * (b[i] - b[j]);
                if (s > 0.0)
                    concordant += 1.0;
                else if (s < 0.0)
                    discordant += 1.0;
            }
        return (concordant - discordant) / std::max(1.0, concordant + discordant);
    }
}  // namespace

TEST(PathRewardOptions, ValidateNamesTheField)
{
    PathRewardOptions o;
    EXPECT_NO_THROW(o.validate());
    o.scanSpacing = 0.0;
    try
    {
        o.validate();
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("scanSpacing"), std::string::npos) << e.what();
    }
    o = PathRewardOptions();
    o.lambda = -1.0;
    EXPECT_THROW(PathReward(map1Grid(), o), srm::InvalidArgument);
    o = PathRewardOptions();
    o.rays.fov = 7.0;
    EXPECT_THROW(o.validate(), srm::InvalidArgument);
    o = PathRewardOptions();
    o.latticeCells = 0;
    EXPECT_THROW(o.validate(), srm::InvalidArgument);
}

TEST(PathReward, SingleExactScanEqualsInformationGain)
{
    const OccupancyGrid &grid = map1Grid();
    PathRewardOptions o;
    o.clampNegativeGain = false;
    const PathReward reward(grid, o);
    GainRays rays;
    for (const Position &x : {Position(3.0, 4.65), Position(5.8, 4.2), Position(9.0, 3.0), Position(1.0, 8.0)})
        for (const double yaw : {0.0, 0.7})
        {
            rays.yaw = yaw;
            const double expected = grid.informationGain(x, rays);
            EXPECT_NEAR(reward.scanInformation(x, yaw, Evaluation::Exact), expected, 1e-9 * std::max(1.0, expected))
                << x.transpose();
        }
    EXPECT_EQ(reward.scanInformation(Position(-100.0, 0.0)), 0.0);
}

TEST(PathReward, ClampedGainIsNeverNegative)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.width = 10;
    g.height = 10;
    OccupancyGrid grid(g);
    const srm::SensorModel &m = grid.sensorModel();
    grid.setLogOdds(Index(1, 1), srm::logOdds(m.clampingMin));  // well-known free
    grid.setLogOdds(Index(2, 1), srm::logOdds(m.clampingMax));  // well-known occupied
    grid.setLogOdds(Index(3, 1), srm::logOdds(m.probMiss));     // seen free once
    PathRewardOptions o;
    o.clampNegativeGain = false;
    const PathReward raw(grid, o);
    const PathReward clamped(grid);
    // At the lower clamping bound a miss changes nothing and a hit raises the entropy: the expectation is negative.
    EXPECT_LT(raw.cellGain(Index(1, 1)), 0.0);
    EXPECT_LT(raw.cellGain(Index(2, 1)), 0.0);
    EXPECT_EQ(clamped.cellGain(Index(1, 1)), 0.0);
    EXPECT_EQ(clamped.cellGain(Index(2, 1)), 0.0);
    EXPECT_GT(clamped.cellGain(Index(3, 1)), 0.0);
    EXPECT_EQ(clamped.cellGain(Index(3, 1)), raw.cellGain(Index(3, 1)));
    // Unknown cells: H(0.5) - 0.5 H(0.7) - 0.5 H(0.4).
    const double unknown = 1.0 - 0.5 * srm::binaryEntropy(0.7) - 0.5 * srm::binaryEntropy(0.4);
    EXPECT_NEAR(clamped.cellGain(Index(5, 5)), unknown, 1e-6);
    EXPECT_GT(clamped.cellGain(Index(5, 5)), clamped.cellGain(Index(3, 1)));
    EXPECT_EQ(clamped.cellGain(Index(-1, 0)), 0.0);
    EXPECT_TRUE(clamped.isOpaque(Index(2, 1)));
    EXPECT_FALSE(clamped.isOpaque(Index(5, 5)));
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
            EXPECT_GE(clamped.cellGain(Index(x, y)), 0.0);
}

TEST(PathReward, ScansEveryDeltaSAndAtTheEnd)
{
    PathRewardOptions o;
    o.scanSpacing = 0.5;
    o.rays.fov = M_PI;  // limited: poses face the direction of travel
    const PathReward reward(map1Grid(), o);
    // 1.2 m east, then 1.1 m north: scans at s = 0.5, 1.0, 1.5, 2.0 and at the end (2.3).
    const std::vector<Position> path{Position(2.0, 4.5), Position(3.2, 4.5), Position(3.2, 5.6)};
    const std::vector<Pose2D> poses = reward.scanPoses(path);
    ASSERT_EQ(poses.size(), 5u);
    const double xs[] = {2.5, 3.0, 3.2, 3.2, 3.2};
    const double ys[] = {4.5, 4.5, 4.8, 5.3, 5.6};
    for (std::size_t i = 0; i < 5; ++i)
    {
        EXPECT_NEAR(poses[i].x, xs[i], 1e-12) << i;
        EXPECT_NEAR(poses[i].y, ys[i], 1e-12) << i;
    }
    EXPECT_NEAR(poses[0].yaw, 0.0, 1e-12);
    EXPECT_NEAR(poses[2].yaw, M_PI / 2, 1e-12);
    EXPECT_NEAR(poses[4].yaw, M_PI / 2, 1e-12);

    o.scanAtStart = true;
    const PathReward withStart(map1Grid(), o);
    EXPECT_EQ(withStart.scanPoses(path).size(), 6u);
    // A length that is a multiple of Delta s ends with one scan at the end, not two.
    EXPECT_EQ(reward.scanPoses({Position(2.0, 4.5), Position(3.0, 4.5)}).size(), 2u);
    EXPECT_EQ(reward.scanPoses({Position(2.0, 4.5)}).size(), 1u);
    EXPECT_TRUE(reward.scanPoses({}).empty());
}

TEST(PathReward, RevisitedCellsCountOnce)
{
    const PathReward reward(map1Grid());
    const Position a(3.0, 4.4), b(4.0, 4.4);
    // There and back: scans at the middle, at b, at the middle again and at a; the union is the one of the
    // three distinct positions, so I equals that of a -> b with a scan at its start.
    const PathEvaluation back = reward.evaluate({a, b, a});
    PathRewardOptions o;
    o.scanAtStart = true;
    const PathReward withStart(map1Grid(), o);
    const PathEvaluation once = withStart.evaluate({a, b});
    EXPECT_EQ(back.scans, 4u);
    EXPECT_EQ(once.scans, 3u);
    EXPECT_NEAR(back.information, once.information, 1e-9 * once.information);
    // ... and the longer path has the worse reward: C = -I exp(-lambda l).
    EXPECT_GT(back.reward, once.reward);
    EXPECT_NEAR(back.reward, -back.information * std::exp(-0.2 * 2.0), 1e-9);
    // The union is below the sum of the scans.
    double sum = 0.0;
    for (const Pose2D &p : reward.scanPoses({a, b, a}))
        sum += reward.scanInformation(p.position(), p.yaw);
    EXPECT_LT(back.information, sum);
    EXPECT_GT(back.information, 0.0);
}

TEST(PathReward, EmptyAndDegeneratePaths)
{
    const PathReward reward(map1Grid());
    const PathEvaluation e = reward.evaluate(std::vector<Position>{});
    EXPECT_EQ(e.information, 0.0);
    EXPECT_EQ(e.reward, 0.0);
    const PathEvaluation point = reward.evaluate({Position(3.0, 4.4), Position(3.0, 4.4)});
    EXPECT_EQ(point.scans, 1u);
    EXPECT_EQ(point.length, 0.0);
    EXPECT_NEAR(point.information, reward.scanInformation(Position(3.0, 4.4)), 1e-12);
}

/** The fast evaluation against the exact one, on 60 random paths (12 in Debug builds) of the partial map: relative
   error of I and agreement of the ranking (Kendall's tau). Prints the numbers and the speed-up (not asserted). */
TEST(PathReward, FastAgreesWithExact)
{
    const PathReward reward(map1Grid());
    ompl::RNG rng(11);
    std::vector<std::vector<Position>> paths;
    for (int k = 0; k < (kOptimizedBuild ? 60 : 12); ++k)
    {
        std::vector<Position> p;
        const int n = rng.uniformInt(2, 6);
        // Mostly along the south corridor, sometimes through a door into a room or the central block.
        for (int i = 0; i < n; ++i)
            p.emplace_back(rng.uniformReal(1.0, 14.0), rng.uniformReal(2.0, 7.0));
        paths.push_back(p);
    }
    std::vector<double> exact, fast, exactReward, fastReward, errors;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto &p : paths)
    {
        const PathEvaluation e = reward.evaluate(p, Evaluation::Exact);
        exact.push_back(e.information);
        exactReward.push_back(e.reward);
    }
    const auto t1 = std::chrono::steady_clock::now();
    for (const auto &p : paths)
        reward.evaluate(p, Evaluation::Fast);  // fills the cache
    const auto t2 = std::chrono::steady_clock::now();
    for (const auto &p : paths)
    {
        const PathEvaluation f = reward.evaluate(p, Evaluation::Fast);
        fast.push_back(f.information);
        fastReward.push_back(f.reward);
    }
    const auto t3 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < paths.size(); ++i)
    {
        ASSERT_GT(exact[i], 0.0);
        errors.push_back(std::abs(fast[i] - exact[i]) / exact[i]);
    }
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    const double p90 = sorted[sorted.size() * 9 / 10];
    const double worst = sorted.back();
    const double tau = kendallTau(exactReward, fastReward);
    const auto us = [](auto d) { return std::chrono::duration<double, std::micro>(d).count(); };
    const double n = static_cast<double>(paths.size());
    std::printf("[ fast vs exact ] |dI|/I median %.4f, 90%% %.4f, max %.4f; Kendall tau of C %.4f\n", median, p90,
                worst, tau);
    std::printf(
        "[ fast vs exact ] per path: exact %.0f us, fast (cold cache) %.0f us, fast (warm) %.0f us; %zu scans "
        "cached, %.1f MB\n",
        us(t1 - t0) / n, us(t2 - t1) / n, us(t3 - t2) / n, reward.cacheStatistics().cachedScans,
        static_cast<double>(reward.cacheStatistics().bytes) / 1e6);
    EXPECT_LT(median, 0.03);
    EXPECT_LT(worst, 0.10);
    EXPECT_GT(tau, 0.95);
}

TEST(PathReward, FastWithLimitedFieldOfViewAgreesWithExact)
{
    PathRewardOptions o;
    o.rays.fov = M_PI;
    o.rays.beams = 181;
    const PathReward reward(map1Grid(), o);
    const std::vector<Position> path{Position(1.5, 4.6), Position(6.0, 4.9), Position(8.6, 3.2)};
    const PathEvaluation exact = reward.evaluate(path, Evaluation::Exact);
    const PathEvaluation fast = reward.evaluate(path, Evaluation::Fast);
    EXPECT_GT(exact.information, 0.0);
    EXPECT_NEAR(fast.information, exact.information, 0.1 * exact.information);
}

TEST(PathReward, CacheEvictionKeepsResults)
{
    const std::vector<Position> path{Position(1.5, 4.6), Position(13.0, 4.9)};
    const PathReward big(map1Grid());
    PathRewardOptions o;
    o.maxCacheBytes = 20000;  // a few scans
    const PathReward small(map1Grid(), o);
    const double expected = big.evaluate(path, Evaluation::Fast).information;
    EXPECT_NEAR(small.evaluate(path, Evaluation::Fast).information, expected, 1e-9 * expected);
    EXPECT_NEAR(small.evaluate(path, Evaluation::Fast).information, expected, 1e-9 * expected);
    EXPECT_GT(small.cacheStatistics().evictions, 0u);
    EXPECT_LE(small.cacheStatistics().bytes, o.maxCacheBytes + 20000);
    small.clearCache();
    EXPECT_EQ(small.cacheStatistics().cachedScans, 0u);
    EXPECT_NEAR(small.evaluate(path, Evaluation::Fast).information, expected, 1e-9 * expected);
}

TEST(PathConstraints, ChecksLengthTurningAndCollisions)
{
    const OccupancyGrid &grid = map1Grid();
    auto ss = srm::planners::makeGridSetup(srm::planners::GridMap::fromOccupancyGrid(grid), 0.2);
    const auto &si = ss->getSpaceInformation();
    og::PathGeometric input(si);
    for (const Position &p : {Position(2.0, 4.65), Position(5.0, 4.65), Position(8.0, 4.65)})
        input.append(srm::planners::toState(si->getStateSpace(), p).get());
    const PathConstraints c(si, input, M_PI / 2, 6.5);
    EXPECT_EQ(c.check({Position(2.0, 4.65), Position(5.0, 4.8), Position(8.0, 4.65)}), PathViolation::None);
    EXPECT_EQ(c.check({Position(2.0, 4.65), Position(5.0, 6.0), Position(8.0, 4.65)}), PathViolation::Length);
    EXPECT_EQ(c.check({Position(2.0, 4.65), Position(2.5, 4.65), Position(8.0, 4.65)}), PathViolation::None);
    // Through the corridor wall south (y = 3.6 .. 3.75) into an office: invalid via-point or motion.
    const PathConstraints loose(si, input, M_PI, 100.0);
    EXPECT_EQ(loose.check({Position(2.0, 4.65), Position(4.5, 3.675), Position(8.0, 4.65)}), PathViolation::State);
    EXPECT_EQ(loose.check({Position(2.0, 4.65), Position(4.5, 2.0), Position(8.0, 4.65)}), PathViolation::Motion);
    // A sharp turn: 8 -> back to 2 at x = 9 is a turn of almost pi.
    const PathConstraints turning(si, input, M_PI / 2, 100.0);
    EXPECT_EQ(turning.check({Position(2.0, 4.65), Position(10.0, 4.9), Position(8.0, 4.65)}), PathViolation::Turning);
    EXPECT_NEAR(PathConstraints::maxTurningAngle({Position(0, 0), Position(1, 0), Position(1, 1)}), M_PI / 2, 1e-12);
    EXPECT_THROW(c.check({Position(2.0, 4.65)}), srm::InvalidArgument);
    const og::PathGeometric out = c.toPath({Position(0.0, 0.0), Position(5.0, 4.8), Position(0.0, 0.0)});
    const auto pos = srm::planners::pathPositions(out);
    ASSERT_EQ(pos.size(), 3u);
    EXPECT_EQ(pos[0], Position(2.0, 4.65));  // start and goal are the input's
    EXPECT_EQ(pos[1], Position(5.0, 4.8));
    EXPECT_EQ(pos[2], Position(8.0, 4.65));
}

TEST(PathReward, SubdividePath)
{
    auto ss = srm::planners::makeGridSetup(srm::planners::GridMap::fromOccupancyGrid(map1Grid()), 0.2);
    const auto &si = ss->getSpaceInformation();
    og::PathGeometric input(si);
    for (const Position &p : {Position(2.0, 4.65), Position(5.0, 4.65), Position(5.0, 5.0)})
        input.append(srm::planners::toState(si->getStateSpace(), p).get());
    const og::PathGeometric out = subdividePath(input, 1.0);
    const auto pos = srm::planners::pathPositions(out);
    ASSERT_EQ(pos.size(), 5u);
    EXPECT_NEAR(pos[1].x(), 3.0, 1e-12);
    EXPECT_NEAR(pos[2].x(), 4.0, 1e-12);
    EXPECT_NEAR(PathReward::pathLength(pos), 3.35, 1e-12);
    EXPECT_EQ(subdividePath(input, 0.0).getStateCount(), 3u);
    EXPECT_THROW(subdividePath(input, -1.0), srm::InvalidArgument);
}
