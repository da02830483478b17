/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM against OMPL's planner contract, after OMPL's PlannerTest: new queries (new problem definitions,
// goals and starts replaced or added in the same one), PlannerData, unsupported spaces, clear() / clearQuery() /
// solve() in any order, termination, the given road map and clear(), optimal paths on the road map for several
// objectives (checked against a brute force over all simple paths), approximate solutions, parameters and specs.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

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
    void quiet(bool errorsExpected = false)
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

    Plane makePlane(std::vector<Box> boxes, std::vector<Disc> discs = {})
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
    Plane wallWithGap()
    {
        return makePlane({Box{0.48, 0.0, 0.52, 0.6}});
    }

    /** \brief A wall x in [0.48, 0.52] across the whole square: west and east are not connected. */
    Plane splitSquare()
    {
        return makePlane({Box{0.48, 0.0, 0.52, 1.0}});
    }

    /** \brief A closed box of walls [0.6, 0.9]^2, 40 mm thick, around the goal position (0.75, 0.75). */
    Plane enclosedGoal()
    {
        return makePlane(
            {Box{0.6, 0.6, 0.9, 0.64}, Box{0.6, 0.86, 0.9, 0.9}, Box{0.6, 0.6, 0.64, 0.9}, Box{0.86, 0.6, 0.9, 0.9}});
    }
    const Position enclosedGoalPosition(0.75, 0.75);

    /** \brief An n x n lattice at lo + step * (i, j) over the free positions of \a plane, 4-connected (and 8-connected
        with \a diagonals), every edge with \a validity (edges through walls too: lazy validation removes them). */
    RoadMap lattice(const Plane &plane, int n, double lo, double step, bool diagonals, EdgeValidity validity)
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
    RoadMap squareLattice(const Plane &plane)
    {
        return lattice(plane, 10, 0.05, 0.1, true, EdgeValidity::Unchecked);
    }

    Position randomFree(const Plane &plane, ompl::RNG &rng)
    {
        for (;;)
        {
            const Position p(rng.uniformReal(0.03, 0.97), rng.uniformReal(0.03, 0.97));
            if (plane.isFree(p))
                return p;
        }
    }

    ob::ProblemDefinitionPtr makeQuery(const Plane &plane, const Position &start, const Position &goal)
    {
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->setStartAndGoalStates(plane.at(start), plane.at(goal), 1e-6);
        return pdef;
    }

    /** \brief Planner::solve(double), hidden by SRM's override of solve(ptc). */
    ob::PlannerStatus run(SRM &planner, double seconds)
    {
        return planner.solve(ob::timedPlannerTerminationCondition(seconds));
    }

    ob::PlannerStatus run(SRM &planner, const ob::PlannerTerminationCondition &ptc)
    {
        return planner.solve(ptc);
    }

    const ob::State *lastState(const og::PathGeometric &path)
    {
        return path.getState(static_cast<unsigned int>(path.getStateCount() - 1));
    }

    /** \brief solve() with the problem definition's old solutions removed (they would hide the new answer). */
    ob::PlannerStatus solveFor(SRM &planner, const ob::ProblemDefinitionPtr &pdef, double seconds)
    {
        pdef->clearSolutionPaths();
        return run(planner, seconds);
    }

    ob::PlannerStatus solveFor(SRM &planner, const ob::ProblemDefinitionPtr &pdef,
                               const ob::PlannerTerminationCondition &ptc)
    {
        pdef->clearSolutionPaths();
        return run(planner, ptc);
    }

    Position positionOf(const ob::State *state)
    {
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        return Position(s->values[0], s->values[1]);
    }

    std::string str(const Position &p)
    {
        return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
    }

    bool isStartOf(const ob::ProblemDefinition &pdef, const ob::State *state)
    {
        for (unsigned int i = 0; i < pdef.getStartStateCount(); ++i)
            if (pdef.getSpaceInformation()->equalStates(pdef.getStartState(i), state))
                return true;
        return false;
    }

    /** \brief An exact answer to \a pdef's current query: a valid path from one of its start states into its goal. */
    void expectAnswers(const ob::ProblemDefinitionPtr &pdef, ob::PlannerStatus status, const std::string &what)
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

    std::vector<Position> positionsOf(const ob::ProblemDefinitionPtr &pdef)
    {
        std::vector<Position> out;
        if (const ob::PathPtr p = pdef->getSolutionPath())
            for (const ob::State *s : p->as<og::PathGeometric>()->getStates())
                out.push_back(positionOf(s));
        return out;
    }

    /** \brief Both directions of every edge with a positive weight, as many vertices as the planner has, the start
        (one of \a pdef's start states) and the goal vertices tagged. */
    void expectConsistentPlannerData(const SRM &planner, const ob::PlannerData &data,
                                     const ob::ProblemDefinitionPtr &pdef, const std::string &what)
    {
        EXPECT_EQ(data.numVertices(), planner.getVertexCount()) << what;
        EXPECT_EQ(data.numEdges(), 2 * planner.getEdgeCount()) << what;
        for (unsigned int i = 0; i < data.numVertices(); ++i)
        {
            std::vector<unsigned int> out;
            data.getEdges(i, out);
            for (const unsigned int j : out)
            {
                EXPECT_TRUE(data.edgeExists(j, i)) << what << ": edge " << i << "-" << j << " has no reverse";
                ob::Cost w;
                EXPECT_TRUE(data.getEdgeWeight(i, j, &w)) << what;
                EXPECT_GT(w.value(), 0.0) << what << ": edge " << i << "-" << j;
            }
        }
        ASSERT_GE(data.numStartVertices(), 1u) << what;
        ASSERT_GE(data.numGoalVertices(), 1u) << what;
        bool startTagged = false;
        for (unsigned int k = 0; k < data.numStartVertices(); ++k)
            startTagged = startTagged || isStartOf(*pdef, data.getStartVertex(k).getState());
        EXPECT_TRUE(startTagged) << what;
        for (unsigned int k = 0; k < data.numGoalVertices(); ++k)
            EXPECT_TRUE(pdef->getGoal()->isSatisfied(data.getGoalVertex(k).getState())) << what;
    }

    /** \brief Vertices of \a data reachable from \a from over its edges. */
    std::vector<unsigned int> reachable(const ob::PlannerData &data, unsigned int from)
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

    /** \brief Index in \a data of the start vertex that is \a pdef's first start state. */
    unsigned int startIndex(const ob::PlannerData &data, const ob::ProblemDefinitionPtr &pdef)
    {
        for (unsigned int k = 0; k < data.numStartVertices(); ++k)
            if (pdef->getSpaceInformation()->equalStates(data.getStartVertex(k).getState(), pdef->getStartState(0)))
                return data.getStartIndex(k);
        return ob::PlannerData::INVALID_INDEX;
    }

    /** \brief An approximate solution ending at the vertex nearest the goal (Goal::isSatisfied() distance) among all
        vertices connected to the start (brute force: breadth-first search over the planner's PlannerData). */
    void expectNearestReachableVertex(const SRM &planner, const ob::ProblemDefinitionPtr &pdef,
                                      ob::PlannerStatus status, const std::string &what)
    {
        EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION) << what << ": " << status.asString();
        EXPECT_TRUE(pdef->hasApproximateSolution()) << what;
        const ob::PathPtr solution = pdef->getSolutionPath();
        ASSERT_TRUE(solution) << what;
        const auto &path = *solution->as<og::PathGeometric>();
        ASSERT_GE(path.getStateCount(), 1u) << what;
        EXPECT_TRUE(isStartOf(*pdef, path.getState(0))) << what;
        EXPECT_TRUE(path.check()) << what;
        const ob::Goal &goal = *pdef->getGoal();
        double pathDistance = 0.0;
        EXPECT_FALSE(goal.isSatisfied(lastState(path), &pathDistance)) << what;

        ob::PlannerData data(pdef->getSpaceInformation());
        planner.getPlannerData(data);
        const unsigned int s = startIndex(data, pdef);
        ASSERT_NE(s, ob::PlannerData::INVALID_INDEX) << what;
        double best = std::numeric_limits<double>::infinity();
        Position bestAt(0.0, 0.0);
        const std::vector<unsigned int> component = reachable(data, s);
        for (const unsigned int v : component)
        {
            double d = std::numeric_limits<double>::infinity();
            goal.isSatisfied(data.getVertex(v).getState(), &d);
            if (d < best)
            {
                best = d;
                bestAt = positionOf(data.getVertex(v).getState());
            }
        }
        EXPECT_GT(component.size(), 2u) << what;
        EXPECT_NEAR(pathDistance, best, 1e-9)
            << what << ": the path ends at " << str(positionOf(lastState(path))) << ", the nearest connected vertex is "
            << str(bestAt) << " of " << component.size();
        EXPECT_NEAR(pdef->getSolutionDifference(), pathDistance, 1e-9) << what;
    }

    /** \brief c is not worse than best (up to rounding). */
    bool notWorse(const ob::OptimizationObjective &obj, const ob::Cost &c, const ob::Cost &best)
    {
        return !obj.isCostBetterThan(best, c) ||
               std::abs(best.value() - c.value()) <= 1e-9 * std::max(1.0, std::abs(best.value()));
    }

    /** \brief The cost of a sequence of states by the objective's own API. */
    ob::Cost pathCost(const ob::OptimizationObjective &obj, const og::PathGeometric &path)
    {
        ob::Cost c = obj.identityCost();
        for (unsigned int i = 1; i < path.getStateCount(); ++i)
            c = obj.combineCosts(c, obj.motionCost(path.getState(i - 1), path.getState(i)));
        return c;
    }

    struct BruteForce
    {
        ob::Cost best;
        std::size_t paths{0};
    };

    /** \brief The best cost over ALL simple paths from \a s to \a t in the graph of \a data, with motion costs between
        the vertex states (in the direction of travel) combined from identityCost(). */
    BruteForce bestSimplePath(const ob::PlannerData &data, unsigned int s, unsigned int t,
                              const ob::OptimizationObjective &obj)
    {
        const unsigned int n = data.numVertices();
        std::vector<std::vector<std::pair<unsigned int, ob::Cost>>> adjacency(n);
        for (unsigned int i = 0; i < n; ++i)
        {
            std::vector<unsigned int> out;
            data.getEdges(i, out);
            for (const unsigned int j : out)
                adjacency[i].emplace_back(j,
                                          obj.motionCost(data.getVertex(i).getState(), data.getVertex(j).getState()));
        }
        BruteForce result{obj.infiniteCost(), 0};
        std::vector<std::uint8_t> onPath(n, 0);
        std::function<void(unsigned int, ob::Cost)> visit = [&](unsigned int v, ob::Cost c)
        {
            if (v == t)
            {
                ++result.paths;
                if (result.paths == 1 || obj.isCostBetterThan(c, result.best))
                    result.best = c;
                return;
            }
            onPath[v] = 1;
            for (const auto &[w, cost] : adjacency[v])
                if (onPath[w] == 0)
                    visit(w, obj.combineCosts(c, cost));
            onPath[v] = 0;
        };
        visit(s, obj.identityCost());
        return result;
    }

    /** \brief On \a roadMap (given, all edges valid), the path from \a start to \a goal is a best one of the
        planner's graph for \a obj, by A* and by Dijkstra (setHeuristic(false)), which agree. */
    void expectOptimalOnRoadMap(const ob::SpaceInformationPtr &si, const RoadMap &roadMap, const Position &start,
                                const Position &goal, const ob::OptimizationObjectivePtr &obj, const std::string &name)
    {
        ob::Cost aStar;
        for (const bool heuristic : {true, false})
        {
            const std::string what = name + (heuristic ? " (A*)" : " (Dijkstra)");
            auto planner = std::make_shared<SRM>(si);
            planner->setRoadMap(roadMap);
            planner->setHeuristic(heuristic);
            auto pdef = std::make_shared<ob::ProblemDefinition>(si);
            pdef->setStartAndGoalStates(srm::planners::toState(si->getStateSpace(), start),
                                        srm::planners::toState(si->getStateSpace(), goal), 1e-6);
            pdef->setOptimizationObjective(obj);
            planner->setProblemDefinition(pdef);
            const ob::PlannerStatus status = run(*planner, 60.0);
            ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << what;
            const auto &path = *pdef->getSolutionPath()->as<og::PathGeometric>();
            const ob::Cost plannerCost = pathCost(*obj, path);

            ob::PlannerData data(si);
            planner->getPlannerData(data);
            ASSERT_EQ(data.numStartVertices(), 1u) << what;
            ASSERT_EQ(data.numGoalVertices(), 1u) << what;
            const BruteForce brute = bestSimplePath(data, data.getStartIndex(0), data.getGoalIndex(0), *obj);
            std::printf("[ %s ] %zu simple paths, best %.9g; planner %.9g over %zu states\n", what.c_str(), brute.paths,
                        brute.best.value(), plannerCost.value(), path.getStateCount());
            EXPECT_GT(brute.paths, 10u) << what;
            EXPECT_TRUE(notWorse(*obj, plannerCost, brute.best))
                << what << ": planner " << plannerCost.value() << ", best " << brute.best.value();
            // The planner's path is one of the graph's paths: nothing better than the brute force's best.
            EXPECT_TRUE(notWorse(*obj, brute.best, plannerCost)) << what;
            if (heuristic)
                aStar = plannerCost;
            else
                EXPECT_NEAR(plannerCost.value(), aStar.value(), 1e-9 * std::max(1.0, std::abs(aStar.value()))) << what;
        }
    }

    std::size_t liveEdges(const RoadMap &map)
    {
        std::size_t n = 0;
        for (const auto &[u, v] : map.edges())
            n += map.edge(u, v)->validity != EdgeValidity::Invalid ? 1 : 0;
        return n;
    }

    /** \brief The planner is back at \a given: no changes, the same vertices, edges and edge validities. */
    void expectAtGivenRoadMap(const SRM &planner, const RoadMap &given, const ob::SpaceInformationPtr &si,
                              const std::string &what)
    {
        EXPECT_EQ(planner.getChangeCount(), 0u) << what;
        EXPECT_EQ(planner.getRepairCount(), 0u) << what;
        EXPECT_EQ(planner.getVertexCount(), given.vertexCount()) << what;
        EXPECT_EQ(planner.getEdgeCount(), liveEdges(given)) << what;
        const RoadMap after = planner.getRoadMap();
        EXPECT_EQ(after.vertexCount(), given.vertexCount()) << what;
        EXPECT_EQ(after.edgeCount(), given.edgeCount()) << what;
        EXPECT_EQ(after.edges(), given.edges()) << what;
        for (std::size_t v = 0; v < std::min(after.vertexCount(), given.vertexCount()); ++v)
            EXPECT_EQ(after.vertex(v).position, given.vertex(v).position) << what;
        for (const auto &[u, v] : given.edges())
        {
            const srm::RoadMapEdge *e = after.edge(u, v);
            ASSERT_NE(e, nullptr) << what;
            EXPECT_EQ(e->validity, given.edge(u, v)->validity) << what << ": edge " << u << "-" << v;
        }
        ob::PlannerData data(si);
        planner.getPlannerData(data);
        EXPECT_EQ(data.numVertices(), given.vertexCount()) << what;
        EXPECT_EQ(data.numEdges(), 2 * liveEdges(given)) << what;
    }

    /** \brief Obstacles of the objective tests: two discs, away from every lattice edge of smallLattice(). */
    Plane discPlane()
    {
        return makePlane({}, {Disc{Position(0.5, 0.5), 0.05}, Disc{Position(0.25, 0.75), 0.04}});
    }

    /** \brief 16 vertices: a 4 x 4 lattice on [0.125, 0.875]^2 (spacing 0.25), jittered by up to 1 cm so that paths
        rarely tie, 4-connected plus diagonals in four cells (not through the discs of discPlane()), all edges
        Valid. */
    RoadMap smallLattice(double lo = 0.125, double step = 0.25, const Position &origin = Position(0.0, 0.0))
    {
        RoadMap map;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
            {
                const int k = 4 * j + i;
                const Position jitter(0.01 * std::sin(1.7 * k + 0.3), 0.01 * std::cos(2.3 * k + 0.1));
                map.addVertex(origin + Position(lo + step * i, lo + step * j) + jitter * (step / 0.25));
            }
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
            {
                if (i < 3)
                    map.addEdge(4 * j + i, 4 * j + i + 1, EdgeValidity::Valid);
                if (j < 3)
                    map.addEdge(4 * j + i, 4 * (j + 1) + i, EdgeValidity::Valid);
            }
        for (const auto &[u, v] : {std::pair{0, 5}, std::pair{3, 6}, std::pair{6, 11}, std::pair{9, 14}})
            map.addEdge(u, v, EdgeValidity::Valid);
        return map;
    }

    /** \brief 1 + 5 exp(-|x - c|^2 / 0.02): a hill of cost around c; the heuristic (the distance) is admissible
        since the state cost is at least 1. */
    class HillObjective : public ob::StateCostIntegralObjective
    {
    public:
        HillObjective(const ob::SpaceInformationPtr &si, const Position &centre)
          : ob::StateCostIntegralObjective(si, true), centre_(centre)
        {
        }

        ob::Cost stateCost(const ob::State *s) const override
        {
            return ob::Cost(1.0 + 5.0 * std::exp(-(positionOf(s) - centre_).squaredNorm() / 0.02));
        }

        ob::Cost motionCostHeuristic(const ob::State *s1, const ob::State *s2) const override
        {
            return ob::Cost(si_->distance(s1, s2));
        }

    private:
        Position centre_;
    };

    /** \brief Every state valid (for the unsupported spaces). */
    ob::SpaceInformationPtr anythingGoes(const ob::StateSpacePtr &space)
    {
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker([](const ob::State *) { return true; });
        si->setup();
        return si;
    }

    /** \brief A termination condition that is already true. */
    ob::PlannerTerminationCondition expired()
    {
        return ob::PlannerTerminationCondition([] { return true; });
    }
}  // namespace

// ---- 1. new queries ----------------------------------------------------------------------------------------------

TEST(SRM, EveryNewProblemDefinitionIsANewQuery)
{
    quiet();
    const Plane plane = wallWithGap();
    for (const bool given : {true, false})
    {
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        ompl::RNG rng(given ? 11 : 12);
        for (int q = 0; q < 12; ++q)
        {
            const Position a = randomFree(plane, rng), b = randomFree(plane, rng);
            auto pdef = makeQuery(plane, a, b);
            planner->setProblemDefinition(pdef);
            expectAnswers(pdef, run(*planner, 10.0),
                          std::string(given ? "given" : "standalone") + " query " + std::to_string(q) + " " + str(a) +
                              " -> " + str(b));
        }
    }
}

TEST(SRM, GoalAndStartReplacedInTheSameProblemDefinitionAreANewQuery)
{
    quiet();
    const Plane plane = wallWithGap();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        ompl::RNG rng(given ? 21 : 22);
        auto pdef = makeQuery(plane, randomFree(plane, rng), randomFree(plane, rng));
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " first query");
        for (int q = 0; q < 10; ++q)
        {
            const Position goal = randomFree(plane, rng);
            pdef->setGoalState(plane.at(goal), 1e-6);
            const std::string what = mode + " goal " + std::to_string(q) + " " + str(goal);
            expectAnswers(pdef, solveFor(*planner, pdef, 10.0), what);
            const std::vector<Position> p = positionsOf(pdef);
            ASSERT_FALSE(p.empty()) << what;
            EXPECT_LT((p.back() - goal).norm(), 1e-6) << what << ": ends at " << str(p.back());
        }
        for (int q = 0; q < 10; ++q)
        {
            const Position start = randomFree(plane, rng);
            pdef->clearStartStates();
            pdef->addStartState(plane.at(start));
            const std::string what = mode + " start " + std::to_string(q) + " " + str(start);
            expectAnswers(pdef, solveFor(*planner, pdef, 10.0), what);
            const std::vector<Position> p = positionsOf(pdef);
            ASSERT_FALSE(p.empty()) << what;
            EXPECT_LT((p.front() - start).norm(), 1e-12) << what << ": starts at " << str(p.front());
        }
    }
}

/** pdef->setGoalState() frees the old GoalState before it allocates the new one, so with glibc's allocator the new goal
    has the old one's address (in builds without AddressSanitizer, which quarantines freed memory, always). This test
    makes that deterministic: the first goal is destroyed and the second constructed in the same storage. A new goal
    object is a new query, whatever its address. */
TEST(SRM, AGoalAtTheAddressOfTheReplacedOneIsANewQuery)
{
    quiet();
    const Plane plane = wallWithGap();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        alignas(ob::GoalState) unsigned char storage[sizeof(ob::GoalState)];
        auto goalAt = [&](const Position &p)
        {
            auto *g = new (storage) ob::GoalState(plane.si);
            g->setState(plane.at(p));
            g->setThreshold(1e-6);
            return ob::GoalPtr(g, [](ob::Goal *x) { x->~Goal(); });
        };
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->addStartState(plane.at(Position(0.2, 0.2)));
        pdef->setGoal(goalAt(Position(0.8, 0.2)));
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " first goal");
        const ob::Goal *first = pdef->getGoal().get();
        pdef->clearGoal();  // its only owner: the first goal is destroyed
        pdef->setGoal(goalAt(Position(0.2, 0.85)));
        ASSERT_EQ(pdef->getGoal().get(), first);
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " second goal, same address");
        const std::vector<Position> p = positionsOf(pdef);
        ASSERT_FALSE(p.empty());
        EXPECT_LT((p.back() - Position(0.2, 0.85)).norm(), 1e-6) << mode << ": ends at " << str(p.back());
        pdef->clearGoal();  // before the storage goes
        planner->clear();
    }
}

// ---- 2. start and goal states added between solves ---------------------------------------------------------------

TEST(SRM, AStartStateAddedBetweenSolvesIsUsed)
{
    quiet();
    const Plane plane = splitSquare();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        auto pdef = makeQuery(plane, Position(0.2, 0.5), Position(0.8, 0.5));
        planner->setProblemDefinition(pdef);
        // West of the wall: the goal cannot be reached.
        const ob::PlannerStatus first = solveFor(*planner, pdef, 0.3);
        EXPECT_NE(first, ob::PlannerStatus::EXACT_SOLUTION) << mode;
        // A second start state, east of the wall: the only one connected to the goal.
        const Position east(0.7, 0.3);
        pdef->addStartState(plane.at(east));
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " second start");
        const std::vector<Position> p = positionsOf(pdef);
        ASSERT_FALSE(p.empty());
        EXPECT_LT((p.front() - east).norm(), 1e-12) << mode << ": starts at " << str(p.front());
    }
}

TEST(SRM, EveryStateOfAGoalStatesIsAGoal)
{
    quiet();
    const Plane plane = enclosedGoal();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->addStartState(plane.at(Position(0.2, 0.2)));
        auto goals = std::make_shared<ob::GoalStates>(plane.si);
        goals->addState(plane.at(enclosedGoalPosition));  // enclosed: unreachable
        goals->addState(plane.at(Position(0.3, 0.8)));
        goals->setThreshold(1e-6);
        pdef->setGoal(goals);
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode);
        const std::vector<Position> p = positionsOf(pdef);
        ASSERT_FALSE(p.empty());
        EXPECT_LT((p.back() - Position(0.3, 0.8)).norm(), 1e-6) << mode << ": ends at " << str(p.back());
    }
}

TEST(SRM, AGoalStateAddedBetweenSolvesIsUsed)
{
    quiet();
    const Plane plane = enclosedGoal();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->addStartState(plane.at(Position(0.2, 0.2)));
        auto goals = std::make_shared<ob::GoalStates>(plane.si);
        goals->addState(plane.at(enclosedGoalPosition));  // enclosed: unreachable
        goals->setThreshold(1e-6);
        pdef->setGoal(goals);
        planner->setProblemDefinition(pdef);
        EXPECT_NE(solveFor(*planner, pdef, 0.3), ob::PlannerStatus::EXACT_SOLUTION) << mode;
        goals->addState(plane.at(Position(0.3, 0.8)));  // reachable
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " second goal state");
        const std::vector<Position> p = positionsOf(pdef);
        ASSERT_FALSE(p.empty());
        EXPECT_LT((p.back() - Position(0.3, 0.8)).norm(), 1e-6) << mode << ": ends at " << str(p.back());
    }
}

// ---- 3. PlannerData ----------------------------------------------------------------------------------------------

TEST(SRM, PlannerDataIsConsistentAndItsStatesStayReadable)
{
    quiet();
    const Plane plane = wallWithGap();
    for (const bool given : {true, false})
    {
        const std::string mode = given ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        if (given)
            planner->setRoadMap(squareLattice(plane));
        auto pdef = makeQuery(plane, Position(0.23, 0.31), Position(0.77, 0.12));
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, run(*planner, 10.0), mode);

        ob::PlannerData first(plane.si);
        planner->getPlannerData(first);
        expectConsistentPlannerData(*planner, first, pdef, mode + " first");
        std::vector<Position> recorded;
        for (unsigned int i = 0; i < first.numVertices(); ++i)
            recorded.push_back(positionOf(first.getVertex(i).getState()));

        ob::PlannerData second(plane.si);
        planner->getPlannerData(second);
        expectConsistentPlannerData(*planner, second, pdef, mode + " second");
        EXPECT_EQ(second.numVertices(), first.numVertices());

        // Another query grows the road map; the first PlannerData's states are still the planner's (until clear()).
        auto other = makeQuery(plane, Position(0.91, 0.83), Position(0.12, 0.64));
        planner->setProblemDefinition(other);
        expectAnswers(other, run(*planner, 10.0), mode + " other query");
        ob::PlannerData third(plane.si);
        planner->getPlannerData(third);
        expectConsistentPlannerData(*planner, third, other, mode + " third");
        EXPECT_GT(third.numVertices(), first.numVertices());

        for (unsigned int i = 0; i < first.numVertices(); ++i)
        {
            EXPECT_EQ(positionOf(first.getVertex(i).getState()), recorded[i]) << mode << " vertex " << i;
            EXPECT_EQ(positionOf(second.getVertex(i).getState()), recorded[i]) << mode << " vertex " << i;
        }
    }
}

TEST(SRM, PlannerDataBeforeAnySolveAndAfterClear)
{
    quiet();
    const Plane plane = wallWithGap();
    const RoadMap given = squareLattice(plane);
    auto planner = std::make_shared<SRM>(plane.si);
    {
        ob::PlannerData data(plane.si);
        EXPECT_NO_THROW(planner->getPlannerData(data));
        EXPECT_EQ(data.numVertices(), 0u);
    }
    planner->setRoadMap(given);
    auto pdef = makeQuery(plane, Position(0.23, 0.31), Position(0.77, 0.12));
    planner->setProblemDefinition(pdef);
    planner->setup();
    {
        ob::PlannerData data(plane.si);
        planner->getPlannerData(data);
        EXPECT_EQ(data.numVertices(), given.vertexCount());
        EXPECT_EQ(data.numEdges(), 2 * given.edgeCount());
    }
    expectAnswers(pdef, run(*planner, 10.0), "given");
    planner->clear();
    ob::PlannerData data(plane.si);
    planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), given.vertexCount());
    EXPECT_EQ(data.numEdges(), 2 * given.edgeCount());
    EXPECT_EQ(data.numStartVertices(), 0u);
    EXPECT_EQ(data.numGoalVertices(), 0u);
}

// ---- 4. unsupported spaces ---------------------------------------------------------------------------------------

TEST(SRM, UnsupportedStateSpacesAreRefusedWithoutCrashing)
{
    quiet(true);
    auto line = std::make_shared<ob::RealVectorStateSpace>(1);
    line->setBounds(0.0, 1.0);
    const std::vector<ob::StateSpacePtr> spaces{std::make_shared<ob::SO2StateSpace>(), line};
    for (const auto &space : spaces)
    {
        const std::string name = space->getName();
        const ob::SpaceInformationPtr si = anythingGoes(space);
        auto planner = std::make_shared<SRM>(si);
        EXPECT_NO_THROW(planner->setup()) << name;
        EXPECT_FALSE(planner->isSetup()) << name;
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        ob::ScopedState<> a(space), b(space);
        a[0] = 0.1;
        b[0] = 0.7;
        pdef->setStartAndGoalStates(a, b);
        planner->setProblemDefinition(pdef);
        for (int k = 0; k < 2; ++k)
        {
            ob::PlannerStatus status;
            EXPECT_NO_THROW(status = run(*planner, 0.5)) << name;
            EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION) << name;
            EXPECT_NE(status, ob::PlannerStatus::APPROXIMATE_SOLUTION) << name;
            EXPECT_FALSE(pdef->hasSolution()) << name;
            EXPECT_FALSE(planner->isSetup()) << name;
        }
        // A given road map does not help either.
        RoadMap map;
        map.addVertex(Position(0.1, 0.0));
        map.addVertex(Position(0.7, 0.0));
        map.addEdge(0, 1);
        EXPECT_NO_THROW(planner->setRoadMap(map)) << name;
        ob::PlannerStatus status;
        EXPECT_NO_THROW(status = run(*planner, 0.5)) << name;
        EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION) << name;
        EXPECT_NE(status, ob::PlannerStatus::APPROXIMATE_SOLUTION) << name;
        EXPECT_NO_THROW(planner->clearQuery()) << name;
        EXPECT_NO_THROW(planner->clear()) << name;
        ob::PlannerData data(si);
        EXPECT_NO_THROW(planner->getPlannerData(data)) << name;
        EXPECT_EQ(data.numVertices(), 0u) << name;
        EXPECT_NO_THROW(planner->getRoadMap()) << name;
    }
}

// ---- 5. clear(), clearQuery() and solve() in any order; tiny time limits -----------------------------------------

TEST(SRM, ClearClearQueryAndSolveInAnyOrder)
{
    quiet();
    const Plane plane = wallWithGap();
    const RoadMap given = squareLattice(plane);
    for (const bool withRoadMap : {true, false})
    {
        const std::string mode = withRoadMap ? "given" : "standalone";
        auto planner = std::make_shared<SRM>(plane.si);
        planner->clear();  // before any setup
        planner->clearQuery();
        if (withRoadMap)
            planner->setRoadMap(given);
        planner->clear();
        auto pdef = makeQuery(plane, Position(0.15, 0.2), Position(0.85, 0.25));
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve");
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve again, no clear");
        planner->clear();
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve after clear");
        planner->clear();
        planner->clear();
        planner->clear();
        EXPECT_EQ(planner->getVertexCount(), withRoadMap ? given.vertexCount() : 0u) << mode;
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve after triple clear");
        planner->clearQuery();
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve after clearQuery");
        planner->clearQuery();
        planner->clearQuery();
        planner->clear();
        planner->clearQuery();
        expectAnswers(pdef, solveFor(*planner, pdef, 10.0), mode + " solve after clearQuery, clear, clearQuery");
        // Switching modes in between.
        if (withRoadMap)
        {
            planner->clearGivenRoadMap();
            EXPECT_FALSE(planner->hasGivenRoadMap());
            expectAnswers(pdef, solveFor(*planner, pdef, 10.0), "standalone after clearGivenRoadMap");
            planner->setRoadMap(given);
            EXPECT_EQ(planner->getVertexCount(), given.vertexCount());
            expectAnswers(pdef, solveFor(*planner, pdef, 10.0), "given again");
        }
        auto other = makeQuery(plane, Position(0.9, 0.9), Position(0.1, 0.1));
        planner->setProblemDefinition(other);
        planner->clear();
        expectAnswers(other, solveFor(*planner, other, 10.0), mode + " new problem, then clear, then solve");
    }
}

TEST(SRM, TinyAndExpiredTimeLimitsReturnCleanly)
{
    quiet();
    const Plane plane = wallWithGap();
    const RoadMap given = squareLattice(plane);
    for (const bool withRoadMap : {true, false})
        for (int kind = 0; kind < 3; ++kind)
        {
            const std::string what =
                std::string(withRoadMap ? "given" : "standalone") + (kind == 0   ? ", 0 s"
                                                                     : kind == 1 ? ", 1e-6 s"
                                                                                 : ", expired condition");
            auto planner = std::make_shared<SRM>(plane.si);
            if (withRoadMap)
                planner->setRoadMap(given);
            auto pdef = makeQuery(plane, Position(0.15, 0.2), Position(0.85, 0.25));
            planner->setProblemDefinition(pdef);
            for (int repeat = 0; repeat < 3; ++repeat)
            {
                ob::PlannerStatus status;
                pdef->clearSolutionPaths();
                EXPECT_NO_THROW(status = kind == 0   ? run(*planner, 0.0)
                                         : kind == 1 ? run(*planner, 1e-6)
                                                     : run(*planner, expired()))
                    << what;
                EXPECT_TRUE(status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION ||
                            status == ob::PlannerStatus::EXACT_SOLUTION)
                    << what << ": " << status.asString();
                if (const ob::PathPtr p = pdef->getSolutionPath())
                {
                    EXPECT_TRUE(isStartOf(*pdef, p->as<og::PathGeometric>()->getState(0))) << what;
                }
            }
            EXPECT_NO_THROW(planner->clear()) << what;
        }
}

/** A solve() stopped early leaves the query to the next solve(): with time, that one finds the path. */
TEST(SRM, ASolveAfterAnInterruptedOneFindsThePath)
{
    quiet();
    const Plane plane = wallWithGap();
    const RoadMap given = squareLattice(plane);
    for (const bool withRoadMap : {true, false})
        for (int kind = 0; kind < 2; ++kind)
        {
            const std::string what =
                std::string(withRoadMap ? "given" : "standalone") + (kind == 0 ? ", after 1e-6 s" : ", after expired");
            auto planner = std::make_shared<SRM>(plane.si);
            if (withRoadMap)
                planner->setRoadMap(given);
            auto pdef = makeQuery(plane, Position(0.15, 0.2), Position(0.85, 0.25));
            planner->setProblemDefinition(pdef);
            if (kind == 0)
                solveFor(*planner, pdef, 1e-6);
            else
                solveFor(*planner, pdef, expired());
            expectAnswers(pdef, solveFor(*planner, pdef, 10.0), what);
        }
}

// ---- 6. termination without a solution ---------------------------------------------------------------------------

TEST(SRM, StopsInTimeWhenTheGoalIsEnclosed)
{
    quiet();
    const Plane plane = enclosedGoal();
    for (const int mode : {0, 1, 2})  // standalone, given, given and grown
    {
        const std::string what = mode == 0 ? "standalone" : mode == 1 ? "given" : "given, grown";
        auto planner = std::make_shared<SRM>(plane.si);
        if (mode > 0)
            planner->setRoadMap(squareLattice(plane));
        planner->setGrowGivenRoadMap(mode == 2);
        auto pdef = makeQuery(plane, Position(0.2, 0.2), enclosedGoalPosition);
        planner->setProblemDefinition(pdef);
        const auto t0 = std::chrono::steady_clock::now();
        const ob::PlannerStatus status = run(*planner, 0.2);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("[ %s ] %s after %.3f s, %zu vertices\n", what.c_str(), status.asString().c_str(), elapsed,
                    planner->getVertexCount());
        EXPECT_LT(elapsed, 5.0) << what;
        EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION) << what;
        EXPECT_FALSE(pdef->hasExactSolution()) << what;
    }
}

// ---- 7. the given road map and clear() ---------------------------------------------------------------------------

TEST(SRM, ClearReturnsExactlyToTheGivenRoadMap)
{
    quiet();
    const Plane plane = wallWithGap();
    for (const double reconnect : {0.0, 0.25})
    {
        const std::string what = "reconnect radius " + std::to_string(reconnect);
        // Unchecked edges, among them those through the wall; the western edges are Valid; one Invalid edge.
        RoadMap given = squareLattice(plane);
        for (const auto &[u, v] : given.edges())
            if (given.vertex(u).position.x() < 0.3 && given.vertex(v).position.x() < 0.3)
                given.edge(u, v)->validity = EdgeValidity::Valid;
        const std::size_t west = *given.nearest(Position(0.45, 0.45)), east = *given.nearest(Position(0.55, 0.45));
        given.edge(west, east)->validity = EdgeValidity::Invalid;

        auto planner = std::make_shared<SRM>(plane.si);
        planner->setReconnectRadius(reconnect);
        planner->setRoadMap(given);
        EXPECT_TRUE(planner->hasGivenRoadMap());

        // Straight through the wall: the first paths found cross it, lazy validation deletes those edges.
        const Position a(0.15, 0.3), b(0.85, 0.3);
        auto pdef = makeQuery(plane, a, b);
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, run(*planner, 10.0), what + " first run");
        const std::vector<Position> firstPath = positionsOf(pdef);
        const std::size_t firstRepairs = planner->getRepairCount();
        EXPECT_GT(firstRepairs, 0u) << what;
        EXPECT_GT(planner->getChangeCount(), 0u) << what;

        ompl::RNG rng(71);
        for (int q = 0; q < 4; ++q)
        {
            auto other = makeQuery(plane, randomFree(plane, rng), randomFree(plane, rng));
            planner->setProblemDefinition(other);
            expectAnswers(other, run(*planner, 10.0), what + " query " + std::to_string(q));
        }
        EXPECT_GT(planner->getRoadMap().vertexCount(), given.vertexCount()) << what;

        planner->clear();
        expectAtGivenRoadMap(*planner, given, plane.si, what + " after clear");

        // Benchmark-style: the same query after clear() gives the same path, with the same repairs.
        for (int repeat = 0; repeat < 2; ++repeat)
        {
            auto again = makeQuery(plane, a, b);
            planner->setProblemDefinition(again);
            expectAnswers(again, run(*planner, 10.0), what + " repeated run");
            EXPECT_EQ(positionsOf(again), firstPath) << what << " run " << repeat;
            EXPECT_EQ(planner->getRepairCount(), firstRepairs) << what << " run " << repeat;
            planner->clear();
            expectAtGivenRoadMap(*planner, given, plane.si, what + " after the repeated run");
        }
    }
}

TEST(SRM, ClearUndoesTheGrowthOfAGivenRoadMap)
{
    quiet();
    const Plane plane = wallWithGap();
    // The western part of the lattice only: goals in the east are reached by growing the road map.
    const RoadMap full = squareLattice(plane);
    RoadMap given;
    std::map<std::size_t, std::size_t> id;
    for (std::size_t v = 0; v < full.vertexCount(); ++v)
        if (full.vertex(v).position.x() < 0.45)
            id[v] = given.addVertex(full.vertex(v).position);
    for (const auto &[u, v] : full.edges())
        if (id.count(u) != 0 && id.count(v) != 0)
            given.addEdge(id[u], id[v], EdgeValidity::Unchecked);
    auto planner = std::make_shared<SRM>(plane.si);
    planner->setRoadMap(given);
    planner->setGrowGivenRoadMap(true);
    for (int round = 0; round < 2; ++round)
    {
        const std::string what = "round " + std::to_string(round);
        for (const Position &goal : {Position(0.85, 0.2), Position(0.9, 0.05), Position(0.7, 0.4)})
        {
            auto pdef = makeQuery(plane, Position(0.1, 0.15), goal);
            planner->setProblemDefinition(pdef);
            expectAnswers(pdef, run(*planner, 10.0), what + " to " + str(goal));
        }
        EXPECT_GT(planner->getVirtualScanCount(), 0u) << what;
        EXPECT_GT(planner->getVertexCount(), given.vertexCount() + 6) << what;
        planner->clear();
        expectAtGivenRoadMap(*planner, given, plane.si, what + " after clear");
        EXPECT_EQ(planner->getVirtualScanCount(), 0u) << what;
    }
}

// ---- 8. any objective: best paths of the road map, against a brute force -----------------------------------------

TEST(SRM, EndsThatSeeEachOtherAreJoinedByTheStraightMotion)
{
    quiet();
    const Plane plane = wallWithGap();
    auto planner = std::make_shared<SRM>(plane.si);
    planner->setRoadMap(squareLattice(plane));
    // Both west of the wall, off the lattice: the straight motion is free and shorter than any lattice path.
    const Position a(0.12, 0.13), b(0.37, 0.81);
    auto pdef = makeQuery(plane, a, b);
    planner->setProblemDefinition(pdef);
    expectAnswers(pdef, run(*planner, 10.0), "west to west");
    const std::vector<Position> path = positionsOf(pdef);
    ASSERT_EQ(path.size(), 2u);
    EXPECT_EQ(path.front(), a);
    EXPECT_EQ(path.back(), b);
    // Through the wall: no straight motion, the path goes round by the gap.
    const Position c(0.85, 0.2);
    auto across = makeQuery(plane, a, c);
    planner->setProblemDefinition(across);
    expectAnswers(across, run(*planner, 10.0), "west to east");
    double top = 0.0;
    for (const Position &p : positionsOf(across))
        top = std::max(top, p.y());
    EXPECT_GT(top, 0.6);
}

TEST(SRM, ALazyDeletionIsRepairedLocallyWhenItOnlyMakesADetour)
{
    quiet();
    // A ring of vertices round a wall, and one chord through the wall that is not checked yet: deleting the chord
    // leaves a long detour round the ring. The reconnection joins the vertices near the chord's ends by the shortest
    // free motion between the two sides, here from below the wall.
    const Plane plane = makePlane({Box{0.48, 0.3, 0.52, 0.7}});
    RoadMap given;
    const std::size_t w = given.addVertex(Position(0.3, 0.5)), e = given.addVertex(Position(0.7, 0.5));
    const std::size_t ws = given.addVertex(Position(0.3, 0.25)), es = given.addVertex(Position(0.7, 0.25));
    const std::size_t nw = given.addVertex(Position(0.3, 0.95)), ne = given.addVertex(Position(0.7, 0.95));
    given.addEdge(w, e);  // through the wall
    given.addEdge(w, ws, EdgeValidity::Valid);
    given.addEdge(e, es, EdgeValidity::Valid);
    given.addEdge(w, nw, EdgeValidity::Valid);
    given.addEdge(e, ne, EdgeValidity::Valid);
    given.addEdge(nw, ne, EdgeValidity::Valid);  // the detour, round the top
    for (const double radius : {0.0, 0.3})
    {
        auto planner = std::make_shared<SRM>(plane.si);
        planner->setReconnectRadius(radius);
        planner->setQueryConnections(1);
        planner->setRoadMap(given);
        auto pdef = makeQuery(plane, Position(0.3, 0.5), Position(0.7, 0.5));
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, run(*planner, 10.0), "radius " + std::to_string(radius));
        EXPECT_EQ(planner->getRepairCount(), 1u);
        double top = 0.0;
        for (const Position &p : positionsOf(pdef))
            top = std::max(top, p.y());
        if (radius == 0.0)
            EXPECT_GT(top, 0.9) << "without reconnection, round the top";
        else
            EXPECT_LT(top, 0.51) << "with it, below the wall by the new edge ws-es";
    }
}

TEST(SRM, PathLengthIsOptimalOnTheRoadMap)
{
    quiet();
    const Plane plane = discPlane();
    const RoadMap map = smallLattice();
    expectOptimalOnRoadMap(plane.si, map, map.vertex(0).position, map.vertex(15).position,
                           std::make_shared<ob::PathLengthOptimizationObjective>(plane.si), "path length");
    expectOptimalOnRoadMap(plane.si, map, map.vertex(12).position, map.vertex(3).position,
                           std::make_shared<ob::PathLengthOptimizationObjective>(plane.si),
                           "path length, other corners");
}

TEST(SRM, PathLengthSubclassTakesTheGenericSearchWithTheSameResult)
{
    // The exact PathLengthOptimizationObjective is searched with inline additions; a subclass (which could override
    // how costs combine) goes through the objective's virtual API. Both must find the same best path.
    struct DerivedLength : ob::PathLengthOptimizationObjective
    {
        using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
    };
    quiet();
    const Plane plane = discPlane();
    const RoadMap map = smallLattice();
    expectOptimalOnRoadMap(plane.si, map, map.vertex(0).position, map.vertex(15).position,
                           std::make_shared<DerivedLength>(plane.si), "path length subclass");
    double costs[2] = {0.0, 0.0};
    int i = 0;
    for (const ob::OptimizationObjectivePtr &obj :
         {ob::OptimizationObjectivePtr(std::make_shared<ob::PathLengthOptimizationObjective>(plane.si)),
          ob::OptimizationObjectivePtr(std::make_shared<DerivedLength>(plane.si))})
    {
        auto planner = std::make_shared<SRM>(plane.si);
        planner->setRoadMap(map);
        auto pdef = std::make_shared<ob::ProblemDefinition>(plane.si);
        pdef->setStartAndGoalStates(srm::planners::toState(plane.si->getStateSpace(), map.vertex(12).position),
                                    srm::planners::toState(plane.si->getStateSpace(), map.vertex(3).position), 1e-6);
        pdef->setOptimizationObjective(obj);
        planner->setProblemDefinition(pdef);
        ASSERT_EQ(run(*planner, 60.0), ob::PlannerStatus::EXACT_SOLUTION);
        costs[i++] = pathCost(*obj, *pdef->getSolutionPath()->as<og::PathGeometric>()).value();
    }
    EXPECT_DOUBLE_EQ(costs[0], costs[1]);
}

TEST(SRM, MaxMinClearanceIsOptimalOnTheRoadMap)
{
    quiet();
    const Plane plane = discPlane();
    const RoadMap map = smallLattice();
    expectOptimalOnRoadMap(plane.si, map, map.vertex(0).position, map.vertex(15).position,
                           std::make_shared<ob::MaximizeMinClearanceObjective>(plane.si), "max-min clearance");
    expectOptimalOnRoadMap(plane.si, map, map.vertex(4).position, map.vertex(11).position,
                           std::make_shared<ob::MaximizeMinClearanceObjective>(plane.si), "max-min clearance, sides");
}

TEST(SRM, StateCostIntegralIsOptimalOnTheRoadMap)
{
    quiet();
    const Plane plane = discPlane();
    const RoadMap map = smallLattice();
    expectOptimalOnRoadMap(plane.si, map, map.vertex(0).position, map.vertex(15).position,
                           std::make_shared<HillObjective>(plane.si, Position(0.62, 0.38)), "state cost integral");
    expectOptimalOnRoadMap(plane.si, map, map.vertex(12).position, map.vertex(3).position,
                           std::make_shared<HillObjective>(plane.si, Position(0.4, 0.45)),
                           "state cost integral, other corners");
}

TEST(SRM, InformationObjectiveIsOptimalOnTheRoadMap)
{
    quiet();
    // 3 m x 2 m at 0.05 m: a known free area (y < 1.2 m, free cells at the lower clamping bound) below unexplored
    // space, the border a known wall. Moving near the unexplored space reveals more: paths lean north.
    srm::GridGeometry g;
    g.resolution = 0.05;
    g.width = 60;
    g.height = 40;
    srm::OccupancyGrid grid(g);
    const double freeL = srm::logOdds(grid.sensorModel().clampingMin);
    const double wallL = srm::logOdds(grid.sensorModel().clampingMax);
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
        {
            const Position c = g.cellCenter(srm::Index(x, y));
            if (x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1)
                grid.setLogOdds(srm::Index(x, y), wallL);
            else if (c.y() < 1.2)
                grid.setLogOdds(srm::Index(x, y), freeL);
        }
    const srm::planners::GridMap map = srm::planners::GridMap::fromOccupancyGrid(grid);
    const og::SimpleSetupPtr ss = srm::planners::makeGridSetup(map, 0.1);
    const ob::SpaceInformationPtr si = ss->getSpaceInformation();
    srm::optimization::PathRewardOptions o;
    o.rays.maxRange = 2.0;
    o.rays.beams = 180;
    auto reward = std::make_shared<srm::optimization::PathReward>(grid, o);

    // The 4 x 4 lattice on [0.3, 1.05] x [0.15, 0.9] (spacing 0.25).
    const RoadMap lattice = smallLattice(0.0, 0.25, Position(0.3, 0.15));
    const Position start = lattice.vertex(0).position, goal = lattice.vertex(3).position;
    og::PathGeometric reference(si);
    reference.append(srm::planners::toState(si->getStateSpace(), start).get());
    reference.append(srm::planners::toState(si->getStateSpace(), goal).get());
    auto obj = std::make_shared<srm::optimization::InformationObjective>(si, reward, reference);
    for (std::size_t v = 0; v < lattice.vertexCount(); ++v)
        ASSERT_TRUE(si->isValid(srm::planners::toState(si->getStateSpace(), lattice.vertex(v).position).get())) << v;
    expectOptimalOnRoadMap(si, lattice, start, goal, obj, "information objective");
    expectOptimalOnRoadMap(si, lattice, lattice.vertex(12).position, lattice.vertex(3).position, obj,
                           "information objective, diagonal");
}

// ---- 9. approximate solutions ------------------------------------------------------------------------------------

TEST(SRM, ApproximateSolutionEndsAtTheNearestConnectedVertexOnAGivenRoadMap)
{
    quiet();
    const Plane plane = enclosedGoal();
    auto planner = std::make_shared<SRM>(plane.si);
    planner->setRoadMap(squareLattice(plane));  // vertices inside the box too, its walls crossed by unchecked edges
    for (const Position &start : {Position(0.2, 0.2), Position(0.1, 0.9), Position(0.95, 0.05)})
    {
        auto pdef = makeQuery(plane, start, enclosedGoalPosition);
        planner->setProblemDefinition(pdef);
        expectNearestReachableVertex(*planner, pdef, run(*planner, 10.0), "given, from " + str(start));
    }
}

TEST(SRM, ApproximateSolutionEndsAtTheNearestConnectedVertexStandalone)
{
    quiet();
    const Plane plane = enclosedGoal();
    auto planner = std::make_shared<SRM>(plane.si);
    auto pdef = makeQuery(plane, Position(0.2, 0.2), enclosedGoalPosition);
    planner->setProblemDefinition(pdef);
    expectNearestReachableVertex(*planner, pdef, run(*planner, 0.3), "standalone");
}

// ---- 10. parameters ----------------------------------------------------------------------------------------------

TEST(SRM, ParametersHaveGettersAndRejectBadValues)
{
    quiet(true);
    const Plane plane = wallWithGap();
    auto planner = std::make_shared<SRM>(plane.si);
    const std::map<std::string, std::string> values{{"range", "0.5"},
                                                    {"rays_per_scan", "24"},
                                                    {"min_vertex_distance", "0.05"},
                                                    {"max_connection_attempts", "7"},
                                                    {"query_connections", "3"},
                                                    {"bridge_radius", "0.4"},
                                                    {"reconnect_radius", "0.3"},
                                                    {"grow_given_roadmap", "1"},
                                                    {"heuristic", "0"}};
    const auto &params = planner->params().getParams();
    EXPECT_GE(params.size(), values.size());
    for (const auto &[name, param] : params)
    {
        EXPECT_FALSE(param->getValue().empty()) << name << " has no getter";
        EXPECT_TRUE(param->setValue(param->getValue())) << name;  // its own value is accepted
    }
    for (const auto &[name, value] : values)
    {
        ASSERT_TRUE(planner->params().hasParam(name)) << name;
        EXPECT_TRUE(planner->params().setParam(name, value)) << name;
        std::string got;
        EXPECT_TRUE(planner->params().getParam(name, got)) << name;
        EXPECT_DOUBLE_EQ(std::stod(got), std::stod(value)) << name << ": got " << got;
    }
    EXPECT_DOUBLE_EQ(planner->getRange(), 0.5);
    EXPECT_EQ(planner->getRaysPerScan(), 24u);
    EXPECT_DOUBLE_EQ(planner->getMinVertexDistance(), 0.05);
    EXPECT_EQ(planner->getMaxConnectionAttempts(), 7u);
    EXPECT_EQ(planner->getQueryConnections(), 3u);
    EXPECT_DOUBLE_EQ(planner->getBridgeRadius(), 0.4);
    EXPECT_DOUBLE_EQ(planner->getReconnectRadius(), 0.3);
    EXPECT_TRUE(planner->getGrowGivenRoadMap());
    EXPECT_FALSE(planner->getHeuristic());

    // Bad values: thrown or refused, and the value stays.
    auto rejected = [&](const std::string &name, const std::string &value)
    {
        std::string before, after;
        planner->params().getParam(name, before);
        bool accepted = false;
        try
        {
            accepted = planner->params().setParam(name, value);
        }
        catch (const std::exception &)
        {
            accepted = false;
        }
        planner->params().getParam(name, after);
        return !accepted && before == after;
    };
    for (const std::string name : {"range", "min_vertex_distance", "bridge_radius", "reconnect_radius"})
        for (const std::string value : {"-1", "-0.5", "nan", "inf", "abc"})
            EXPECT_TRUE(rejected(name, value)) << name << " = " << value;
    for (const std::string name : {"rays_per_scan", "max_connection_attempts", "query_connections"})
        for (const std::string value : {"0", "abc"})
            EXPECT_TRUE(rejected(name, value)) << name << " = " << value;
    EXPECT_THROW(planner->setRange(-1.0), ompl::Exception);
    EXPECT_THROW(planner->setRange(std::numeric_limits<double>::infinity()), ompl::Exception);
    EXPECT_THROW(planner->setMinVertexDistance(-0.1), ompl::Exception);
    EXPECT_THROW(planner->setBridgeRadius(-0.1), ompl::Exception);
    EXPECT_THROW(planner->setReconnectRadius(std::nan("")), ompl::Exception);
    EXPECT_THROW(planner->setRaysPerScan(0), ompl::Exception);
    EXPECT_THROW(planner->setMaxConnectionAttempts(0), ompl::Exception);
    EXPECT_THROW(planner->setQueryConnections(0), ompl::Exception);
    EXPECT_DOUBLE_EQ(planner->getRange(), 0.5);

    // The planner still works with the values set.
    planner->setGrowGivenRoadMap(false);
    planner->setHeuristic(true);
    auto pdef = makeQuery(plane, Position(0.15, 0.2), Position(0.85, 0.25));
    planner->setProblemDefinition(pdef);
    quiet();
    expectAnswers(pdef, run(*planner, 10.0), "with parameters");
}

// ---- 11. specs ---------------------------------------------------------------------------------------------------

TEST(SRM, Specs)
{
    const Plane plane = wallWithGap();
    const SRM planner(plane.si);
    const ob::PlannerSpecs &specs = planner.getSpecs();
    EXPECT_TRUE(specs.approximateSolutions);
    EXPECT_EQ(specs.recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);
    EXPECT_FALSE(specs.optimizingPaths);
    EXPECT_FALSE(specs.multithreaded);
    EXPECT_EQ(planner.getName(), "SRM");
}

// ---- an embedded test map ----------------------------------------------------------------------------------------

TEST(SRM, NewQueriesOnAnEmbeddedMap)
{
    quiet();
    const srm::evaluation::RenderedMap rendered = srm::evaluation::renderEmbeddedMap("map1", 0.1);
    const og::SimpleSetupPtr ss =
        srm::planners::makeGridSetup(srm::planners::GridMap::fromMapFile(rendered.map, 2.0), 0.2);
    const ob::SpaceInformationPtr si = ss->getSpaceInformation();
    const auto &geometry = rendered.map.geometry;
    auto planner = std::make_shared<SRM>(si);
    ompl::RNG rng(5);
    auto randomValid = [&]
    {
        for (;;)
        {
            const Position q(rng.uniformReal(geometry.origin.x(), geometry.maxCorner().x()),
                             rng.uniformReal(geometry.origin.y(), geometry.maxCorner().y()));
            if (si->isValid(srm::planners::toState(si->getStateSpace(), q).get()))
                return q;
        }
    };
    for (int q = 0; q < 3; ++q)
    {
        const Position a = randomValid(), b = randomValid();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        pdef->setStartAndGoalStates(srm::planners::toState(si->getStateSpace(), a),
                                    srm::planners::toState(si->getStateSpace(), b), 1e-6);
        planner->setProblemDefinition(pdef);
        expectAnswers(pdef, run(*planner, 20.0), "map1 query " + std::to_string(q) + " " + str(a) + " -> " + str(b));
    }
}
