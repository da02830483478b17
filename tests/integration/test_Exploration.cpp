// Integration tests of the exploration loop (srm::evaluation::Exploration): every strategy explores every embedded
// test map at 0.05 m/cell with two seeds (one ctest entry per run) to >= 95 % coverage without collisions (checked
// again independently on the executed trajectory), with consistent time series and no oscillation between two goals;
// reproducibility; the mission time limit; the reference tour's sanity bound; bad options; the default start; the geometric
// labeller; other planners.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <ompl/util/Console.h>

#include "srm/Exceptions.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/World.h"

namespace ev = srm::evaluation;

namespace
{
    constexpr double kResolution = 0.05;
    constexpr double kMinCoverage = 0.95;
    // Two goals closer than this are the same target (goals are road-map vertices or cluster cells).
    constexpr double kSameGoal = 0.25;
    // The longest tolerated run of decisions alternating between two goals, A B A B A (see longestAlternation()).
    constexpr std::size_t kMaxAlternation = 5;
    // Sanity bound: no exploration is shorter than this fraction of the reference tour's full-knowledge tour.
    constexpr double kMinReferenceRatio = 0.5;

    ev::World makeWorld(const std::string &name, bool withLabels = true, bool withStart = true)
    {
        const ev::RenderedMap r = ev::renderEmbeddedMap(name, kResolution);
        return ev::World(r.map, withLabels ? std::optional<srm::LabelMap>(r.labels) : std::nullopt, name,
                         withStart ? std::optional<srm::Pose2D>(r.start) : std::nullopt);
    }

    ev::ExplorationOptions optionsFor(const std::string &strategy, std::uint_fast32_t seed)
    {
        ev::ExplorationOptions o;
        o.strategy = strategy;
        o.seed = seed;
        return o;
    }

    ev::ExplorationResult explore(const ev::World &world, const ev::ExplorationOptions &options)
    {
        ev::Exploration exploration(world, options);
        return exploration.run();
    }

    std::string describe(const ev::ExplorationMetrics &m)
    {
        std::ostringstream s;
        s << "[" << m.strategy << "/" << m.planner << "/" << m.labeller << " on " << m.map << ", seed " << m.seed
          << "] finished " << m.finished << ", stop '" << m.stopReason << "', coverage " << m.coverage << ", path "
          << m.pathLength << " m, mission " << m.missionTime << " s (travel " << m.travelTime << " + compute "
          << m.computeTime << "), decisions " << m.decisions << ", replans " << m.replans << " (blocked "
          << m.replansBlocked << ", explored " << m.replansExplored << ", new room " << m.replansNewRoom
          << "), blacklisted " << m.blacklisted << ", planning failures " << m.planningFailures << ", collisions "
          << m.collisions << ", clusters blocked " << m.clustersBlocked << ", scans " << m.scans << ", wall "
          << m.wallTime << " s";
        return s.str();
    }

    double trajectoryLength(const std::vector<ev::TrajectoryPoint> &t)
    {
        double sum = 0.0;
        for (std::size_t i = 1; i < t.size(); ++i)
            sum += std::hypot(t[i].pose.x - t[i - 1].pose.x, t[i].pose.y - t[i - 1].pose.y);
        return sum;
    }

    bool sameGoal(const srm::Position &a, const srm::Position &b)
    {
        return (a - b).norm() <= kSameGoal;
    }

    /** Oscillation measure. With g_0, g_1, ... the goals of the decisions in order, an alternating run is a maximal
        stretch g_i .. g_j in which every g_t (i + 2 <= t <= j) is the same goal as g_{t-2} and not the same as g_{t-1}
        ("the same": within kSameGoal). Its length is j - i + 1 decisions (A B A B is 4). Returns the longest run's
        length (1 or 2 when nothing alternates) and its first index. */
    std::pair<std::size_t, std::size_t> longestAlternation(const std::vector<ev::DecisionRecord> &decisions)
    {
        std::size_t best = std::min<std::size_t>(decisions.size(), 2), bestStart = 0;
        std::size_t start = 0;
        for (std::size_t t = 2; t < decisions.size(); ++t)
        {
            const bool alternates = sameGoal(decisions[t].goal, decisions[t - 2].goal) &&
                                    !sameGoal(decisions[t].goal, decisions[t - 1].goal);
            if (!alternates)
                start = t - 1;  // a new run can begin with g_{t-1}, g_t
            else if (t - start + 1 > best)
            {
                best = t - start + 1;
                bestStart = start;
            }
        }
        return {best, bestStart};
    }

    std::string goalsAround(const std::vector<ev::DecisionRecord> &d, std::size_t from, std::size_t count)
    {
        std::ostringstream s;
        for (std::size_t i = from; i < std::min(d.size(), from + count); ++i)
            s << " #" << i << " (" << d[i].goal.x() << ", " << d[i].goal.y() << ") " << d[i].reason << ";";
        return s.str();
    }

    double referenceTourLength(const ev::World &world, const ev::ExplorationOptions &options)
    {
        ev::ReferenceTourOptions o = ev::ReferenceTourOptions::fromLaser(options.laser, options.robot.radius);
        o.computePath = false;
        const srm::Pose2D start = *world.start();
        return ev::computeReferenceTour(world, srm::Position(start.x, start.y), o).tourLength;
    }

    /** Everything a finished run must satisfy. */
    void expectCompleteExploration(const ev::World &world, const ev::ExplorationOptions &options,
                                   const ev::ExplorationResult &r)
    {
        const auto &m = r.metrics;
        const std::string what = describe(m);
        EXPECT_TRUE(m.finished) << what;
        EXPECT_EQ(m.stopReason, "explored") << what;
        EXPECT_GE(m.coverage, kMinCoverage) << what;
        EXPECT_EQ(m.collisions, 0u) << what;
        EXPECT_EQ(ev::countTrajectoryCollisions(world, r.trajectory, options.robot.radius), 0u)
            << "independent check of the executed trajectory against the ground truth; " << what;
        EXPECT_GT(m.pathLength, 0.0) << what;
        EXPECT_GT(m.decisions, 0u) << what;
        EXPECT_EQ(m.decisions, r.decisions.size()) << what;

        // Mission time = travel + compute (countComputeTime is on by default), both parts >= 0.
        EXPECT_GE(m.travelTime, 0.0) << what;
        EXPECT_GE(m.computeTime, 0.0) << what;
        EXPECT_NEAR(m.missionTime, m.travelTime + m.computeTime, 1e-9 * std::max(1.0, m.missionTime)) << what;
        // Travel at the speed limit is at least the path length / max speed.
        EXPECT_GE(m.travelTime, m.pathLength / options.robot.maxSpeed - 1e-6) << what;

        // The executed trajectory: starts at the start, its length is the reported path length, time runs forward.
        ASSERT_FALSE(r.trajectory.empty()) << what;
        const srm::Pose2D start = options.start ? *options.start : *world.start();
        EXPECT_NEAR(r.trajectory.front().pose.x, start.x, 1e-9) << what;
        EXPECT_NEAR(r.trajectory.front().pose.y, start.y, 1e-9) << what;
        EXPECT_NEAR(trajectoryLength(r.trajectory), m.pathLength, 0.01 * m.pathLength + 0.05) << what;
        for (std::size_t i = 1; i < r.trajectory.size(); ++i)
            ASSERT_GE(r.trajectory[i].travelTime, r.trajectory[i - 1].travelTime) << "trajectory point " << i << "; "
                                                                                   << what;
        EXPECT_LE(r.trajectory.back().travelTime, m.travelTime + 1e-9) << what;

        // The time series: monotone in mission time, travel time and path length; consistent with the metrics.
        ASSERT_FALSE(r.timeSeries.empty()) << what;
        for (std::size_t i = 0; i < r.timeSeries.size(); ++i)
        {
            const auto &s = r.timeSeries[i];
            ASSERT_GE(s.missionTime + 1e-9, s.travelTime) << "sample " << i << "; " << what;
            ASSERT_GE(s.coverage, 0.0) << "sample " << i;
            ASSERT_LE(s.coverage, 1.0) << "sample " << i;
            if (i == 0)
                continue;
            const auto &p = r.timeSeries[i - 1];
            ASSERT_GE(s.missionTime, p.missionTime) << "mission time goes back at sample " << i << "; " << what;
            ASSERT_GE(s.travelTime, p.travelTime) << "travel time goes back at sample " << i << "; " << what;
            ASSERT_GE(s.pathLength, p.pathLength) << "path length goes back at sample " << i << "; " << what;
        }
        EXPECT_LE(r.timeSeries.back().missionTime, m.missionTime + 1e-9) << what;
        EXPECT_LE(r.timeSeries.back().pathLength, m.pathLength + 1e-9) << what;
        EXPECT_NEAR(r.timeSeries.back().coverage, m.coverage, 1e-9) << what;
        for (std::size_t i = 1; i < r.decisions.size(); ++i)
            ASSERT_GE(r.decisions[i].missionTime, r.decisions[i - 1].missionTime) << "decision " << i << "; " << what;
        // The per-decision breakdown adds up: metres driven to the path length, entropy removed to the map's drop.
        double driven = 0.0, reduced = 0.0;
        for (const auto &d : r.decisions)
        {
            EXPECT_GE(d.driven, 0.0) << what;
            EXPECT_EQ(d.planned, d.outcome != "no_path") << "outcome '" << d.outcome << "'; " << what;
            driven += d.driven;
            reduced += d.entropyReduced;
        }
        EXPECT_NEAR(driven, m.pathLength, 1e-6 * std::max(1.0, m.pathLength)) << what;
        EXPECT_NEAR(reduced, r.timeSeries.front().entropy - m.finalEntropy, 1e-6 * std::max(1.0, reduced)) << what;

        // No oscillation between two goals.
        const auto [run, at] = longestAlternation(r.decisions);
        EXPECT_LE(run, kMaxAlternation) << "decisions alternate between two goals " << run << " times in a row from #"
                                        << at << ":" << goalsAround(r.decisions, at, run) << " " << what;
    }

    using RunParam = std::tuple<std::string, std::string, unsigned int>;  // strategy, map, seed

    class ExplorationOnMap : public ::testing::TestWithParam<RunParam>
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        }
    };

    std::string runName(const ::testing::TestParamInfo<RunParam> &info)
    {
        return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_seed" +
               std::to_string(std::get<2>(info.param));
    }

    void quietOmpl()
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    }

    template <class F>
    void expectInvalidNaming(F &&f, const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no srm::InvalidArgument; expected a message naming " << parts.front();
        }
        catch (const srm::InvalidArgument &e)
        {
            const std::string what = e.what();
            for (const auto &p : parts)
                EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
        }
    }
}  // namespace

TEST_P(ExplorationOnMap, ExploresCompletelyWithoutCollisions)
{
    const auto &[strategy, map, seed] = GetParam();
    const ev::World world = makeWorld(map);
    const ev::ExplorationOptions options = optionsFor(strategy, seed);
    const ev::ExplorationResult r = explore(world, options);
    expectCompleteExploration(world, options, r);
    EXPECT_EQ(r.metrics.strategy, strategy);
    EXPECT_EQ(r.metrics.map, map);
    EXPECT_EQ(r.metrics.seed, seed);
    EXPECT_EQ(r.metrics.labeller, "ground-truth");
    EXPECT_LE(r.metrics.reachableClustersLeft, r.metrics.clustersLeft);

    // Sanity against the full-knowledge reference tour.
    const double reference = referenceTourLength(world, options);
    EXPECT_GT(reference, 0.0);
    EXPECT_GE(r.metrics.pathLength, kMinReferenceRatio * reference)
        << "path " << r.metrics.pathLength << " m vs reference " << reference << " m; " << describe(r.metrics);
    std::printf("%s: path %.1f m (%.2f x reference %.1f m), mission %.1f s, coverage %.3f, decisions %zu, wall %.1f s\n",
                runName(::testing::TestParamInfo<RunParam>(GetParam(), 0)).c_str(), r.metrics.pathLength,
                r.metrics.pathLength / reference, reference, r.metrics.missionTime, r.metrics.coverage, r.metrics.decisions,
                r.metrics.wallTime);
}

INSTANTIATE_TEST_SUITE_P(Exploration, ExplorationOnMap,
                         ::testing::Combine(::testing::Values("srm", "nearest", "maxent", "combined"),
                                            ::testing::Values("map1", "map2", "map3", "map4"),
                                            ::testing::Values(1u, 2u)),
                         runName);

TEST(Exploration, SameSeedSameTrajectoryOtherSeedAnother)
{
    quietOmpl();
    const ev::World world = makeWorld("map1");
    const auto a = explore(world, optionsFor("srm", 1));
    const auto b = explore(world, optionsFor("srm", 1));
    const auto c = explore(world, optionsFor("srm", 2));

    ASSERT_EQ(a.trajectory.size(), b.trajectory.size()) << describe(a.metrics) << " / " << describe(b.metrics);
    for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    {
        ASSERT_EQ(a.trajectory[i].pose.x, b.trajectory[i].pose.x) << "point " << i;
        ASSERT_EQ(a.trajectory[i].pose.y, b.trajectory[i].pose.y) << "point " << i;
        ASSERT_EQ(a.trajectory[i].pose.yaw, b.trajectory[i].pose.yaw) << "point " << i;
        ASSERT_EQ(a.trajectory[i].travelTime, b.trajectory[i].travelTime) << "point " << i;
    }
    EXPECT_EQ(a.metrics.pathLength, b.metrics.pathLength);
    EXPECT_EQ(a.metrics.travelTime, b.metrics.travelTime);
    EXPECT_EQ(a.metrics.coverage, b.metrics.coverage);
    EXPECT_EQ(a.metrics.decisions, b.metrics.decisions);
    ASSERT_EQ(a.decisions.size(), b.decisions.size());
    for (std::size_t i = 0; i < a.decisions.size(); ++i)
    {
        EXPECT_EQ(a.decisions[i].goal, b.decisions[i].goal) << "decision " << i;
        EXPECT_EQ(a.decisions[i].reason, b.decisions[i].reason) << "decision " << i;
    }

    bool differs = a.trajectory.size() != c.trajectory.size();
    for (std::size_t i = 0; !differs && i < a.trajectory.size(); ++i)
        differs = std::abs(a.trajectory[i].pose.x - c.trajectory[i].pose.x) > 1e-9 ||
                  std::abs(a.trajectory[i].pose.y - c.trajectory[i].pose.y) > 1e-9;
    EXPECT_TRUE(differs) << "seeds 1 and 2 gave the same trajectory";
}

TEST(Exploration, SameSeedSameTrajectoryWithRrtstar)
{
    quietOmpl();
    const ev::World world = makeWorld("map4");
    const auto a = explore(world, optionsFor("combined", 3));
    const auto b = explore(world, optionsFor("combined", 3));
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size()) << describe(a.metrics) << " / " << describe(b.metrics);
    for (std::size_t i = 0; i < a.trajectory.size(); ++i)
    {
        ASSERT_EQ(a.trajectory[i].pose.x, b.trajectory[i].pose.x) << "point " << i;
        ASSERT_EQ(a.trajectory[i].pose.y, b.trajectory[i].pose.y) << "point " << i;
    }
    EXPECT_EQ(a.metrics.pathLength, b.metrics.pathLength);
}

TEST(Exploration, MissionTimeLimitStopsTheRun)
{
    quietOmpl();
    const ev::World world = makeWorld("map3");
    for (const std::string strategy : {"srm", "nearest"})
    {
        auto options = optionsFor(strategy, 1);
        options.missionTimeLimit = 5.0;
        const auto r = explore(world, options);
        const auto &m = r.metrics;
        EXPECT_EQ(m.stopReason, "time_limit") << describe(m);
        EXPECT_FALSE(m.finished) << describe(m);
        EXPECT_GE(m.missionTime, options.missionTimeLimit - 1e-9) << describe(m);
        EXPECT_LT(m.coverage, kMinCoverage) << describe(m);
        EXPECT_EQ(m.collisions, 0u) << describe(m);
        EXPECT_EQ(ev::countTrajectoryCollisions(world, r.trajectory, options.robot.radius), 0u);
    }
}

TEST(Exploration, BadOptionsThrowNamingTheField)
{
    quietOmpl();
    const ev::World world = makeWorld("map1");
    {
        auto o = optionsFor("srm", 1);
        o.robot.maxSpeed = -0.5;
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"maxSpeed", "-0.5"});
        expectInvalidNaming([&] { o.validate(); }, {"maxSpeed"});
    }
    {
        auto o = optionsFor("srm", 1);
        o.robot.radius = 0.0;
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"radius"});
    }
    {
        auto o = optionsFor("bogus", 1);
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"bogus", "nearest"});
    }
    {
        auto o = optionsFor("nearest", 1);
        o.planner = "warpdrive";
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"planner", "warpdrive"});
    }
    {
        auto o = optionsFor("nearest", 1);
        o.labeller = "psychic";
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"labeller", "psychic"});
    }
    {
        auto o = optionsFor("srm", 1);
        o.missionTimeLimit = -5.0;
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"missionTimeLimit", "-5"});
    }
    {
        auto o = optionsFor("srm", 1);
        o.misclassificationRate = 1.5;
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"misclassificationRate", "1.5"});
    }
    {
        const ev::World unlabelled = makeWorld("map1", false);
        auto o = optionsFor("srm", 1);
        o.labeller = "ground-truth";
        expectInvalidNaming([&] { ev::Exploration e(unlabelled, o); }, {"ground-truth", "label"});
    }
    {
        // A wall cell (occupied in the ground truth, inside the outline).
        const auto &g = world.geometry();
        std::optional<srm::Position> wall;
        for (int y = 0; y < g.height && !wall; ++y)
            for (int x = 0; x < g.width && !wall; ++x)
                if (world.state(srm::Index(x, y)) == srm::CellState::Occupied)
                {
                    const srm::Position p = g.cellCenter(srm::Index(x, y));
                    if (world.clearance(p) <= 0.0)
                        wall = p;
                }
        ASSERT_TRUE(wall.has_value());
        auto o = optionsFor("srm", 1);
        o.start = srm::Pose2D{wall->x(), wall->y(), 0.0};
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"start"});
    }
    {
        auto o = optionsFor("srm", 1);
        o.start = srm::Pose2D{-1000.0, 5.0, 0.0};
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"start", "-1000", "outside"});
        o.start = srm::Pose2D{std::nan(""), 5.0, 0.0};
        expectInvalidNaming([&] { ev::Exploration e(world, o); }, {"start"});
    }
}

TEST(Exploration, DefaultStartOnAWorldWithoutStart)
{
    quietOmpl();
    for (const std::string map : {"map1", "map2", "map3", "map4"})
    {
        const ev::World declared = makeWorld(map);
        const ev::World world = makeWorld(map, true, false);
        ASSERT_FALSE(world.start().has_value());
        const double radius = ev::RobotModel().radius;
        const srm::Pose2D p = ev::defaultStart(world, radius);
        EXPECT_TRUE(world.discFits(srm::Position(p.x, p.y), radius)) << map << ": (" << p.x << ", " << p.y << ")";
        EXPECT_TRUE(std::isfinite(p.yaw));
        // It lies in the big free region, from which (almost) as much is reachable as from the declared start.
        const double fromDefault = ev::reachableFreeArea(world, srm::Position(p.x, p.y), radius);
        const double fromDeclared =
            ev::reachableFreeArea(declared, srm::Position(declared.start()->x, declared.start()->y), radius);
        EXPECT_GE(fromDefault, 0.99 * fromDeclared) << map;

        // With no start given, the loop starts at explorationStart(): defaultStart() for the radius the road map
        // grows with, which leaves room for the clearance margins.
        const auto options = optionsFor("nearest", 1);
        const srm::Pose2D q = ev::explorationStart(world, options);
        EXPECT_TRUE(world.discFits(srm::Position(q.x, q.y), radius + 0.1)) << map;
        ev::Exploration e(world, options);
        EXPECT_DOUBLE_EQ(e.pose().x, q.x) << map;
        EXPECT_DOUBLE_EQ(e.pose().y, q.y) << map;
    }
}

TEST(Exploration, GeometricLabellerStillFinishes)
{
    quietOmpl();
    const ev::World world = makeWorld("map1");
    auto options = optionsFor("srm", 1);
    options.labeller = "geometric";
    const auto r = explore(world, options);
    EXPECT_EQ(r.metrics.labeller, "geometric");
    expectCompleteExploration(world, options, r);
}

TEST(Exploration, UnlabelledWorldUsesGeometricLabellerAndFinishes)
{
    quietOmpl();
    const ev::World world = makeWorld("map2", false);
    auto options = optionsFor("srm", 1);
    const auto r = explore(world, options);
    EXPECT_EQ(r.metrics.labeller, "geometric");
    expectCompleteExploration(world, options, r);
}

TEST(Exploration, OtherPlannersFinish)
{
    quietOmpl();
    const ev::World world = makeWorld("map1");
    {
        auto options = optionsFor("nearest", 1);
        options.planner = "rrtstar";
        const auto r = explore(world, options);
        EXPECT_EQ(r.metrics.planner, "rrtstar");
        expectCompleteExploration(world, options, r);
    }
    {
        auto options = optionsFor("srm", 1);
        options.planner = "grid";
        const auto r = explore(world, options);
        EXPECT_EQ(r.metrics.planner, "grid");
        expectCompleteExploration(world, options, r);
    }
}

TEST(Exploration, StepByStepMatchesRun)
{
    quietOmpl();
    const ev::World world = makeWorld("map4");
    const auto options = optionsFor("nearest", 1);
    ev::Exploration stepped(world, options);
    std::size_t steps = 0;
    while (stepped.step())
        ASSERT_LT(++steps, 5000u);
    EXPECT_TRUE(stepped.done());
    EXPECT_FALSE(stepped.step()) << "step() after the end";
    const auto ran = explore(world, options);
    EXPECT_EQ(stepped.result().metrics.pathLength, ran.metrics.pathLength);
    EXPECT_EQ(stepped.result().trajectory.size(), ran.trajectory.size());
}
