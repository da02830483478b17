/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM: the straight motion between ends that see each other, local repair of lazy deletions, optimal
// paths on the road map for several objectives (checked against a brute force over all simple paths) and approximate
// solutions.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

#include "SRMTestFixtures.h"

namespace
{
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
}  // namespace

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
