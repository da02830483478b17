/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM on a given road map: clear() returns exactly to it, and undoes the growth of it.
// Small problems only (unit square with walls, lattices of a few dozen vertices): the file runs in the sanitizer build.

#include "SRMTestFixtures.h"

namespace
{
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
}  // namespace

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
