/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM against OMPL's planner contract, after OMPL's PlannerTest: unsupported spaces, clear() /
// clearQuery() / solve() in any order, tiny time limits and termination without a solution.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

#include "SRMTestFixtures.h"

namespace
{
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
