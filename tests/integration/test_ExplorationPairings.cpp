/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Every strategy with every planner explores (issue 11, deliverable 1): a run ends "explored" only when no reachable
// frontier is left, whatever plans its paths, and reaches >= 95 % coverage without collisions.
// - every strategy x planner pairing on map4 (one ctest entry per pairing);
// - a generated larger map (map3 tiled 2 x 1, joined by a corridor) with the default pairings;
// - as an optional check, skipped unless SRM_REAL_MAPS=1 is set and ../shared/maps/real is present: the six real
//   maps with the default pairings, 3 seeds each (long: willow alone takes minutes).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <tuple>

#include <ompl/util/Console.h>

#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/TiledMaps.h"
#include "srm/evaluation/World.h"

namespace ev = srm::evaluation;

namespace
{
    constexpr double kMinCoverage = 0.95;

    std::string describe(const ev::ExplorationMetrics &m)
    {
        std::ostringstream s;
        s << "[" << m.strategy << "/" << m.planner << " on " << m.map << ", seed " << m.seed << "] stop '"
          << m.stopReason << "', coverage " << m.coverage << ", path " << m.pathLength << " m, decisions "
          << m.decisions << ", fallback decisions " << m.fallbackDecisions << ", fallback plans " << m.fallbackPlans
          << ", blacklisted " << m.blacklisted << ", clusters left";
        for (const auto &[reason, n] : m.clustersLeftByReason)
            s << " " << reason << ":" << n;
        return s.str();
    }

    void expectExplored(const ev::World &world, const ev::ExplorationOptions &options)
    {
        ev::Exploration exploration(world, options);
        const ev::ExplorationResult &r = exploration.run();
        const auto &m = r.metrics;
        const std::string what = describe(m);
        EXPECT_EQ(m.stopReason, "explored") << what;
        EXPECT_TRUE(m.finished) << what;
        EXPECT_GE(m.coverage, kMinCoverage) << what;
        EXPECT_EQ(m.collisions, 0u) << what;
        EXPECT_EQ(ev::countTrajectoryCollisions(world, r.trajectory, options.robot.radius), 0u) << what;
        // What an "explored" run leaves cannot be reached, observed, or is not worth a scan.
        EXPECT_EQ(m.clustersLeftByReason.count("blacklisted"), 0u) << what;
        EXPECT_EQ(m.clustersLeftByReason.count("no_goal"), 0u) << what;
        std::printf("%s\n", what.c_str());
    }

    ev::World embedded(const std::string &name)
    {
        const ev::RenderedMap r = ev::renderEmbeddedMap(name, 0.05);
        return ev::World(r.map, r.labels, name, r.start);
    }

    using Pairing = std::tuple<std::string, std::string>;

    class EveryPairing : public ::testing::TestWithParam<Pairing>
    {
    };

    std::string pairingName(const ::testing::TestParamInfo<Pairing> &info)
    {
        return std::get<0>(info.param) + "_" + std::get<1>(info.param);
    }
}  // namespace

TEST_P(EveryPairing, ExploresMap4)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto &[strategy, planner] = GetParam();
    ev::ExplorationOptions o;
    o.strategy = strategy;
    o.planner = planner;
    o.seed = 1;
    o.planningTime = 0.1;  // PRM* grows its road map until this cap in every query
    expectExplored(embedded("map4"), o);
}

INSTANTIATE_TEST_SUITE_P(Exploration, EveryPairing,
                         ::testing::Combine(::testing::Values("srm", "nearest", "maxent", "combined"),
                                            ::testing::Values("srm", "grid", "rrtstar", "rrtconnect", "rrt",
                                                              "prmstar")),
                         pairingName);

TEST(ExplorationPairings, DefaultPairingsExploreATiledMap)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const ev::RenderedMap r = ev::renderTiledMap("tiled:map3:2x1", 0.05);
    const ev::World world(r.map, r.labels, "tiled:map3:2x1", r.start);
    for (const std::string strategy : {"srm", "nearest"})
    {
        ev::ExplorationOptions o;
        o.strategy = strategy;
        o.seed = 1;
        expectExplored(world, o);
    }
}

TEST(ExplorationPairings, DefaultPairingsExploreTheRealMaps)
{
    std::error_code ec;
    const char *enabled = std::getenv("SRM_REAL_MAPS");
    if (enabled == nullptr || std::string(enabled) != "1")
        GTEST_SKIP() << "set SRM_REAL_MAPS=1 to run the real maps (long)";
    if (!std::filesystem::is_directory(SRM_SHARED_MAPS_DIR, ec))
        GTEST_SKIP() << SRM_SHARED_MAPS_DIR << " is absent";
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    for (const std::string map :
         {"Freiburg79_scan", "lab_intel", "lab_a_scan", "office_d", "aws_small_house", "willow-full-0.05"})
    {
        const ev::World world = ev::World::load(std::string(SRM_SHARED_MAPS_DIR) + "/" + map + ".yaml");
        for (const std::string strategy : {"srm", "nearest", "maxent", "combined"})
            for (unsigned int seed = 1; seed <= 3; ++seed)
            {
                ev::ExplorationOptions o;
                o.strategy = strategy;
                o.seed = seed;
                expectExplored(world, o);
            }
    }
}
