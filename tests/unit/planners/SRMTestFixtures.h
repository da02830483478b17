/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Shared fixtures of the SRM planner tests (test_SRM*.cpp): planning problems on the unit square with walls and discs,
// lattice road maps, queries and the checks of an exact answer. Every test executable seeds OMPL's RNG once (4217),
// before its first RNG.

#ifndef SRM_TESTS_SRM_TEST_FIXTURES_H
#define SRM_TESTS_SRM_TEST_FIXTURES_H

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <ompl/base/Goal.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/optimization/InformationObjective.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using srm::EdgeValidity;
using srm::Position;
using srm::RoadMap;
using srm::planners::SRM;

namespace
{
    struct SeededQuietOmpl
    {
        SeededQuietOmpl()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
            ompl::RNG::setSeed(4217);  // before the first RNG: the planners' own RNGs are reproducible
        }
    } seededQuietOmpl;

    /** \brief OMPL's messages: errors only, or none for tests that provoke errors. */
    inline void quiet(bool errorsExpected = false)
    {
        ompl::msg::setLogLevel(errorsExpected ? ompl::msg::LOG_NONE : ompl::msg::LOG_ERROR);
    }

    /** \brief An axis-aligned rectangular obstacle [x0, x1] x [y0, y1]. */
    struct Box
    {
        double x0, y0, x1, y1;

        double distance(const Position &p) const
        {
            const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
            const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
            return std::hypot(dx, dy);
        }
    };

    /** \brief A disc obstacle. */
    struct Disc
    {
        Position centre;
        double radius;

        double distance(const Position &p) const
        {
            return std::max(0.0, (p - centre).norm() - radius);
        }
    };

    /** \brief Validity and exact clearance (distance to the nearest obstacle) in the unit square. */
    class PlaneChecker : public ob::StateValidityChecker
    {
    public:
        PlaneChecker(const ob::SpaceInformationPtr &si, std::vector<Box> boxes, std::vector<Disc> discs)
          : ob::StateValidityChecker(si), boxes_(std::move(boxes)), discs_(std::move(discs))
        {
            specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
        }

        bool isValid(const ob::State *state) const override
        {
            return si_->satisfiesBounds(state) && clearance(state) > 0.0;
        }

        double clearance(const ob::State *state) const override
        {
            const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
            const Position p(s->values[0], s->values[1]);
            double c = 1.0;  // nothing farther matters in the unit square
            for (const Box &b : boxes_)
                c = std::min(c, b.distance(p));
            for (const Disc &d : discs_)
                c = std::min(c, d.distance(p));
            return c;
        }

    private:
        std::vector<Box> boxes_;
        std::vector<Disc> discs_;
    };

    /** \brief A planning problem in RealVectorStateSpace(2) on the unit square. */
    struct Plane
    {
        ob::SpaceInformationPtr si;

        ob::ScopedState<> at(const Position &p) const
        {
            ob::ScopedState<> s(si->getStateSpace());
            s[0] = p.x();
            s[1] = p.y();
            return s;
        }

        bool isFree(const Position &p) const
        {
            return si->isValid(at(p).get());
        }
    };

    inline Plane makePlane(std::vector<Box> boxes, std::vector<Disc> discs = {})
    {
        auto space = std::make_shared<ob::RealVectorStateSpace>(2);
        space->setBounds(0.0, 1.0);
        Plane plane{std::make_shared<ob::SpaceInformation>(space)};
        plane.si->setStateValidityChecker(std::make_shared<PlaneChecker>(plane.si, std::move(boxes), std::move(discs)));
        plane.si->setStateValidityCheckingResolution(0.005);  // 7 mm steps; walls are 40 mm thick
        plane.si->setup();
        return plane;
    }

    /** \brief A wall x in [0.48, 0.52] from the bottom to y = 0.6; the way from west to east is the gap above it. */
    inline Plane wallWithGap()
    {
        return makePlane({Box{0.48, 0.0, 0.52, 0.6}});
    }

    /** \brief A closed box of walls [0.6, 0.9]^2, 40 mm thick, around the goal position (0.75, 0.75). */
    inline Plane enclosedGoal()
    {
        return makePlane(
            {Box{0.6, 0.6, 0.9, 0.64}, Box{0.6, 0.86, 0.9, 0.9}, Box{0.6, 0.6, 0.64, 0.9}, Box{0.86, 0.6, 0.9, 0.9}});
    }

    const Position enclosedGoalPosition(0.75, 0.75);

    /** \brief An n x n lattice at lo + step * (i, j) over the free positions of \a plane, 4-connected (and 8-connected
        with \a diagonals), every edge with \a validity (edges through walls too: lazy validation removes them). */
    inline RoadMap lattice(const Plane &plane, int n, double lo, double step, bool diagonals, EdgeValidity validity)
    {
        RoadMap map;
        std::map<std::pair<int, int>, std::size_t> id;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                const Position p(lo + step * i, lo + step * j);
                if (plane.isFree(p))
                    id[{i, j}] = map.addVertex(p);
            }
        std::vector<std::pair<int, int>> offsets{{1, 0}, {0, 1}};
        if (diagonals)
            offsets.insert(offsets.end(), {{1, 1}, {1, -1}});
        for (const auto &[ij, v] : id)
            for (const auto &[di, dj] : offsets)
                if (const auto w = id.find({ij.first + di, ij.second + dj}); w != id.end())
                    map.addEdge(v, w->second, validity);
        return map;
    }

    /** \brief A 10 x 10 lattice over the square (spacing 0.1), 8-connected, edges unchecked. */
    inline RoadMap squareLattice(const Plane &plane)
    {
        return lattice(plane, 10, 0.05, 0.1, true, EdgeValidity::Unchecked);
    }

    inline Position randomFree(const Plane &plane, ompl::RNG &rng)
    {
        for (;;)
        {
            const Position p(rng.uniformReal(0.03, 0.97), rng.uniformReal(0.03, 0.97));
            if (plane.isFree(p))
                return p;
        }
    }

    inline ob::ProblemDefinitionPtr makeQuery(const Plane &plane, const Position &start, const Position &goal)
    {
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->setStartAndGoalStates(plane.at(start), plane.at(goal), 1e-6);
        return pdef;
    }

    /** \brief Planner::solve(double), hidden by SRM's override of solve(ptc). */
    inline ob::PlannerStatus run(SRM &planner, double seconds)
    {
        return planner.solve(ob::timedPlannerTerminationCondition(seconds));
    }

    inline ob::PlannerStatus run(SRM &planner, const ob::PlannerTerminationCondition &ptc)
    {
        return planner.solve(ptc);
    }

    inline const ob::State *lastState(const og::PathGeometric &path)
    {
        return path.getState(static_cast<unsigned int>(path.getStateCount() - 1));
    }

    /** \brief solve() with the problem definition's old solutions removed (they would hide the new answer). */
    inline ob::PlannerStatus solveFor(SRM &planner, const ob::ProblemDefinitionPtr &pdef, double seconds)
    {
        pdef->clearSolutionPaths();
        return run(planner, seconds);
    }

    inline ob::PlannerStatus solveFor(SRM &planner, const ob::ProblemDefinitionPtr &pdef,
                                      const ob::PlannerTerminationCondition &ptc)
    {
        pdef->clearSolutionPaths();
        return run(planner, ptc);
    }

    inline Position positionOf(const ob::State *state)
    {
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        return Position(s->values[0], s->values[1]);
    }

    inline std::string str(const Position &p)
    {
        return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
    }

    inline bool isStartOf(const ob::ProblemDefinition &pdef, const ob::State *state)
    {
        for (unsigned int i = 0; i < pdef.getStartStateCount(); ++i)
            if (pdef.getSpaceInformation()->equalStates(pdef.getStartState(i), state))
                return true;
        return false;
    }

    /** \brief An exact answer to \a pdef's current query: a valid path from one of its start states into its goal. */
    inline void expectAnswers(const ob::ProblemDefinitionPtr &pdef, ob::PlannerStatus status, const std::string &what)
    {
        EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << what << ": " << status.asString();
        EXPECT_FALSE(pdef->hasApproximateSolution()) << what;
        const ob::PathPtr solution = pdef->getSolutionPath();
        ASSERT_TRUE(solution) << what;
        const auto &path = *solution->as<og::PathGeometric>();
        ASSERT_GE(path.getStateCount(), 2u) << what;
        EXPECT_TRUE(isStartOf(*pdef, path.getState(0))) << what << ": starts at " << str(positionOf(path.getState(0)));
        EXPECT_TRUE(pdef->getGoal()->isSatisfied(lastState(path)))
            << what << ": ends at " << str(positionOf(lastState(path)));
        EXPECT_TRUE(path.check()) << what;
    }

    inline std::vector<Position> positionsOf(const ob::ProblemDefinitionPtr &pdef)
    {
        std::vector<Position> out;
        if (const ob::PathPtr p = pdef->getSolutionPath())
            for (const ob::State *s : p->as<og::PathGeometric>()->getStates())
                out.push_back(positionOf(s));
        return out;
    }

    /** \brief Vertices of \a data reachable from \a from over its edges. */
    inline std::vector<unsigned int> reachable(const ob::PlannerData &data, unsigned int from)
    {
        std::vector<std::uint8_t> seen(data.numVertices(), 0);
        std::vector<unsigned int> order{from};
        seen[from] = 1;
        for (std::size_t k = 0; k < order.size(); ++k)
        {
            std::vector<unsigned int> out;
            data.getEdges(order[k], out);
            for (const unsigned int w : out)
                if (seen[w] == 0)
                {
                    seen[w] = 1;
                    order.push_back(w);
                }
        }
        return order;
    }

    inline std::size_t liveEdges(const RoadMap &map)
    {
        std::size_t n = 0;
        for (const auto &[u, v] : map.edges())
            n += map.edge(u, v)->validity != EdgeValidity::Invalid ? 1 : 0;
        return n;
    }
}  // namespace

#endif  // SRM_TESTS_SRM_TEST_FIXTURES_H
