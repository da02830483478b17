/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM on a borrowed road map (useRoadMap(), commitToRoadMap()): a sequence of queries on a growing road
// map leaves it exactly as the copying path (setRoadMap(G); solve(); G = getRoadMap();) does; the planner sees what
// the road map gained or lost between queries; commits without the query vertices; replaced road maps; clear().
// Small problems only (unit square with walls, road maps of a few hundred vertices): the file runs in the sanitizer
// build.

#include "SRMTestFixtures.h"

namespace
{
    using srm::RoadMapEdge;
    using srm::RoadMapParams;

    /** \brief The same road map, to the bit: vertices (positions, attributes), edges (length, cost, validity) and the
        order of every vertex's neighbours. */
    void expectIdentical(const RoadMap &a, const RoadMap &b, const std::string &what)
    {
        ASSERT_EQ(a.vertexCount(), b.vertexCount()) << what;
        for (std::size_t v = 0; v < a.vertexCount(); ++v)
        {
            const srm::RoadMapVertex &x = a.vertex(v), &y = b.vertex(v);
            EXPECT_EQ(x.position.x(), y.position.x()) << what << ": vertex " << v;
            EXPECT_EQ(x.position.y(), y.position.y()) << what << ": vertex " << v;
            EXPECT_EQ(x.label, y.label) << what << ": vertex " << v;
            EXPECT_EQ(x.roomId, y.roomId) << what << ": vertex " << v;
            EXPECT_EQ(x.open, y.open) << what << ": vertex " << v;
            EXPECT_EQ(a.neighbors(v), b.neighbors(v)) << what << ": neighbours of " << v;
        }
        ASSERT_EQ(a.edges(), b.edges()) << what;
        for (const auto &[u, v] : a.edges())
        {
            const RoadMapEdge *x = a.edge(u, v), *y = b.edge(u, v);
            EXPECT_EQ(x->length, y->length) << what << ": edge " << u << "-" << v;
            EXPECT_EQ(x->cost, y->cost) << what << ": edge " << u << "-" << v;
            EXPECT_EQ(x->validity, y->validity) << what << ": edge " << u << "-" << v;
        }
        EXPECT_EQ(a.componentCount(), b.componentCount()) << what;
    }

    /** \brief The segment checker of \a plane (its motion validator), or, \a lazy, one that only checks the ends (as
        a checker that treats unknown space as free: edges through walls, for lazy validation). */
    srm::SegmentChecker segmentChecker(const Plane &plane, bool lazy)
    {
        return [&plane, lazy](const Position &a, const Position &b)
        {
            if (lazy)
                return plane.isFree(a) && plane.isFree(b);
            return plane.si->checkMotion(plane.at(a).get(), plane.at(b).get());
        };
    }

    /** \brief One exploration step on \a map, the same on every copy for the same \a round: Alg. 1 candidates at free
        random places (bridging and neighbour edges; lazy or exact checks), then, as the exploration's
        settleKnownEdges(), some Unchecked edges settled (Invalid by addEdge(), Valid by setEdgeValidity() or by a
        write through edge()), and an Invalid edge removed now and then. */
    void explorationStep(RoadMap &map, const Plane &plane, int round)
    {
        ompl::RNG rng(static_cast<std::uint_fast32_t>(1000 + round));
        RoadMapParams params;
        params.minVertexDistance = 0.05;
        params.maxEdgeLength = 0.4;
        params.bridgeRadius = 0.3;
        params.neighbourRadius = 0.15;
        params.maxNeighbours = 3;
        const bool lazy = round % 3 != 1;
        const srm::SegmentChecker check = segmentChecker(plane, lazy);
        if (map.vertexCount() == 0)
            map.addVertex(Position(0.1, 0.1));
        for (int i = 0; i < 25; ++i)
            map.addCandidate(randomFree(plane, rng), check, params, nullptr,
                             lazy ? EdgeValidity::Unchecked : EdgeValidity::Valid);
        // Edges through unknown space that turn out to cross the wall (lazy validation deletes them).
        for (int i = 0; lazy && i < 6; ++i)
        {
            const auto u = static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(map.vertexCount()) - 1));
            const Position p = map.vertex(u).position;
            const std::size_t v = *map.nearest(Position(1.0 - p.x(), p.y()));
            if (p.x() < 0.48 && p.y() < 0.6 && map.vertex(v).position.x() > 0.52 && !map.hasEdge(u, v))
                map.addEdge(u, v);
        }
        const srm::SegmentChecker exact = segmentChecker(plane, false);
        for (const auto &[u, v] : map.edges())
        {
            if (std::as_const(map).edge(u, v)->validity != EdgeValidity::Unchecked || (u + v + round) % 7 != 0)
                continue;
            if (!exact(map.vertex(u).position, map.vertex(v).position))
                map.addEdge(u, v, EdgeValidity::Invalid);
            else if ((u + v) % 2 == 0)
                map.setEdgeValidity(u, v, EdgeValidity::Valid);
            else
                map.edge(u, v)->validity = EdgeValidity::Valid;
        }
        if (round % 4 == 3)
            for (const auto &[u, v] : map.edges())
                if (std::as_const(map).edge(u, v)->validity == EdgeValidity::Invalid)
                {
                    map.removeEdge(u, v);
                    break;
                }
    }

    std::vector<Position> solutionPositions(const ob::ProblemDefinitionPtr &pdef)
    {
        return pdef->hasSolution() ? positionsOf(pdef) : std::vector<Position>();
    }

    ob::PlannerStatus solveToTheEnd(SRM &planner)
    {
        return planner.solve(ob::plannerNonTerminatingCondition());
    }

    std::shared_ptr<SRM> makePlanner(const Plane &plane)
    {
        auto planner = std::make_shared<SRM>(plane.si);
        planner->setQueryConnections(5);
        planner->setReconnectRadius(0.25);
        return planner;
    }

    /** \brief A west part and an east part of wallWithGap() with no edge between them; the ids of the vertices
        of the way over the wall that the tests add later are 7 and 8. */
    RoadMap twoParts()
    {
        RoadMap map;
        for (const Position &p : {Position(0.1, 0.1), Position(0.1, 0.3), Position(0.3, 0.3), Position(0.3, 0.1),
                                  Position(0.7, 0.1), Position(0.9, 0.1), Position(0.7, 0.3)})
            map.addVertex(p);
        for (const auto &[u, v] :
             {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 3}, std::pair{3, 0}, std::pair{4, 5}, std::pair{4, 6}})
            map.addEdge(u, v, EdgeValidity::Valid);
        return map;
    }
}  // namespace

TEST(SRMBorrowed, QueriesOnAGrowingRoadMapLeaveItAsTheCopyingPathDoes)
{
    quiet();
    const Plane plane = wallWithGap();
    RoadMap copied, borrowed;  // the exploration's road map G, in the copying and in the borrowing planner's hands
    auto copying = makePlanner(plane), borrowing = makePlanner(plane);
    borrowing->useRoadMap(borrowed);
    EXPECT_TRUE(borrowing->isRoadMapBorrowed());
    EXPECT_TRUE(borrowing->hasGivenRoadMap());
    ompl::RNG rng(5);
    std::size_t repairs = 0, exact = 0, written = 0;
    const int rounds = 24;
    for (int round = 0; round < rounds; ++round)
    {
        const std::string what = "round " + std::to_string(round);
        explorationStep(copied, plane, round);
        explorationStep(borrowed, plane, round);
        expectIdentical(copied, borrowed, what + ", after growth");

        // As in an exploration: the goal at a vertex (a candidate), the start at a vertex (where the last path
        // ended) or anywhere free. Query vertices stay in G, so that later queries see coincident vertices (ties).
        const int last = static_cast<int>(copied.vertexCount()) - 1;
        const Position goal = copied.vertex(static_cast<std::size_t>(rng.uniformInt(0, last))).position;
        const Position start = round % 2 == 0
                                   ? copied.vertex(static_cast<std::size_t>(rng.uniformInt(0, last))).position
                                   : randomFree(plane, rng);

        copying->setRoadMap(copied);
        auto pc = makeQuery(plane, start, goal);
        copying->setProblemDefinition(pc);
        const ob::PlannerStatus sc = solveToTheEnd(*copying);
        copied = copying->getRoadMap();

        borrowing->clear();
        auto pb = makeQuery(plane, start, goal);
        borrowing->setProblemDefinition(pb);
        const ob::PlannerStatus sb = solveToTheEnd(*borrowing);
        EXPECT_EQ(borrowing->getChangeCount(), copying->getChangeCount()) << what;
        EXPECT_EQ(borrowing->getRepairCount(), copying->getRepairCount()) << what;
        EXPECT_EQ(borrowing->getVertexCount(), copying->getVertexCount()) << what;
        EXPECT_EQ(borrowing->getEdgeCount(), copying->getEdgeCount()) << what;
        expectIdentical(borrowing->getRoadMap(), copied, what + ", getRoadMap() before the commit");
        const std::size_t changes = borrowing->commitToRoadMap(true);
        EXPECT_EQ(borrowing->commitToRoadMap(true), 0u) << what << ": committed once";

        EXPECT_EQ(ob::PlannerStatus::StatusType(sb), ob::PlannerStatus::StatusType(sc)) << what;
        EXPECT_EQ(solutionPositions(pb), solutionPositions(pc)) << what;
        expectIdentical(borrowed, copied, what + ", after the query");
        expectIdentical(borrowing->getRoadMap(), borrowed, what + ", getRoadMap() after the commit");
        repairs += copying->getRepairCount();
        exact += sc == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
        written += changes;
    }
    std::printf(
        "[ SRMBorrowed ] %zu vertices, %zu edges; %zu exact answers of %d, %zu lazy repairs, %zu changes "
        "committed\n",
        borrowed.vertexCount(), borrowed.edgeCount(), exact, rounds, repairs, written);
    EXPECT_GT(exact, static_cast<std::size_t>(rounds / 2));
    EXPECT_GT(repairs, 0u) << "no lazy deletion: the test would not exercise them";

    // After the last commit, clear() mirrors G again (the committed query vertices are G's own now).
    borrowing->clear();
    EXPECT_EQ(borrowing->getChangeCount(), 0u);
    EXPECT_EQ(borrowing->getVertexCount(), borrowed.vertexCount());
    EXPECT_EQ(borrowing->getEdgeCount(), liveEdges(borrowed));
    expectIdentical(borrowing->getRoadMap(), borrowed, "after clear()");
}

TEST(SRMBorrowed, SeesWhatTheRoadMapGainsAndLosesBetweenQueries)
{
    quiet();
    const Plane plane = wallWithGap();
    RoadMap map = twoParts();
    auto planner = makePlanner(plane);
    planner->useRoadMap(map);
    planner->setup();  // the mirror is built once the space is known
    const Position a(0.1, 0.1), b(0.9, 0.1);
    auto query = [&](const std::string &what)
    {
        planner->clear();
        EXPECT_EQ(planner->getChangeCount(), 0u) << what;
        EXPECT_EQ(planner->getVertexCount(), map.vertexCount()) << what;
        EXPECT_EQ(planner->getEdgeCount(), liveEdges(map)) << what;
        auto pdef = makeQuery(plane, a, b);
        planner->setProblemDefinition(pdef);
        const ob::PlannerStatus status = solveToTheEnd(*planner);
        return std::make_pair(status, pdef);
    };
    EXPECT_NE(query("two parts").first, ob::PlannerStatus::EXACT_SOLUTION);

    // A way over the wall, vertices 7 and 8 (added and connected as an exploration's growth would).
    const std::size_t w = map.addVertex(Position(0.3, 0.8)), e = map.addVertex(Position(0.7, 0.8));
    ASSERT_EQ(w, 7u);
    ASSERT_EQ(e, 8u);
    map.addEdge(2, w);
    map.addEdge(w, e);
    map.addEdge(e, 6);
    auto [status, pdef] = query("a way over the wall");
    expectAnswers(pdef, status, "a way over the wall");
    const std::vector<Position> path = positionsOf(pdef);
    EXPECT_NE(std::find(path.begin(), path.end(), map.vertex(w).position), path.end());
    EXPECT_NE(std::find(path.begin(), path.end(), map.vertex(e).position), path.end());

    map.setEdgeValidity(w, e, EdgeValidity::Invalid);
    EXPECT_NE(query("its edge over the wall Invalid").first, ob::PlannerStatus::EXACT_SOLUTION);
    map.addEdge(w, e, EdgeValidity::Unchecked);
    std::tie(status, pdef) = query("the edge Unchecked again");
    expectAnswers(pdef, status, "the edge Unchecked again");
    map.edge(w, e)->validity = EdgeValidity::Invalid;  // a write through the pointer
    EXPECT_NE(query("the edge Invalid through edge()").first, ob::PlannerStatus::EXACT_SOLUTION);
    map.removeEdge(w, e);
    EXPECT_NE(query("the edge removed").first, ob::PlannerStatus::EXACT_SOLUTION);
    RoadMapParams params;
    params.minVertexDistance = 0.05;
    const auto m = map.addCandidate(Position(0.5, 0.8), segmentChecker(plane, false), params);
    ASSERT_TRUE(m.has_value());
    map.addEdge(*m, map.neighbors(*m).front() == w ? e : w, EdgeValidity::Valid);
    std::tie(status, pdef) = query("a candidate between them");
    expectAnswers(pdef, status, "a candidate between them");

    // A solve() after the road map changed, without clear(): the query starts over on the new road map.
    map.setEdgeValidity(*m, w, EdgeValidity::Invalid);
    map.setEdgeValidity(*m, e, EdgeValidity::Invalid);
    pdef->clearSolutionPaths();
    EXPECT_NE(solveToTheEnd(*planner), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planner->getVertexCount(), map.vertexCount() + 2) << "the road map and this query's start and goal";
}

TEST(SRMBorrowed, CommitWithoutTheQueryVerticesKeepsWhatWasLearntOfTheRoadMap)
{
    quiet();
    const Plane plane = wallWithGap();
    // Unchecked edges, some through the wall: the queries delete them (and reconnect the lattice around them).
    const RoadMap given = squareLattice(plane);
    RoadMap map = given;
    auto copying = makePlanner(plane), borrowing = makePlanner(plane);
    copying->setRoadMap(given);
    borrowing->useRoadMap(map);
    const Position a(0.15, 0.3), b(0.85, 0.3);
    auto pc = makeQuery(plane, a, b), pb = makeQuery(plane, a, b);
    copying->setProblemDefinition(pc);
    borrowing->setProblemDefinition(pb);
    expectAnswers(pc, solveToTheEnd(*copying), "copying");
    expectAnswers(pb, solveToTheEnd(*borrowing), "borrowing");
    EXPECT_GT(borrowing->getRepairCount(), 0u);
    const RoadMap withQuery = copying->getRoadMap();
    EXPECT_GT(withQuery.vertexCount(), given.vertexCount());

    EXPECT_GT(borrowing->commitToRoadMap(false), 0u);
    EXPECT_EQ(borrowing->commitToRoadMap(false), 0u);
    // G has its own vertices only, and exactly the edges of the copying path's result between them, in its order.
    ASSERT_EQ(map.vertexCount(), given.vertexCount());
    const std::size_t n = given.vertexCount();
    std::vector<std::pair<std::size_t, std::size_t>> expected;
    for (const auto &[u, v] : withQuery.edges())
        if (u < n && v < n)
            expected.emplace_back(u, v);
    EXPECT_EQ(map.edges(), expected);
    std::size_t valid = 0;
    for (const auto &[u, v] : expected)
    {
        EXPECT_EQ(map.edge(u, v)->validity, withQuery.edge(u, v)->validity) << u << "-" << v;
        valid += map.edge(u, v)->validity == EdgeValidity::Valid ? 1 : 0;
    }
    EXPECT_GT(valid, 0u) << "edges of the path were found valid";
    EXPECT_LT(map.edgeCount(), given.edgeCount()) << "edges through the wall were deleted";
    for (std::size_t v = 0; v < n; ++v)
    {
        std::vector<std::size_t> own;
        for (const std::size_t w : withQuery.neighbors(v))
            if (w < n)
                own.push_back(w);
        EXPECT_EQ(map.neighbors(v), own) << "neighbours of " << v;
    }
    expectIdentical(borrowing->getRoadMap(), map, "getRoadMap() after the commit");
    // The next query starts from G as committed.
    borrowing->clear();
    EXPECT_EQ(borrowing->getVertexCount(), n);
    EXPECT_EQ(borrowing->getEdgeCount(), liveEdges(map));
}

TEST(SRMBorrowed, ClearWithoutACommitLeavesTheRoadMapAlone)
{
    quiet();
    const Plane plane = wallWithGap();
    const RoadMap given = squareLattice(plane);
    RoadMap map = given;
    auto planner = makePlanner(plane);
    planner->useRoadMap(map);
    auto pdef = makeQuery(plane, Position(0.15, 0.3), Position(0.85, 0.3));
    planner->setProblemDefinition(pdef);
    expectAnswers(pdef, solveToTheEnd(*planner), "query");
    EXPECT_GT(planner->getChangeCount(), 0u);
    EXPECT_GT(planner->getRoadMap().vertexCount(), map.vertexCount()) << "getRoadMap(): G and the query's changes";
    expectIdentical(map, given, "G during the query");
    planner->clear();
    EXPECT_EQ(planner->getChangeCount(), 0u);
    expectIdentical(planner->getRoadMap(), given, "after clear()");
    expectIdentical(map, given, "G after clear()");
    // useRoadMap() again with the same road map: nothing to rebuild, the same answer.
    planner->useRoadMap(map);
    auto again = makeQuery(plane, Position(0.15, 0.3), Position(0.85, 0.3));
    planner->setProblemDefinition(again);
    expectAnswers(again, solveToTheEnd(*planner), "again");
    EXPECT_EQ(positionsOf(again), positionsOf(pdef));
}

TEST(SRMBorrowed, AReplacedRoadMapIsMirroredAgainAndCannotTakeACommit)
{
    quiet(true);
    const Plane plane = wallWithGap();
    RoadMap map = twoParts();
    auto planner = makePlanner(plane);
    planner->useRoadMap(map);
    auto pdef = makeQuery(plane, Position(0.1, 0.1), Position(0.3, 0.3));
    planner->setProblemDefinition(pdef);
    expectAnswers(pdef, solveToTheEnd(*planner), "on the two parts");
    map = squareLattice(plane);  // replaced as a whole
    EXPECT_THROW(planner->commitToRoadMap(true), ompl::Exception);
    planner->clear();
    EXPECT_EQ(planner->getVertexCount(), map.vertexCount());
    EXPECT_EQ(planner->getEdgeCount(), liveEdges(map));
    auto other = makeQuery(plane, Position(0.15, 0.3), Position(0.85, 0.3));
    planner->setProblemDefinition(other);
    expectAnswers(other, solveToTheEnd(*planner), "on the lattice");
    EXPECT_GT(planner->commitToRoadMap(true), 0u);

    // Back to a copy: the borrowed road map is forgotten, commits are refused.
    planner->setRoadMap(map);
    EXPECT_FALSE(planner->isRoadMapBorrowed());
    EXPECT_TRUE(planner->hasGivenRoadMap());
    EXPECT_THROW(planner->commitToRoadMap(true), ompl::Exception);
    planner->clearGivenRoadMap();
    EXPECT_FALSE(planner->hasGivenRoadMap());
}
