/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: searches (A* against Dijkstra), lazy validation and repairs, shouldStop, reconnection after a lazy
// deletion.

#include "RoadMapTestFixtures.h"

namespace
{
    /** A segment checker that accepts everything and counts its calls. */
    struct CountingChecker
    {
        std::size_t *calls;
        bool operator()(const Position &, const Position &) const
        {
            ++*calls;
            return true;
        }
    };

    /** True when the segments a-b and c-d properly intersect or touch. */
    bool segmentsIntersect(const Position &a, const Position &b, const Position &c, const Position &d)
    {
        auto cross = [](const Position &o, const Position &p, const Position &q)
        { return (p - o).x() * (q - o).y() - (p - o).y() * (q - o).x(); };
        const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
        if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
            return true;
        auto onSegment = [](const Position &p, const Position &q, const Position &r)
        {
            return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
                   std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
        };
        return (d1 == 0 && onSegment(c, d, a)) || (d2 == 0 && onSegment(c, d, b)) || (d3 == 0 && onSegment(a, b, c)) ||
               (d4 == 0 && onSegment(a, b, d));
    }

    /** Checks that \a path is a chain of existing edges from start to goal with the given cost. */
    void expectConsistentPath(const RoadMap &map, const RoadMapPath &path, std::size_t start, std::size_t goal)
    {
        ASSERT_FALSE(path.vertices.empty());
        EXPECT_EQ(path.vertices.front(), start);
        EXPECT_EQ(path.vertices.back(), goal);
        double cost = 0.0;
        for (std::size_t i = 1; i < path.vertices.size(); ++i)
        {
            const auto *e = map.edge(path.vertices[i - 1], path.vertices[i]);
            ASSERT_NE(e, nullptr);
            cost += e->cost;
        }
        EXPECT_NEAR(cost, path.cost, 1e-9);
    }

    /** An 11 x 11 lattice with spacing 1 m and 8-connected edges. */
    RoadMap lattice(int side = 11)
    {
        RoadMap map;
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x)
                map.addVertex(Position(x, y));
        auto id = [side](int x, int y) { return static_cast<std::size_t>(y * side + x); };
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x)
            {
                if (x + 1 < side)
                    map.addEdge(id(x, y), id(x + 1, y));
                if (y + 1 < side)
                    map.addEdge(id(x, y), id(x, y + 1));
                if (x + 1 < side && y + 1 < side)
                    map.addEdge(id(x, y), id(x + 1, y + 1));
                if (x > 0 && y + 1 < side)
                    map.addEdge(id(x, y), id(x - 1, y + 1));
            }
        return map;
    }
}  // namespace

TEST(RoadMap, AStarMatchesDijkstraOnRandomGeometricGraphs)
{
    std::mt19937 gen(11);
    std::size_t queries = 0, reachable = 0;
    for (int graph = 0; graph < 6; ++graph)
    {
        const bool randomCosts = graph % 2 == 1;
        RoadMap map = randomGeometricGraph(gen, 300, 10.0, 0.9, randomCosts);
        std::uniform_int_distribution<std::size_t> pick(0, map.vertexCount() - 1);
        for (int q = 0; q < 60; ++q, ++queries)
        {
            const std::size_t s = pick(gen), t = pick(gen);
            const auto reference = map.dijkstra(s, t);
            const auto astar = map.findPath(s, t, SegmentChecker());
            // Single-source distances agree with the pair query.
            const std::vector<double> all = map.distancesFrom(s);
            ASSERT_EQ(all.size(), map.vertexCount());
            EXPECT_EQ(std::isfinite(all[t]), reference.has_value()) << all[t];
            if (reference)
            {
                EXPECT_NEAR(all[t], reference->cost, 1e-9);
            }
            const auto astarChecked = map.findPath(s, t, [](const Position &, const Position &) { return true; });
            ASSERT_EQ(reference.has_value(), astar.has_value()) << s << " -> " << t;
            ASSERT_EQ(reference.has_value(), astarChecked.has_value());
            if (!reference)
                continue;
            ++reachable;
            EXPECT_NEAR(astar->cost, reference->cost, 1e-9);
            EXPECT_NEAR(astarChecked->cost, reference->cost, 1e-9);
            EXPECT_EQ(astarChecked->repairs, 0u);
            EXPECT_EQ(astarChecked->searches, 1u);
            expectConsistentPath(map, *astar, s, t);
            expectConsistentPath(map, *reference, s, t);
            for (std::size_t i = 1; i < astarChecked->vertices.size(); ++i)
                EXPECT_EQ(map.edge(astarChecked->vertices[i - 1], astarChecked->vertices[i])->validity,
                          EdgeValidity::Valid);
        }
    }
    // Costs below the lengths: the Euclidean heuristic is not admissible, heuristicScale 0 is Dijkstra.
    for (int graph = 0; graph < 2; ++graph)
    {
        RoadMap map = randomGeometricGraph(gen, 300, 10.0, 0.9, true, 0.3);
        std::uniform_int_distribution<std::size_t> pick(0, map.vertexCount() - 1);
        for (int q = 0; q < 60; ++q, ++queries)
        {
            const std::size_t s = pick(gen), t = pick(gen);
            const auto reference = map.dijkstra(s, t);
            const auto search = map.findPath(s, t, SegmentChecker(), {}, 0.0);
            ASSERT_EQ(reference.has_value(), search.has_value());
            if (reference)
            {
                ++reachable;
                EXPECT_NEAR(search->cost, reference->cost, 1e-9);
            }
        }
    }
    EXPECT_GE(queries, 400u);
    EXPECT_GT(reachable, queries / 2);  // the graphs are mostly connected

    RoadMap map = lattice();
    expectThrowContaining<srm::InvalidArgument>([&] { map.findPath(0, 1, SegmentChecker(), {}, -1.0); },
                                                {"heuristicScale", "-1"});
    expectThrowContaining<srm::InvalidArgument>([&] { map.findPath(0, 999, SegmentChecker()); }, {"999"});
    const auto self = map.findPath(5, 5, SegmentChecker());
    ASSERT_TRUE(self);
    EXPECT_EQ(self->vertices, std::vector<std::size_t>{5});
    EXPECT_EQ(self->cost, 0.0);
}

TEST(RoadMap, LazyRepairsRouteAroundAWall)
{
    // A wall at x = 5.5 from below the lattice up to y = 7.5: the straight path from (0, 0) to (10, 0) crosses it.
    const Position wallA(5.5, -1.0), wallB(5.5, 7.5);
    auto crosses = [&](const Position &a, const Position &b) { return segmentsIntersect(a, b, wallA, wallB); };
    std::size_t checks = 0;
    const SegmentChecker check = [&](const Position &a, const Position &b)
    {
        ++checks;
        return !crosses(a, b);
    };

    RoadMap map = lattice();
    const std::size_t edgesBefore = map.edgeCount();
    std::size_t crossing = 0;
    RoadMap truth = map;  // the lattice with every blocked edge removed
    for (const auto &[u, v] : map.edges())
        if (crosses(map.vertex(u).position, map.vertex(v).position))
        {
            ++crossing;
            truth.removeEdge(u, v);
        }
    ASSERT_GT(crossing, 0u);

    const std::size_t start = 0, goal = 10;  // (0, 0) and (10, 0)
    ASSERT_NEAR(map.dijkstra(start, goal)->cost, 10.0, 1e-12);
    const auto path = map.findPath(start, goal, check);
    ASSERT_TRUE(path);
    expectConsistentPath(map, *path, start, goal);
    EXPECT_GT(path->repairs, 0u);
    EXPECT_GE(path->searches, 2u);
    EXPECT_EQ(path->edgeChecks, checks);
    EXPECT_EQ(map.edgeCount(), edgesBefore - path->repairs);
    EXPECT_NEAR(path->cost, truth.dijkstra(start, goal)->cost, 1e-9);

    // Every deleted edge was a blocked one; blocked edges still present were never checked.
    std::size_t missing = 0;
    for (const auto &[u, v] : truth.edges())
        EXPECT_TRUE(map.hasEdge(u, v));
    for (const auto &[u, v] : lattice().edges())
    {
        const bool blocked = crosses(map.vertex(u).position, map.vertex(v).position);
        if (!map.hasEdge(u, v))
        {
            ++missing;
            EXPECT_TRUE(blocked);
        }
        else if (blocked)
        {
            EXPECT_EQ(map.edge(u, v)->validity, EdgeValidity::Unchecked);
        }
    }
    EXPECT_EQ(missing, path->repairs);

    // The returned path is made of Valid edges that pass the checker.
    for (std::size_t i = 1; i < path->vertices.size(); ++i)
    {
        const std::size_t u = path->vertices[i - 1], v = path->vertices[i];
        EXPECT_EQ(map.edge(u, v)->validity, EdgeValidity::Valid);
        EXPECT_FALSE(crosses(map.vertex(u).position, map.vertex(v).position));
    }

    // Asked again: nothing left to check or repair.
    const std::size_t checksBefore = checks;
    const auto again = map.findPath(start, goal, check);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->repairs, 0u);
    EXPECT_EQ(again->searches, 1u);
    EXPECT_EQ(checks, checksBefore);
    EXPECT_NEAR(again->cost, path->cost, 1e-12);

    // After the map changed, checks are redone.
    map.invalidateChecks();
    const auto rechecked = map.findPath(start, goal, check);
    ASSERT_TRUE(rechecked);
    EXPECT_GT(rechecked->edgeChecks, 0u);
}

TEST(RoadMap, NoPathGivesNothing)
{
    // A wall across the whole lattice.
    const Position wallA(5.5, -1.0), wallB(5.5, 11.0);
    const SegmentChecker check = [&](const Position &a, const Position &b)
    { return !segmentsIntersect(a, b, wallA, wallB); };
    RoadMap map = lattice();
    EXPECT_FALSE(map.findPath(0, 10, check));
    EXPECT_FALSE(map.dijkstra(0, 10));  // the blocked edges on the way were deleted
    EXPECT_FALSE(map.findPath(0, 10, check));
    EXPECT_TRUE(map.findPath(0, 5, check));

    // Disconnected vertices.
    RoadMap islands;
    islands.addVertex(Position(0.0, 0.0));
    islands.addVertex(Position(1.0, 0.0));
    islands.addVertex(Position(5.0, 0.0));
    islands.addEdge(0, 1);
    EXPECT_FALSE(islands.findPath(0, 2, check));
    EXPECT_FALSE(islands.dijkstra(0, 2));
    EXPECT_TRUE(islands.findPath(1, 0, check));

    // Invalid edges are never used.
    islands.addEdge(1, 2, EdgeValidity::Invalid);
    EXPECT_FALSE(islands.findPath(0, 2, SegmentChecker()));
    EXPECT_FALSE(islands.dijkstra(0, 2));
}

TEST(RoadMap, ShouldStopIsHonoured)
{
    RoadMap map = lattice();
    std::size_t checks = 0;
    const SegmentChecker check = CountingChecker{&checks};
    EXPECT_FALSE(map.findPath(0, 120, check, [] { return true; }));
    EXPECT_EQ(checks, 0u);
    for (const auto &[u, v] : map.edges())
        EXPECT_EQ(map.edge(u, v)->validity, EdgeValidity::Unchecked);

    // A long chain: the search needs thousands of expansions, so shouldStop is polled inside it.
    RoadMap chain;
    for (int i = 0; i < 5000; ++i)
        chain.addVertex(Position(0.1 * i, 0.0));
    for (std::size_t i = 1; i < chain.vertexCount(); ++i)
        chain.addEdge(i - 1, i);
    int polls = 0;
    EXPECT_FALSE(chain.findPath(
        0, 4999, check, [&] { return ++polls >= 3; }, 0.0));
    EXPECT_EQ(polls, 3);  // once before the search, twice inside it
    EXPECT_EQ(checks, 0u);

    polls = 0;
    const auto full = chain.findPath(
        0, 4999, check, [&] { return ++polls > 1000; }, 0.0);
    ASSERT_TRUE(full);
    EXPECT_EQ(full->vertices.size(), 5000u);
    EXPECT_GT(polls, 1);
}

namespace
{
    // A checker that blocks every segment crossing the vertical line x = 5 between y = 0 and y = 2 (a short wall).
    bool crossesShortWall(const srm::Position &a, const srm::Position &b)
    {
        if ((a.x() - 5.0) * (b.x() - 5.0) >= 0.0)
            return false;
        const double t = (5.0 - a.x()) / (b.x() - a.x());
        const double y = a.y() + t * (b.y() - a.y());
        return y >= 0.0 && y <= 2.0;
    }
}  // namespace

TEST(RoadMap, ReconnectionRejoinsATreeSplitByALazyDeletion)
{
    // A tree: a chain along y = 1 from x = 0 to 10 whose edge 4-6 crosses the wall, plus a chain along y = 3
    // (above the wall's end) hanging from vertex 4 and ending near vertex 6's side.
    srm::RoadMap rm;
    std::vector<std::size_t> low;
    for (int i = 0; i <= 10; i += 2)
        low.push_back(rm.addVertex(srm::Position(i, 1.0)));
    for (std::size_t i = 1; i < low.size(); ++i)
        rm.addEdge(low[i - 1], low[i]);
    const std::size_t up1 = rm.addVertex(srm::Position(4.5, 3.0));
    const std::size_t up2 = rm.addVertex(srm::Position(5.5, 3.0));
    rm.addEdge(low[2], up1);
    rm.addEdge(up1, up2);
    EXPECT_EQ(rm.componentCount(), 1u);
    const srm::SegmentChecker check = [](const srm::Position &a, const srm::Position &b) {
        return !crossesShortWall(a, b);
    };

    // Without reconnection (the paper's rule) the deletion of 4-6 splits the tree for good.
    srm::RoadMap plain = rm;
    EXPECT_FALSE(plain.findPath(low.front(), low.back(), check).has_value());
    EXPECT_EQ(plain.componentCount(), 2u);

    // With reconnection, the parts are joined by the shortest free segment near the deleted edge's ends.
    rm.setReconnection(2.5);
    const auto path = rm.findPath(low.front(), low.back(), check);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->repairs, 1u);
    EXPECT_EQ(path->reconnections, 1u);
    EXPECT_EQ(rm.componentCount(), 1u);
    for (std::size_t i = 1; i < path->vertices.size(); ++i)
        EXPECT_TRUE(check(rm.vertex(path->vertices[i - 1]).position, rm.vertex(path->vertices[i]).position));
    EXPECT_THROW(rm.setReconnection(-1.0), srm::InvalidArgument);
}
