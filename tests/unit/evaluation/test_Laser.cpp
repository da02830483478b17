/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"

using srm::Index;
using srm::LaserScan;
using srm::MapFile;
using srm::Pose2D;
using srm::Position;
using srm::evaluation::Laser;
using srm::evaluation::LaserConfig;
using srm::evaluation::World;

namespace
{
    constexpr double kPi = 3.14159265358979323846;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr std::int8_t kFree = 0, kOccupied = 100, kUnknown = -1;

    class QuietOmpl : public ::testing::Environment
    {
    public:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    };
    const auto *const quiet = ::testing::AddGlobalTestEnvironment(new QuietOmpl);

    MapFile makeMap(int w, int h, double res, Position origin = Position(0.0, 0.0))
    {
        MapFile m;
        m.geometry.resolution = res;
        m.geometry.origin = origin;
        m.geometry.width = w;
        m.geometry.height = h;
        m.data.assign(m.geometry.cellCount(), kFree);
        return m;
    }

    void set(MapFile &m, int x, int y, std::int8_t v)
    {
        m.data[m.geometry.linear(Index(x, y))] = v;
    }

    void addBorder(MapFile &m, std::int8_t v = kOccupied)
    {
        for (int x = 0; x < m.geometry.width; ++x)
        {
            set(m, x, 0, v);
            set(m, x, m.geometry.height - 1, v);
        }
        for (int y = 0; y < m.geometry.height; ++y)
        {
            set(m, 0, y, v);
            set(m, m.geometry.width - 1, y, v);
        }
    }

    /** 5 m x 5 m room (100 x 100 cells of 0.05 m) with a one-cell border wall and a wall at x = [3.0, 3.05). */
    World roomWithWall()
    {
        MapFile m = makeMap(100, 100, 0.05);
        addBorder(m);
        for (int y = 0; y < 100; ++y)
            set(m, 60, y, kOccupied);
        return World(m);
    }

    LaserConfig noiseless()
    {
        LaserConfig c;
        c.rangeNoiseStdDev = 0.0;
        return c;
    }

    /** Entry distance of the ray o + t d (|d| = 1, t >= 0) into the box [lo, hi], or +inf. */
    double rayBox(const Position &o, const Position &d, const Position &lo, const Position &hi)
    {
        double t0 = 0.0, t1 = kInf;
        for (int k = 0; k < 2; ++k)
        {
            if (d[k] == 0.0)
            {
                if (o[k] < lo[k] || o[k] > hi[k])
                    return kInf;
                continue;
            }
            double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
            if (a > b)
                std::swap(a, b);
            t0 = std::max(t0, a);
            t1 = std::min(t1, b);
        }
        return t0 <= t1 ? t0 : kInf;
    }

    /** Brute-force range: the nearest entry into any obstacle cell's square, +inf at or beyond maxRange. */
    double bruteForceRange(const World &w, const std::vector<Index> &obstacles, const Position &o, double angle,
                           double maxRange)
    {
        const Position d(std::cos(angle), std::sin(angle));
        const double res = w.geometry().resolution;
        double best = kInf;
        for (const Index &c : obstacles)
        {
            const Position lo = w.geometry().origin + Position(c.x() * res, c.y() * res);
            best = std::min(best, rayBox(o, d, lo, lo + Position(res, res)));
        }
        return best < maxRange ? best : kInf;
    }

    template <class F>
    void expectInvalidConfig(F &&modify, const std::vector<std::string> &fragments)
    {
        LaserConfig c;
        modify(c);
        try
        {
            c.validate();
            ADD_FAILURE() << "validate() did not throw";
        }
        catch (const srm::InvalidArgument &e)
        {
            for (const auto &s : fragments)
                EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << "'" << s << "' not in: " << e.what();
        }
        EXPECT_THROW(Laser(c, 1), srm::InvalidArgument);
    }
}  // namespace

TEST(Laser, DefaultConfigIsValid)
{
    const LaserConfig c;
    EXPECT_NO_THROW(c.validate());
    EXPECT_DOUBLE_EQ(c.fov, 2.0 * kPi);
    EXPECT_EQ(c.beams, 720);
    EXPECT_EQ(c.maxRange, 8.0);
    EXPECT_EQ(c.rangeNoiseStdDev, 0.01);
}

TEST(Laser, ExactRangeToAxisAlignedWalls)
{
    const World w = roomWithWall();
    const Laser laser(noiseless(), 1);
    const Position o(1.0, 2.5);
    EXPECT_NEAR(laser.castRay(w, o, 0.0), 2.0, 1e-9);          // wall face at x = 3.0
    EXPECT_NEAR(laser.castRay(w, o, kPi), 0.95, 1e-9);         // border cell face at x = 0.05
    EXPECT_NEAR(laser.castRay(w, o, 0.5 * kPi), 2.45, 1e-9);   // top border face at y = 4.95
    EXPECT_NEAR(laser.castRay(w, o, -0.5 * kPi), 2.45, 1e-9);  // bottom border face at y = 0.05
    // At 60 degrees the ray meets the top border first: 2.45 / sin(60).
    EXPECT_NEAR(laser.castRay(w, o, kPi / 3.0), 2.45 / std::sin(kPi / 3.0), 1e-9);
    // Sub-cell origin.
    EXPECT_NEAR(laser.castRay(w, Position(2.987, 1.234), 0.0), 0.013, 1e-9);
}

TEST(Laser, RangeAgreesWithRayBoxIntersectionOnRandomRays)
{
    // 6 m x 6 m, 0.05 m cells: border, two diagonal staircase walls, a solid block, random clutter, and unknown
    // cells (which reflect like walls).
    MapFile m = makeMap(120, 120, 0.05, Position(-2.0, 1.0));
    addBorder(m, kUnknown);
    for (int i = 15; i < 95; ++i)
    {
        set(m, i, i, kOccupied);
        set(m, i + 1, i, kOccupied);  // 4-connected staircase: no diagonal gaps
        set(m, i, 110 - i, kOccupied);
    }
    for (int y = 60; y <= 70; ++y)
        for (int x = 30; x <= 50; ++x)
            set(m, x, y, kOccupied);
    std::mt19937 rng(4242);
    std::uniform_int_distribution<int> cellCoord(1, 118);
    for (int k = 0; k < 60; ++k)
        set(m, cellCoord(rng), cellCoord(rng), kOccupied);
    const World w(m);
    std::vector<Index> obstacles;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 120; ++x)
            if (w.isObstacle(Index(x, y)))
                obstacles.emplace_back(x, y);

    LaserConfig c = noiseless();
    c.maxRange = 2.5;  // some rays end before any obstacle
    const Laser laser(c, 1);
    std::uniform_real_distribution<double> ux(-2.0, 4.0), uy(1.0, 7.0), ua(-kPi, kPi);
    int hits = 0, misses = 0;
    for (int i = 0; i < 2000; ++i)
    {
        const Position o(ux(rng), uy(rng));
        if (w.isObstacle(o))
        {
            EXPECT_EQ(laser.castRay(w, o, ua(rng)), 0.0);
            continue;
        }
        const double angle = ua(rng);
        const double expected = bruteForceRange(w, obstacles, o, angle, c.maxRange);
        const double got = laser.castRay(w, o, angle);
        if (std::isinf(expected))
        {
            ++misses;
            EXPECT_TRUE(std::isinf(got) && got > 0.0)
                << "origin (" << o.x() << ", " << o.y() << "), angle " << angle << ": got " << got;
        }
        else
        {
            ++hits;
            EXPECT_NEAR(got, expected, 1e-9) << "origin (" << o.x() << ", " << o.y() << "), angle " << angle;
        }
        if (HasFailure())
            return;
    }
    EXPECT_GT(hits, 800);
    EXPECT_GT(misses, 100);
}

TEST(Laser, NoReturnGivesInfinity)
{
    // Free grid, no walls: rays leave the grid (nothing outside reflects) or run out of range.
    MapFile m = makeMap(400, 400, 0.05);
    set(m, 200, 300, kOccupied);  // a single cell 5 m above the sensor, beyond maxRange 4
    const World w(m);
    LaserConfig c = noiseless();
    c.maxRange = 4.0;
    Laser laser(c, 3);
    const Position o(10.0, 10.0);  // centre of cell (200, 200)
    EXPECT_EQ(laser.castRay(w, o, 0.5 * kPi), kInf);
    const LaserScan s = laser.scan(w, Pose2D{o.x(), o.y(), 0.0});
    for (std::size_t i = 0; i < s.ranges.size(); ++i)
    {
        EXPECT_EQ(s.ranges[i], kInf) << i;
        EXPECT_FALSE(s.isHit(i));
        EXPECT_EQ(s.freeLength(i), 4.0);
    }
    const World small(makeMap(10, 10, 0.1));
    EXPECT_EQ(laser.castRay(small, Position(0.5, 0.5), 0.3), kInf);  // leaves the grid at ~0.55 m
}

TEST(Laser, ObstacleBeyondMaxRangeIsNoReturn)
{
    MapFile m = makeMap(200, 10, 0.05);
    set(m, 100, 5, kOccupied);  // face at x = 5.0
    const World w(m);
    LaserConfig c = noiseless();
    c.maxRange = 4.0;
    const Laser laser(c, 1);
    EXPECT_EQ(laser.castRay(w, Position(1.0 - 1e-7, 0.275), 0.0), kInf);  // face just beyond maxRange
    EXPECT_NEAR(laser.castRay(w, Position(1.0 + 1e-6, 0.275), 0.0), 4.0 - 1e-6, 1e-9);
}

TEST(Laser, BeamCountAndAngles)
{
    const World w = roomWithWall();
    const Pose2D pose{1.0, 2.5, 0.7};
    {
        Laser laser(noiseless(), 1);
        const LaserScan s = laser.scan(w, pose);
        ASSERT_EQ(s.ranges.size(), 720u);
        EXPECT_DOUBLE_EQ(s.angleMin, -kPi);
        EXPECT_DOUBLE_EQ(s.angleIncrement, 2.0 * kPi / 720.0);
        EXPECT_EQ(s.maxRange, 8.0);
        EXPECT_EQ(s.pose.yaw, 0.7);
        EXPECT_NEAR(s.beamAngle(360), 0.7, 1e-12);  // straight ahead
        for (std::size_t i = 0; i < s.ranges.size(); ++i)
        {
            // Noise-free ranges are the exact ray ranges (all far above minRange here).
            EXPECT_NEAR(s.ranges[i], laser.castRay(w, pose.position(), s.beamAngle(i)), 1e-12) << i;
            EXPECT_TRUE(s.isHit(i));
        }
    }
    {
        LaserConfig c = noiseless();
        c.fov = 1.5 * kPi;  // 270 degrees, 1081 beams of 0.25 degrees: both ends included
        c.beams = 1081;
        Laser laser(c, 1);
        const LaserScan s = laser.scan(w, pose);
        ASSERT_EQ(s.ranges.size(), 1081u);
        EXPECT_DOUBLE_EQ(s.angleMin, -0.75 * kPi);
        EXPECT_DOUBLE_EQ(s.angleIncrement, 1.5 * kPi / 1080.0);
        EXPECT_NEAR(s.beamAngle(1080), 0.7 + 0.75 * kPi, 1e-12);
        EXPECT_NEAR(s.beamAngle(540), 0.7, 1e-12);
    }
    {
        LaserConfig c = noiseless();
        c.fov = 0.1;
        c.beams = 1;
        Laser laser(c, 1);
        const LaserScan s = laser.scan(w, Pose2D{1.0, 2.5, 0.0});
        ASSERT_EQ(s.ranges.size(), 1u);
        EXPECT_EQ(s.beamAngle(0), 0.0);
        EXPECT_NEAR(s.ranges[0], 2.0, 1e-9);
    }
}

TEST(Laser, NoiseStatistics)
{
    const World w = roomWithWall();
    LaserConfig c;  // sigma 0.01 m
    Laser laser(c, 17);
    const Pose2D pose{1.5, 2.5, 0.0};
    double sum = 0.0, sumSq = 0.0;
    std::size_t n = 0;
    for (int scan = 0; scan < 30; ++scan)
    {
        const LaserScan s = laser.scan(w, pose);
        for (std::size_t i = 0; i < s.ranges.size(); ++i)
        {
            ASSERT_TRUE(s.isHit(i));
            const double e = s.ranges[i] - laser.castRay(w, pose.position(), s.beamAngle(i));
            sum += e;
            sumSq += e * e;
            ++n;
        }
    }
    const double mean = sum / static_cast<double>(n);
    const double stddev = std::sqrt(sumSq / static_cast<double>(n) - mean * mean);
    EXPECT_LT(std::abs(mean), 4.0 * c.rangeNoiseStdDev / std::sqrt(static_cast<double>(n)));
    EXPECT_NEAR(stddev, c.rangeNoiseStdDev, 0.1 * c.rangeNoiseStdDev);
}

TEST(Laser, NoisyRangesAreClampedToTheValidInterval)
{
    // A wall 0.01 m in front (below minRange 0.15) and one 7.999 m in front (just inside maxRange 8).
    MapFile m = makeMap(220, 20, 0.05);
    for (int y = 0; y < 20; ++y)
    {
        set(m, 10, y, kOccupied);   // face at x = 0.5
        set(m, 173, y, kOccupied);  // face at x = 8.65
    }
    const World w(m);
    LaserConfig c;
    c.fov = 0.01;
    c.beams = 2;  // two beams at -0.005 and +0.005 rad
    c.rangeNoiseStdDev = 0.02;
    Laser laser(c, 5);
    int clampedHigh = 0;
    for (int k = 0; k < 200; ++k)
    {
        const LaserScan nearWall = laser.scan(w, Pose2D{0.49, 0.5, 0.0});
        const LaserScan farWall = laser.scan(w, Pose2D{0.651, 0.5, 0.0});
        for (std::size_t i = 0; i < 2; ++i)
        {
            EXPECT_EQ(nearWall.ranges[i], 0.15);
            EXPECT_TRUE(farWall.isHit(i));
            EXPECT_LT(farWall.ranges[i], 8.0);
            EXPECT_GT(farWall.ranges[i], 7.8);
            clampedHigh += farWall.ranges[i] > 7.99999 ? 1 : 0;
        }
    }
    EXPECT_GT(clampedHigh, 50);  // about half the noisy ranges exceed 8 m before clamping
}

TEST(Laser, SameSeedSameScanDifferentSeedDifferentScan)
{
    const World w = roomWithWall();
    const Pose2D pose{1.2, 3.3, -0.4};
    Laser a(LaserConfig{}, 123), b(LaserConfig{}, 123), other(LaserConfig{}, 124);
    for (int k = 0; k < 3; ++k)
    {
        const LaserScan sa = a.scan(w, pose), sb = b.scan(w, pose), so = other.scan(w, pose);
        EXPECT_EQ(sa.ranges, sb.ranges);
        EXPECT_NE(sa.ranges, so.ranges);
    }
    // Consecutive scans of one laser differ (the generator advances).
    EXPECT_NE(a.scan(w, pose).ranges, a.scan(w, pose).ranges);
}

TEST(Laser, OriginInsideAnObstacleGivesZeroRanges)
{
    const World w = roomWithWall();
    Laser laser(LaserConfig{}, 9);
    for (const Position &p : {Position(3.02, 2.5), Position(0.01, 0.01), Position(-1.0, 2.0), Position(2.0, 5.5)})
    {
        const LaserScan s = laser.scan(w, Pose2D{p.x(), p.y(), 0.2});
        ASSERT_EQ(s.ranges.size(), 720u);
        for (double r : s.ranges)
            EXPECT_EQ(r, 0.0) << p.transpose();
        EXPECT_EQ(laser.castRay(w, p, 1.0), 0.0);
    }
}

TEST(Laser, InvalidConfigsThrowNamingTheField)
{
    expectInvalidConfig([](LaserConfig &c) { c.beams = 0; }, {"beams", "0"});
    expectInvalidConfig([](LaserConfig &c) { c.beams = -5; }, {"beams", "-5"});
    expectInvalidConfig([](LaserConfig &c) { c.maxRange = 0.0; }, {"maxRange", "0"});
    expectInvalidConfig([](LaserConfig &c) { c.maxRange = -2.5; }, {"maxRange", "-2.5"});
    expectInvalidConfig([](LaserConfig &c) { c.maxRange = std::nan(""); }, {"maxRange", "nan"});
    expectInvalidConfig([](LaserConfig &c) { c.maxRange = kInf; }, {"maxRange", "inf"});
    expectInvalidConfig([](LaserConfig &c) { c.minRange = -0.1; }, {"minRange", "-0.1"});
    expectInvalidConfig([](LaserConfig &c) { c.minRange = 8.0; }, {"minRange", "8"});
    expectInvalidConfig([](LaserConfig &c) { c.rangeNoiseStdDev = -0.01; }, {"rangeNoiseStdDev", "-0.01"});
    expectInvalidConfig([](LaserConfig &c) { c.rangeNoiseStdDev = std::nan(""); }, {"rangeNoiseStdDev", "nan"});
    expectInvalidConfig([](LaserConfig &c) { c.fov = 0.0; }, {"fov", "0"});
    expectInvalidConfig([](LaserConfig &c) { c.fov = 7.0; }, {"fov", "7"});
    expectInvalidConfig([](LaserConfig &c) { c.fov = std::nan(""); }, {"fov", "nan"});
}
