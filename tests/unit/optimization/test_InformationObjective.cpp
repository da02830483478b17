/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// InformationObjective: an additive, non-negative OMPL cost with an admissible heuristic and an explicit threshold,
// usable by RRT* and SRM, that ranks the paths of a corridor with side openings as the exact reward C does.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/optimization/InformationObjective.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

#include "unit/optimization/OptimizationTestMaps.h"

namespace
{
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

    /** \brief 12 m x 8 m at 0.05 m: a known free area (y < 5 m, free cells at the lower clamping bound) with a
        known block in the middle (x in [3, 9], y in [2, 3.5]) and unexplored space north of y = 5 m. From (1, 2.75) to
        (11, 2.75) two routes of equal length pass the block: the south one through known space, the north one along
        the unexplored space, whose novelty is spread along the route. */
    OccupancyGrid twoRoutes()
    {
        GridGeometry g;
        g.resolution = 0.05;
        g.width = 240;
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
                const bool block = in(c.x(), 3.0, 9.0) && in(c.y(), 2.0, 3.5);
                if (border || block)
                    grid.setLogOdds(Index(x, y), wallL);
                else if (c.y() < 5.0)
                    grid.setLogOdds(Index(x, y), freeL);
            }
        return grid;
    }

    /** \brief Paths from (1, 2.75) to (11, 2.75) around the block of twoRoutes(). */
    std::vector<std::vector<Position>> twoRouteCandidates()
    {
        const Position a(1.0, 2.75), b(11.0, 2.75);
        return {
            {a, Position(2.5, 1.2), Position(9.5, 1.2), b},  // south
            {a, Position(2.5, 4.3), Position(9.5, 4.3), b},  // north
            {a, Position(2.5, 4.8), Position(9.5, 4.8), b},  // north, at the edge
            {a, Position(2.5, 1.2), Position(4.5, 0.5), Position(6.5, 1.6), Position(9.5, 1.2), b},  // south, wiggling
            {a, Position(2.5, 4.3), Position(6.0, 6.5), Position(9.5, 4.3), b},                      // north, a bump
            {a, Position(2.5, 4.3), Position(6.0, 7.5), Position(9.5, 4.3), b},  // north, a big bump
            // North, with a look into the unexplored space and back (lingering).
            {a, Position(2.0, 4.0), Position(2.5, 5.5), Position(3.0, 4.0), Position(9.5, 4.3), b},
        };
    }
}  // namespace

TEST(InformationObjectiveOptions, ValidateNamesTheField)
{
    InformationObjectiveOptions o;
    EXPECT_NO_THROW(o.validate());
    o.epsilon = 0.0;
    try
    {
        o.validate();
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("epsilon"), std::string::npos) << e.what();
    }
    const Scenario s(corridorWithOpenings());
    // No scale and no reference path.
    EXPECT_THROW(InformationObjective(s.si(), s.reward, InformationObjectiveOptions()), srm::InvalidArgument);
    EXPECT_THROW(InformationObjective(s.si(), nullptr, s.path({Position(1, 4), Position(15, 4)})),
                 srm::InvalidArgument);
    // A reference path that sees nothing: outside the map.
    EXPECT_THROW(InformationObjective(s.si(), s.reward, s.path({Position(-5, -5), Position(-4, -5)})),
                 srm::InvalidArgument);
}

TEST(InformationObjective, NonNegativeBoundedAdmissibleAndAdditive)
{
    const Scenario s(corridorWithOpenings());
    const InformationObjective obj(s.si(), s.reward, s.path({Position(1, 4), Position(15, 4)}));
    EXPECT_GT(obj.informationScale(), 0.0);
    EXPECT_NEAR(obj.informationScale(), 0.2 * obj.information({Position(1, 4), Position(15, 4)}),
                1e-6 * obj.informationScale());
    const auto &space = s.si()->getStateSpace();
    ompl::RNG rng(3);
    for (int k = 0; k < (kOptimizedBuild ? 60 : 10); ++k)
    {
        const Position a(rng.uniformReal(0.5, 15.5), rng.uniformReal(0.5, 7.5));
        const Position b(rng.uniformReal(0.5, 15.5), rng.uniformReal(0.5, 7.5));
        const auto sa = srm::planners::toState(space, a), sb = srm::planners::toState(space, b);
        const double l = (b - a).norm();
        const double c = obj.motionCost(sa.get(), sb.get()).value();
        EXPECT_GE(c, obj.epsilon() * l * (1 - 1e-12));
        EXPECT_LE(c, l * (1 + 1e-12));
        EXPECT_LE(obj.motionCostHeuristic(sa.get(), sb.get()).value(), c + 1e-12);
        EXPECT_NEAR(obj.motionCost(sb.get(), sa.get()).value(), c, 1e-6 * std::max(1.0, c));  // symmetric
        // Additive: splitting a motion changes its cost only by the midpoint rule's discretisation.
        const Position m = 0.5 * (a + b);
        const double split = obj.segmentCost(a, m) + obj.segmentCost(m, b);
        EXPECT_NEAR(split, c, 0.05 * c + 0.05);
    }
    // Information changes the cost per metre: walking north into the first opening reveals much, walking west along
    // the known corridor's end nothing.
    EXPECT_LT(obj.costPerMetre(Position(4.5, 4.5), M_PI / 2), 0.5);
    EXPECT_GT(obj.costPerMetre(Position(1.5, 4.0), M_PI), 0.9);
    for (const double heading : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0})
    {
        const double w = obj.costPerMetre(Position(8.0, 3.8), heading);
        EXPECT_GE(w, obj.epsilon());
        EXPECT_LE(w, 1.0);
    }
    EXPECT_EQ(obj.stateCost(srm::planners::toState(space, Position(2, 4)).get()).value(), 0.0);

    // Cost-to-go: epsilon times the distance to the goal state minus its threshold.
    ob::GoalState goal(s.si());
    goal.setState(srm::planners::toState(space, Position(15, 4)));
    goal.setThreshold(0.1);
    const auto start = srm::planners::toState(space, Position(1, 4));
    EXPECT_TRUE(obj.hasCostToGoHeuristic());
    EXPECT_NEAR(obj.costToGo(start.get(), &goal).value(), obj.epsilon() * (14.0 - 0.1), 1e-12);
    EXPECT_LE(obj.costToGo(start.get(), &goal).value(), obj.pathCost({Position(1, 4), Position(15, 4)}));
}

TEST(InformationObjective, ThresholdNeverSatisfiedByDefault)
{
    const Scenario s(corridorWithOpenings());
    const InformationObjective obj(s.si(), s.reward, s.path({Position(1, 4), Position(15, 4)}));
    EXPECT_EQ(obj.getCostThreshold().value(), 0.0);
    EXPECT_FALSE(obj.isSatisfied(ob::Cost(0.0)));
    EXPECT_FALSE(obj.isSatisfied(ob::Cost(1e-9)));
    InformationObjectiveOptions o;
    o.costThreshold = 5.0;
    const InformationObjective asked(s.si(), s.reward, s.path({Position(1, 4), Position(15, 4)}), o);
    EXPECT_TRUE(asked.isSatisfied(ob::Cost(4.0)));
    EXPECT_FALSE(asked.isSatisfied(ob::Cost(6.0)));
}

/** Ranking paths around a block by J agrees with ranking them by the exact C (J linearised around the north route,
    a first informative path such as a planner's). The order is not the order by length. */
TEST(InformationObjective, RanksLikeTheExactReward)
{
    const Scenario s(twoRoutes());
    const auto candidates = twoRouteCandidates();
    const InformationObjective obj(s.si(), s.reward, s.path(candidates[1]));
    std::vector<double> c, j, l;
    for (const auto &p : candidates)
    {
        ASSERT_EQ(s.invalidSamples(s.path(p)), 0u);
        const PathEvaluation e = s.reward->evaluate(p);
        c.push_back(e.reward);
        j.push_back(obj.pathCost(p));
        l.push_back(e.length);
        std::printf("[ ranking ] I %7.1f  I^ %7.1f  l %6.2f  C %8.2f  J %6.3f\n", e.information, obj.information(p),
                    e.length, e.reward, j.back());
    }
    EXPECT_EQ(kendallTau(c, j), 1.0);
    EXPECT_LT(kendallTau(c, l), 0.5);
    // J's additive information estimate is close to the union for the informative paths that do not turn back.
    for (const std::size_t i : {1, 2, 4, 5})
    {
        const double exact = s.reward->evaluate(candidates[i]).information;
        EXPECT_NEAR(obj.information(candidates[i]), exact, 0.2 * exact) << i;
    }
}

TEST(InformationObjective, PlannersUseIt)
{
    PathRewardOptions o = corridorRewardOptions();
    o.latticeCells = 4;  // planners explore the whole map: fewer lattice cells to cache
    const Scenario s(twoRoutes(), o);
    const auto &space = s.si()->getStateSpace();
    auto obj = std::make_shared<InformationObjective>(s.si(), s.reward, s.path(twoRouteCandidates()[1]));

    // RRT*: the threshold keeps it improving until the termination condition; the solution is valid. It runs until
    // it has a solution and 0.3 s have passed (a minute at most, for loaded machines and sanitizer builds).
    auto rrt = std::make_shared<og::RRTstar>(s.si());
    s.ss->setPlanner(rrt);
    s.ss->setOptimizationObjective(obj);
    s.ss->setStartAndGoalStates(srm::planners::toState(space, Position(1.0, 2.75)),
                                srm::planners::toState(space, Position(11.0, 2.75)));
    const auto start = std::chrono::steady_clock::now();
    const ob::PlannerTerminationCondition solvedAndWarm(
        [&]
        {
            const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            return (std::isfinite(rrt->bestCost().value()) && t > 0.3) || t > 60.0;
        });
    ASSERT_TRUE(s.ss->solve(solvedAndWarm));
    EXPECT_TRUE(s.ss->haveExactSolutionPath());
    EXPECT_FALSE(s.ss->getProblemDefinition()->hasOptimizedSolution());
    EXPECT_EQ(s.invalidSamples(s.ss->getSolutionPath()), 0u);
    const double cost = s.ss->getSolutionPath().cost(obj).value();
    EXPECT_GT(cost, 0.0);
    EXPECT_LE(cost, s.ss->getSolutionPath().length() * (1 + 1e-9));

    // SRM's graph search takes the motion costs as edge weights (they must be >= 0); of the two equally long
    // routes it takes the informative one. It is given a road map with both routes (a 0.5 m lattice, symmetric about
    // the line y = 2.75 through start and goal, 8-connected, edges unchecked: lazy validation removes those through
    // the block), because a grown road map may hold only one of them when the first path is found.
    srm::RoadMap lattice;
    std::map<std::pair<int, int>, std::size_t> at;
    for (int i = 1; i <= 23; ++i)
        for (int j = -5; j <= 5; ++j)
        {
            const Position x(0.5 * i, 2.75 + 0.5 * j);
            const auto cell = s.map.geometry().worldToCell(x);
            if (cell && s.map.distance(*cell) > kRadius + 0.1)
                at[{i, j}] = lattice.addVertex(x);
        }
    for (const auto &[ij, v] : at)
        for (const auto &[di, dj] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}, std::pair{1, -1}})
            if (const auto w = at.find({ij.first + di, ij.second + dj}); w != at.end())
                lattice.addEdge(v, w->second);
    auto srmPlanner = std::make_shared<srm::planners::SRM>(s.si());
    srmPlanner->setRoadMap(lattice);
    s.ss->clear();
    s.ss->setPlanner(srmPlanner);
    ASSERT_TRUE(s.ss->solve(60.0));
    EXPECT_TRUE(s.ss->haveExactSolutionPath());
    const og::PathGeometric &p = s.ss->getSolutionPath();
    EXPECT_EQ(s.invalidSamples(p), 0u);
    double north = 0.0;
    for (const Position &x : srm::planners::pathPositions(p))
        north = std::max(north, x.y());
    EXPECT_GT(north, 3.5);
}
