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

#include "unit/optimization/OptimizationTestMaps.h"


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
