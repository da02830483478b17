// Integration tests of the SRM planner (srm::planners::SRM) in OMPL: on the four test maps, fully known, standalone
// mode; inside SimpleSetup and ompl::tools::Benchmark beside RRTstar and LazyPRM; termination and clear() semantics.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ev = srm::evaluation;
using srm::planners::SRM;

namespace
{
    constexpr double robotRadius = 0.2;

    struct Problem
    {
        ev::RenderedMap rendered;
        og::SimpleSetupPtr ss;
    };

    // A fully known test map: occupied and unknown cells are obstacles.
    Problem makeProblem(const std::string &name, double resolution = 0.05,
                        const srm::planners::GridSetupOptions &options = srm::planners::GridSetupOptions())
    {
        Problem p{ev::renderEmbeddedMap(name, resolution), nullptr};
        p.ss = srm::planners::makeGridSetup(srm::planners::GridMap::fromMapFile(p.rendered.map, 2.0), robotRadius,
                                            options);
        return p;
    }

    srm::Position randomValidPosition(const Problem &p, ompl::RNG &rng)
    {
        const auto &g = p.rendered.map.geometry;
        const auto &si = p.ss->getSpaceInformation();
        for (;;)
        {
            const srm::Position q(rng.uniformReal(g.origin.x(), g.maxCorner().x()),
                                  rng.uniformReal(g.origin.y(), g.maxCorner().y()));
            auto st = srm::planners::toState(si->getStateSpace(), q);
            if (si->isValid(st.get()))
                return q;
        }
    }

    class SRMOnTestMap : public ::testing::TestWithParam<std::string>
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            ompl::RNG::setSeed(1234);
        }
    };
}  // namespace

TEST_P(SRMOnTestMap, HundredRandomQueriesSucceedWithValidPaths)
{
    Problem p = makeProblem(GetParam());
    auto planner = std::make_shared<SRM>(p.ss->getSpaceInformation());
    p.ss->setPlanner(planner);
    ompl::RNG rng(99);
    int solved = 0, invalidPaths = 0;
    const int queries = 100;
    const auto &space = p.ss->getStateSpace();
    for (int q = 0; q < queries; ++q)
    {
        const auto a = randomValidPosition(p, rng), b = randomValidPosition(p, rng);
        p.ss->clearStartStates();
        p.ss->setStartAndGoalStates(srm::planners::toState(space, a), srm::planners::toState(space, b));
        planner->clearQuery();
        const auto status = p.ss->solve(1.0);
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
            continue;
        ++solved;
        const auto &path = p.ss->getSolutionPath();
        // Independent check at 0.01 m against the ground truth, by brute force over the cells near each sample.
        if (srm::planners::countInvalidPathSamples(path, p.rendered.map, robotRadius,
                                                   srm::planners::gridCheckerTolerance(0.05)) != 0)
            ++invalidPaths;
        EXPECT_TRUE(path.check());
    }
    EXPECT_GE(solved, 99) << "of " << queries << " queries on " << GetParam();
    EXPECT_EQ(invalidPaths, 0);
    EXPECT_GT(planner->getRoadMap().vertexCount(), 10u);
}

INSTANTIATE_TEST_SUITE_P(TestMaps, SRMOnTestMap, ::testing::Values("map1", "map2", "map3", "map4"));

TEST(SRMPlanner, ClearIsRepeatableAndSolveAfterClearWorks)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Problem p = makeProblem("map1", 0.1);
    auto planner = std::make_shared<SRM>(p.ss->getSpaceInformation());
    p.ss->setPlanner(planner);
    ompl::RNG rng(5);
    const auto &space = p.ss->getStateSpace();
    for (int k = 0; k < 3; ++k)
    {
        p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                    srm::planners::toState(space, randomValidPosition(p, rng)));
        EXPECT_EQ(p.ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
        p.ss->clear();
        p.ss->clear();
        EXPECT_EQ(planner->getRoadMap().vertexCount(), 0u);
    }
}

TEST(SRMPlanner, ClearQueryKeepsTheRoadMap)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Problem p = makeProblem("map2", 0.1);
    auto planner = std::make_shared<SRM>(p.ss->getSpaceInformation());
    p.ss->setPlanner(planner);
    ompl::RNG rng(6);
    const auto &space = p.ss->getStateSpace();
    p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                srm::planners::toState(space, randomValidPosition(p, rng)));
    ASSERT_EQ(p.ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const auto n = planner->getRoadMap().vertexCount();
    planner->clearQuery();
    EXPECT_GE(planner->getRoadMap().vertexCount(), n);
}

TEST(SRMPlanner, GivenRoadMapSurvivesClear)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Problem p = makeProblem("map3", 0.1);
    auto grower = std::make_shared<SRM>(p.ss->getSpaceInformation());
    p.ss->setPlanner(grower);
    ompl::RNG rng(7);
    const auto &space = p.ss->getStateSpace();
    p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                srm::planners::toState(space, randomValidPosition(p, rng)));
    ASSERT_EQ(p.ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const srm::RoadMap built = grower->getRoadMap();

    auto planner = std::make_shared<SRM>(p.ss->getSpaceInformation());
    planner->setRoadMap(built);
    planner->setGrowGivenRoadMap(true);
    p.ss->setPlanner(planner);
    for (int k = 0; k < 3; ++k)
    {
        p.ss->clear();
        EXPECT_EQ(planner->getRoadMap().vertexCount(), built.vertexCount());
        p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                    srm::planners::toState(space, randomValidPosition(p, rng)));
        EXPECT_EQ(p.ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    }
}

TEST(SRMPlanner, ReturnsByTerminationConditionWhenOnlyStartAndGoalAreValid)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(0.0, 10.0);
    auto ss = std::make_shared<og::SimpleSetup>(space);
    ss->setStateValidityChecker([](const ob::State *s) {
        const auto *v = s->as<ob::RealVectorStateSpace::StateType>();
        const bool isStart = std::abs(v->values[0] - 1.0) < 1e-9 && std::abs(v->values[1] - 1.0) < 1e-9;
        const bool isGoal = std::abs(v->values[0] - 9.0) < 1e-9 && std::abs(v->values[1] - 9.0) < 1e-9;
        return isStart || isGoal;
    });
    ob::ScopedState<> start(space), goal(space);
    start[0] = start[1] = 1.0;
    goal[0] = goal[1] = 9.0;
    ss->setStartAndGoalStates(start, goal);
    ss->setPlanner(std::make_shared<SRM>(ss->getSpaceInformation()));
    const auto status = ss->solve(0.2);
    EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(ss->haveExactSolutionPath());
}

TEST(SRMPlanner, SE2StatesWork)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    srm::planners::GridSetupOptions options;
    options.se2 = true;
    Problem p = makeProblem("map4", 0.1, options);
    const auto &rendered = p.rendered;
    auto ss = p.ss;
    ss->setPlanner(std::make_shared<SRM>(ss->getSpaceInformation()));
    ompl::RNG rng(8);
    ss->setStartAndGoalStates(srm::planners::toState(ss->getStateSpace(), randomValidPosition(p, rng), 0.3),
                              srm::planners::toState(ss->getStateSpace(), randomValidPosition(p, rng), -1.0));
    ASSERT_EQ(ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(srm::planners::countInvalidPathSamples(ss->getSolutionPath(), rendered.map, robotRadius,
                                                     srm::planners::gridCheckerTolerance(0.1)),
              0u);
}

TEST(SRMPlanner, PlannerDataHasBothEdgeDirectionsWithWeights)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Problem p = makeProblem("map1", 0.1);
    auto planner = std::make_shared<SRM>(p.ss->getSpaceInformation());
    p.ss->setPlanner(planner);
    ompl::RNG rng(9);
    const auto &space = p.ss->getStateSpace();
    p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                srm::planners::toState(space, randomValidPosition(p, rng)));
    ASSERT_EQ(p.ss->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(p.ss->getSpaceInformation());
    planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), planner->getRoadMap().vertexCount());
    EXPECT_EQ(data.numEdges(), 2 * planner->getRoadMap().edgeCount());
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 1u);
    for (unsigned int v = 0; v < data.numVertices(); ++v)
    {
        std::vector<unsigned int> out;
        data.getEdges(v, out);
        for (const unsigned int u : out)
        {
            EXPECT_TRUE(data.edgeExists(u, v));
            ob::Cost w;
            ASSERT_TRUE(data.getEdgeWeight(v, u, &w));
            EXPECT_NEAR(w.value(), p.ss->getSpaceInformation()->distance(data.getVertex(v).getState(),
                                                                        data.getVertex(u).getState()),
                        1e-9);
        }
    }
}

TEST(SRMPlanner, BenchmarkLogHasParametersAndProperties)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    Problem p = makeProblem("map2", 0.1);
    ompl::RNG rng(10);
    const auto &space = p.ss->getStateSpace();
    p.ss->setStartAndGoalStates(srm::planners::toState(space, randomValidPosition(p, rng)),
                                srm::planners::toState(space, randomValidPosition(p, rng)));
    ompl::tools::Benchmark bench(*p.ss, "srm_test");
    bench.addPlanner(std::make_shared<SRM>(p.ss->getSpaceInformation()));
    bench.addPlanner(std::make_shared<og::RRTstar>(p.ss->getSpaceInformation()));
    bench.addPlanner(std::make_shared<og::LazyPRM>(p.ss->getSpaceInformation()));
    ompl::tools::Benchmark::Request request(0.3, 1000.0, 2, 0.5, false, false, false);  // no console files
    bench.benchmark(request);
    const auto file = (std::filesystem::temp_directory_path() / "srm_benchmark_test.log").string();
    ASSERT_TRUE(bench.saveResultsToFile(file.c_str()));
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string log = text.str();
    std::remove(file.c_str());
    EXPECT_NE(log.find("geometric_SRM"), std::string::npos);
    EXPECT_NE(log.find("min_vertex_distance"), std::string::npos);
    EXPECT_NE(log.find("rays_per_scan"), std::string::npos);
    EXPECT_NE(log.find("bridge_radius"), std::string::npos);
    EXPECT_NE(log.find("reconnect_radius"), std::string::npos);
    EXPECT_NE(log.find("lazy repairs INTEGER"), std::string::npos);
    EXPECT_NE(log.find("geometric_RRTstar"), std::string::npos);
    EXPECT_NE(log.find("geometric_LazyPRM"), std::string::npos);
    const auto &exp = bench.getRecordedExperimentData();
    ASSERT_EQ(exp.planners.size(), 3u);
    for (const auto &run : exp.planners[0].runs)
        EXPECT_EQ(run.at("solved BOOLEAN"), "1");
}
