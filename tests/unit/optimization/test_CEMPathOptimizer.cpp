/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// CEMPathOptimizer: never worse than the input, every accepted candidate valid (independent fine check) and within
// the length bound, reproducible under a seed, prompt under a tight termination condition, and on a corridor with
// unexplored side openings clearly more informative than the shortest path.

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
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

#include "unit/optimization/OptimizationTestMaps.h"

namespace
{

    /** \brief The defaults (Debug builds: fewer samples and iterations). */
    CEMOptions fullOptions()
    {
        CEMOptions o;
        if (!kOptimizedBuild)
        {
            o.samplesPerIteration = 24;
            o.iterations = 10;
        }
        return o;
    }

    CEMOptions quickOptions()
    {
        CEMOptions o;
        o.samplesPerIteration = kOptimizedBuild ? 32 : 10;
        o.iterations = kOptimizedBuild ? 15 : 5;
        return o;
    }
}  // namespace

TEST(CEMOptions, ValidateNamesTheField)
{
    CEMOptions o;
    EXPECT_NO_THROW(o.validate());
    o.eliteFraction = 0.0;
    try
    {
        o.validate();
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("eliteFraction"), std::string::npos) << e.what();
    }
    o = CEMOptions();
    o.maxTurningAngle = 4.0;
    EXPECT_THROW(o.validate(), srm::InvalidArgument);
    const Scenario s(corridorWithOpenings());
    EXPECT_THROW(CEMPathOptimizer(s.si(), nullptr), srm::InvalidArgument);
    EXPECT_THROW(CEMPathOptimizer(nullptr, s.reward), srm::InvalidArgument);
}

TEST(CEMPathOptimizer, CorridorGathersMoreInformationThanTheShortestPath)
{
    const Scenario s(corridorWithOpenings());
    const og::PathGeometric sparse = s.path(corridorSparsePath());
    ASSERT_EQ(s.invalidSamples(sparse), 0u);

    // The shortest path satisfying the constraints: OMPL's shortcutting (the paper's Fig. 9(a) black line).
    og::PathGeometric shortest = sparse;
    og::PathSimplifier(s.si()).simplifyMax(shortest);
    const PathEvaluation shortestEval = s.reward->evaluate(shortest);

    og::PathGeometric path = sparse;
    CEMOptions o = fullOptions();
    std::size_t observed = 0;
    o.observer = [&](const std::vector<Position> &p, double)
    {
        ++observed;
        EXPECT_LE(PathReward::pathLength(p), PathReward::pathLength(corridorSparsePath()) * (1 + 1e-12));
    };
    CEMPathOptimizer cem(s.si(), s.reward, o);
    const PathOptimizationResult r = cem.optimize(path, ob::plannerNonTerminatingCondition());
    std::printf(
        "[ corridor ] sparse: I %.1f bits, l %.2f m, C %.2f | shortest: I %.1f, l %.2f, C %.2f | CEM: I %.1f, "
        "l %.2f, C %.2f (%u iterations, %zu accepted, %zu rejected: %zu length, %zu turning, %zu state, %zu "
        "motion; %.2f s%s)\n",
        r.input.information, r.input.length, r.input.reward, shortestEval.information, shortestEval.length,
        shortestEval.reward, r.output.information, r.output.length, r.output.reward, r.iterations, r.samplesAccepted,
        r.samplesRejected, r.rejectedLength, r.rejectedTurning, r.rejectedState, r.rejectedMotion, r.time,
        r.converged ? ", converged" : "");
    EXPECT_TRUE(r.improved);
    EXPECT_EQ(observed, r.samplesAccepted);
    EXPECT_EQ(s.invalidSamples(path), 0u);
    EXPECT_LE(r.output.length, r.lengthBound * (1 + 1e-12));
    EXPECT_NEAR(r.lengthBound, PathReward::pathLength(corridorSparsePath()), 1e-9);
    EXPECT_LT(r.output.reward, r.input.reward);
    EXPECT_LT(r.output.reward, shortestEval.reward);
    // Clearly more information than the shortest path, within l(P_hat).
    EXPECT_GT(r.output.information, 1.2 * shortestEval.information);
    // The per-iteration record is non-increasing and ends at the result.
    ASSERT_EQ(r.bestRewardPerIteration.size(), r.iterations);
    for (std::size_t i = 1; i < r.bestRewardPerIteration.size(); ++i)
        EXPECT_LE(r.bestRewardPerIteration[i], r.bestRewardPerIteration[i - 1]);
    EXPECT_NEAR(r.bestRewardPerIteration.back(), r.output.reward, 1e-9 * std::abs(r.output.reward));
    EXPECT_NEAR(s.reward->evaluate(path).reward, r.output.reward, 1e-12);
}

TEST(CEMPathOptimizer, EveryAcceptedCandidateIsValid)
{
    const Scenario s(corridorWithOpenings());
    const og::PathGeometric sparse = s.path(corridorSparsePath());
    const double bound = sparse.length();
    CEMOptions o;
    o.samplesPerIteration = kOptimizedBuild ? 12 : 8;
    o.iterations = kOptimizedBuild ? 6 : 3;
    o.maxTurningAngle = 1.2;
    std::size_t checked = 0;
    o.observer = [&](const std::vector<Position> &p, double)
    {
        ++checked;
        const og::PathGeometric candidate = s.path(p);
        EXPECT_EQ(
            srm::planners::countInvalidPathSamples(
                candidate, s.map, kRadius, srm::planners::gridCheckerTolerance(s.map.geometry().resolution), 0.02),
            0u);
        EXPECT_LE(PathReward::pathLength(p), bound * (1 + 1e-12));
        EXPECT_LE(PathConstraints::maxTurningAngle(p), 1.2 + 1e-9);
        EXPECT_EQ(p.front(), Position(1.0, 4.0));
        EXPECT_EQ(p.back(), Position(15.0, 4.0));
    };
    og::PathGeometric path = sparse;
    const PathOptimizationResult r = CEMPathOptimizer(s.si(), s.reward, o).optimize(path, 10.0);
    EXPECT_GT(checked, kOptimizedBuild ? 20u : 8u);
    EXPECT_EQ(checked, r.samplesAccepted);
    EXPECT_GT(r.samplesRejected, 0u);
}

TEST(CEMPathOptimizer, NeverWorseThanTheInput)
{
    // The shortest path as input: its length is the bound, so hardly anything else is feasible.
    const Scenario s(corridorWithOpenings());
    og::PathGeometric straight = s.path({Position(1.0, 4.0), Position(8.0, 4.0), Position(15.0, 4.0)});
    const og::PathGeometric before = straight;
    const PathOptimizationResult r = CEMPathOptimizer(s.si(), s.reward, quickOptions()).optimize(straight, 10.0);
    EXPECT_LE(r.output.reward, r.input.reward);
    if (!r.improved)
    {
        ASSERT_EQ(straight.getStateCount(), before.getStateCount());
        for (unsigned int i = 0; i < straight.getStateCount(); ++i)
            EXPECT_TRUE(s.si()->equalStates(straight.getState(i), before.getState(i)));
    }
    // A start and goal only: nothing to vary, returned as is.
    og::PathGeometric two = s.path({Position(1.0, 4.0), Position(15.0, 4.0)});
    const PathOptimizationResult r2 = CEMPathOptimizer(s.si(), s.reward).optimize(two, 1.0);
    EXPECT_FALSE(r2.improved);
    EXPECT_TRUE(r2.converged);
    EXPECT_EQ(two.getStateCount(), 2u);
    // An input in collision (through the south wall) stays when nothing valid beats it... and any replacement is
    // valid.
    og::PathGeometric bad = s.path({Position(1.0, 4.0), Position(6.0, 2.0), Position(15.0, 4.0)});
    const PathOptimizationResult r3 = CEMPathOptimizer(s.si(), s.reward, quickOptions()).optimize(bad, 10.0);
    EXPECT_LE(r3.output.reward, r3.input.reward);
    if (r3.improved)
    {
        EXPECT_EQ(s.invalidSamples(bad), 0u);
    }
    EXPECT_THROW(CEMPathOptimizer(s.si(), s.reward).optimize(*std::make_unique<og::PathGeometric>(s.si()), 1.0),
                 srm::InvalidArgument);
}

TEST(CEMPathOptimizer, NeverWorseOnPartialMapPaths)
{
    const Scenario s(scannedMap1(), PathRewardOptions());
    // Sparse paths along the south corridor of map1 (y in [3.75, 5.55]) and into an office through its door.
    const std::vector<std::vector<Position>> inputs{
        {Position(2.0, 4.65), Position(4.0, 4.3), Position(6.0, 5.0), Position(9.0, 4.4), Position(12.0, 4.9)},
        {Position(7.5, 4.65), Position(5.8, 4.2), Position(5.75, 3.0), Position(5.0, 2.0)},
        {Position(12.5, 5.2), Position(10.0, 4.2), Position(8.0, 5.1), Position(3.0, 4.5)},
    };
    for (const auto &input : inputs)
    {
        og::PathGeometric path = s.path(input);
        ASSERT_EQ(s.invalidSamples(path), 0u);
        const PathOptimizationResult r = CEMPathOptimizer(s.si(), s.reward, quickOptions()).optimize(path, 10.0);
        std::printf("[ map1 ] C %.2f -> %.2f, I %.1f -> %.1f, l %.2f -> %.2f (bound %.2f), %.2f s\n", r.input.reward,
                    r.output.reward, r.input.information, r.output.information, r.input.length, r.output.length,
                    r.lengthBound, r.time);
        EXPECT_LE(r.output.reward, r.input.reward);
        EXPECT_LE(r.output.length, r.lengthBound * (1 + 1e-12));
        EXPECT_EQ(s.invalidSamples(path), 0u);
    }
}

TEST(CEMPathOptimizer, RelaxationRecoversFromAnInputBeyondTheTurningLimit)
{
    // A road-map-like path with via-points 0.5 m apart that runs 2 m down the corridor, doubles back onto a parallel
    // line (two turns of about 141 degrees, beyond the 135 degree limit) and goes on to the end. Sampled around the
    // input, a candidate must straighten both corners at once within l(P_hat); started from the relaxed via-points
    // (CEMOptions::relaxationSweeps), more candidates are feasible and the result is better.
    const Scenario s(corridorWithOpenings());
    std::vector<Position> input;
    for (double x = 1.0; x <= 3.0 + 1e-9; x += 0.5)
        input.emplace_back(x, 3.8);
    for (double x = 2.5; x <= 15.0 + 1e-9; x += 0.5)
        input.emplace_back(x, 4.2);
    ASSERT_GT(PathConstraints::maxTurningAngle(input), CEMOptions().maxTurningAngle);
    auto run = [&](unsigned int sweeps)
    {
        CEMOptions o = quickOptions();
        o.relaxationSweeps = sweeps;
        og::PathGeometric path = s.path(input);
        const PathOptimizationResult r = CEMPathOptimizer(s.si(), s.reward, o).optimize(path, 10.0);
        return std::make_pair(r, srm::planners::pathPositions(path));
    };
    const auto [plain, plainPath] = run(0);
    const auto [relaxed, relaxedPath] = run(30);
    std::printf("[ turning ] accepted without relaxation %zu (improved %d), with %zu (improved %d): C %.2f -> %.2f\n",
                plain.samplesAccepted, plain.improved, relaxed.samplesAccepted, relaxed.improved, relaxed.input.reward,
                relaxed.output.reward);
    EXPECT_GT(relaxed.samplesAccepted, plain.samplesAccepted);
    EXPECT_LT(relaxed.output.reward, plain.output.reward);
    ASSERT_TRUE(relaxed.improved);
    EXPECT_LT(relaxed.output.reward, relaxed.input.reward);
    EXPECT_LE(relaxed.output.length, relaxed.lengthBound * (1 + 1e-12));
    EXPECT_LE(PathConstraints::maxTurningAngle(relaxedPath), CEMOptions().maxTurningAngle + 1e-9);
    EXPECT_EQ(s.invalidSamples(s.path(relaxedPath)), 0u);
    EXPECT_EQ(relaxedPath.front(), input.front());
    EXPECT_EQ(relaxedPath.back(), input.back());
}

TEST(CEMPathOptimizer, SameSeedSamePath)
{
    const Scenario s(corridorWithOpenings());
    auto run = [&](std::uint_fast32_t seed)
    {
        CEMOptions o = quickOptions();
        o.seed = seed;
        og::PathGeometric path = s.path(corridorSparsePath());
        CEMPathOptimizer(s.si(), s.reward, o).optimize(path, ob::plannerNonTerminatingCondition());
        return srm::planners::pathPositions(path);
    };
    const auto a = run(5), b = run(5), c = run(6);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], b[i]) << i;
    bool differs = a.size() != c.size();
    for (std::size_t i = 0; !differs && i < a.size(); ++i)
        differs = a[i] != c[i];
    EXPECT_TRUE(differs);
}

TEST(CEMPathOptimizer, TightTerminationReturnsPromptlyWithAValidPath)
{
    const Scenario s(corridorWithOpenings());
    // A condition that fires after 10 checks: at most 10 draws happen.
    int calls = 0;
    const ob::PlannerTerminationCondition afterTen([&] { return ++calls > 10; });
    og::PathGeometric path = s.path(corridorSparsePath());
    const PathOptimizationResult r = CEMPathOptimizer(s.si(), s.reward, fullOptions()).optimize(path, afterTen);
    EXPECT_TRUE(r.terminated);
    EXPECT_LE(r.samplesAccepted + r.samplesRejected, 10u);
    EXPECT_EQ(s.invalidSamples(path), 0u);
    EXPECT_LE(r.output.reward, r.input.reward);

    // A 20 ms budget: returns well within a second (the input's and the output's exact evaluations included).
    og::PathGeometric timed = s.path(corridorSparsePath());
    const auto t0 = std::chrono::steady_clock::now();
    const PathOptimizationResult rt = CEMPathOptimizer(s.si(), s.reward).optimize(timed, 0.02);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(elapsed, kOptimizedBuild ? 1.0 : 5.0);
    EXPECT_EQ(s.invalidSamples(timed), 0u);
    EXPECT_LE(rt.output.reward, rt.input.reward);

    // Already terminated: no draw at all, the input comes back.
    og::PathGeometric untouched = s.path(corridorSparsePath());
    const PathOptimizationResult r0 =
        CEMPathOptimizer(s.si(), s.reward).optimize(untouched, ob::plannerAlwaysTerminatingCondition());
    EXPECT_TRUE(r0.terminated);
    EXPECT_FALSE(r0.improved);
    EXPECT_EQ(r0.samplesAccepted + r0.samplesRejected, 0u);
}

TEST(CEMPathOptimizer, WorksInSE2)
{
    const OccupancyGrid grid = corridorWithOpenings();
    const GridMap map = GridMap::fromOccupancyGrid(grid);
    srm::planners::GridSetupOptions so;
    so.se2 = true;
    auto ss = srm::planners::makeGridSetup(map, kRadius, so);
    const auto &si = ss->getSpaceInformation();
    og::PathGeometric path(si);
    for (const Position &x : corridorSparsePath())
        path.append(srm::planners::toState(si->getStateSpace(), x, 0.3).get());
    auto reward = std::make_shared<PathReward>(grid, corridorRewardOptions());
    const PathOptimizationResult r = CEMPathOptimizer(si, reward, quickOptions()).optimize(path, 10.0);
    EXPECT_TRUE(r.improved);
    EXPECT_EQ(srm::planners::countInvalidPathSamples(path, map, kRadius,
                                                     srm::planners::gridCheckerTolerance(map.geometry().resolution)),
              0u);
    // Start and goal keep their yaw.
    EXPECT_NEAR(srm::planners::poseFromState(*si->getStateSpace(), path.getState(0)).yaw, 0.3, 1e-12);
}
