/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM against OMPL's planner contract, after OMPL's PlannerTest: new queries (new problem definitions,
// goals and starts replaced or added in the same one) and PlannerData.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

#include "SRMTestFixtures.h"

namespace
{
    /** \brief A wall x in [0.48, 0.52] across the whole square: west and east are not connected. */
    Plane splitSquare()
    {
        return makePlane({Box{0.48, 0.0, 0.52, 1.0}});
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
