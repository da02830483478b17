/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: the graph (vertices, edges, copies) and its R-tree index (nearest queries), edge cost functions.

#include "RoadMapTestFixtures.h"

TEST(RoadMap, AddAndRemoveEdges)
{
    RoadMap map;
    EXPECT_EQ(map.vertexCount(), 0u);
    EXPECT_EQ(map.addVertex(Position(0.0, 0.0)), 0u);
    EXPECT_EQ(map.addVertex(Position(3.0, 4.0)), 1u);
    EXPECT_EQ(map.addVertex(Position(3.0, 0.0)), 2u);

    map.addEdge(0, 1);
    ASSERT_TRUE(map.hasEdge(0, 1));
    EXPECT_TRUE(map.hasEdge(1, 0));
    EXPECT_DOUBLE_EQ(map.edge(1, 0)->length, 5.0);
    EXPECT_DOUBLE_EQ(map.edge(0, 1)->cost, 5.0);
    EXPECT_EQ(map.edge(0, 1)->validity, EdgeValidity::Unchecked);

    // Adding again updates, never duplicates.
    map.addEdge(1, 0, EdgeValidity::Valid, 7.5);
    EXPECT_EQ(map.edgeCount(), 1u);
    EXPECT_DOUBLE_EQ(map.edge(0, 1)->cost, 7.5);
    EXPECT_DOUBLE_EQ(map.edge(0, 1)->length, 5.0);
    EXPECT_EQ(map.edge(0, 1)->validity, EdgeValidity::Valid);

    map.addEdge(2, 0);
    EXPECT_EQ(map.edgeCount(), 2u);
    auto n = map.neighbors(0);
    std::sort(n.begin(), n.end());
    EXPECT_EQ(n, (std::vector<std::size_t>{1, 2}));
    using Pair = std::pair<std::size_t, std::size_t>;
    EXPECT_EQ(map.edges(), (std::vector<Pair>{{0, 1}, {0, 2}}));

    map.removeEdge(1, 0);
    EXPECT_FALSE(map.hasEdge(0, 1));
    EXPECT_EQ(map.edge(0, 1), nullptr);
    EXPECT_EQ(map.edgeCount(), 1u);
    map.removeEdge(0, 1);  // absent: no-op
    EXPECT_EQ(map.edgeCount(), 1u);
    EXPECT_EQ(map.neighbors(1), std::vector<std::size_t>{});

    // Attributes are writable (except the position).
    map.vertex(1).label = PlaceType::Connection;
    map.vertex(1).informationGain = 12.0;
    EXPECT_EQ(map.vertex(1).label, PlaceType::Connection);

    expectThrowContaining<srm::InvalidArgument>([&] { map.addEdge(1, 1); }, {"self-loop", "1"});
    expectThrowContaining<srm::InvalidArgument>([&] { map.addEdge(0, 3); }, {"vertex id 3", "vertexCount 3"});
    expectThrowContaining<srm::InvalidArgument>([&] { map.addEdge(0, 1, EdgeValidity::Valid, -1.0); }, {"cost", "-1"});
    expectThrowContaining<srm::InvalidArgument>([&] { map.vertex(9); }, {"vertex id 9"});
    expectThrowContaining<srm::InvalidArgument>(
        [&] { map.addVertex(Position(std::numeric_limits<double>::quiet_NaN(), 0.0)); }, {"not finite"});

    map.invalidateChecks();
    EXPECT_EQ(map.edge(0, 2)->validity, EdgeValidity::Unchecked);
    map.clear();
    EXPECT_EQ(map.vertexCount(), 0u);
    EXPECT_EQ(map.edgeCount(), 0u);
    EXPECT_FALSE(map.nearest(Position(0.0, 0.0)));
}

TEST(RoadMap, CopiesAreDeepAndMovedFromIsEmpty)
{
    RoadMap a;
    a.addVertex(Position(0.0, 0.0));
    a.addVertex(Position(1.0, 0.0));
    a.addEdge(0, 1);

    RoadMap b(a);
    b.addVertex(Position(5.0, 5.0));
    b.removeEdge(0, 1);
    b.vertex(0).roomId = 4;
    EXPECT_EQ(a.vertexCount(), 2u);
    EXPECT_TRUE(a.hasEdge(0, 1));
    EXPECT_EQ(a.vertex(0).roomId, 0);
    EXPECT_EQ(*a.nearest(Position(5.0, 5.0)), 1u);
    EXPECT_EQ(*b.nearest(Position(5.0, 5.0)), 2u);

    RoadMap c;
    c = a;
    EXPECT_EQ(c.edgeCount(), 1u);

    RoadMap d(std::move(c));
    EXPECT_EQ(d.vertexCount(), 2u);
    EXPECT_EQ(c.vertexCount(), 0u);  // NOLINT(bugprone-use-after-move): moved-from is empty and usable
    EXPECT_FALSE(c.nearest(Position(0.0, 0.0)));
    EXPECT_EQ(c.addVertex(Position(1.0, 1.0)), 0u);
    RoadMap e;
    e = std::move(d);
    EXPECT_EQ(e.edgeCount(), 1u);
}

TEST(RoadMap, NearestQueriesMatchBruteForce)
{
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> coord(-20.0, 20.0);
    RoadMap map;
    std::vector<Position> points;
    for (int i = 0; i < 2000; ++i)
    {
        points.emplace_back(coord(gen), coord(gen));
        map.addVertex(points.back());
    }
    auto sortedDistances = [&](const Position &q)
    {
        std::vector<double> d;
        for (const auto &p : points)
            d.push_back((p - q).norm());
        std::sort(d.begin(), d.end());
        return d;
    };
    for (int query = 0; query < 200; ++query)
    {
        const Position q(coord(gen) * 1.2, coord(gen) * 1.2);
        const auto brute = sortedDistances(q);

        const auto nearest = map.nearest(q);
        ASSERT_TRUE(nearest);
        EXPECT_EQ((points[*nearest] - q).norm(), brute[0]);

        for (const std::size_t k : {std::size_t{1}, std::size_t{7}, std::size_t{50}})
        {
            const auto ids = map.nearestK(q, k);
            ASSERT_EQ(ids.size(), k);
            for (std::size_t i = 0; i < k; ++i)
                EXPECT_EQ((points[ids[i]] - q).norm(), brute[i]) << "k " << k << " rank " << i;
            EXPECT_EQ(std::set<std::size_t>(ids.begin(), ids.end()).size(), k);
        }

        const double radius = 0.5 + 3.0 * static_cast<double>(query % 5);
        const auto within = map.withinRadius(q, radius);
        std::set<std::size_t> expected;
        for (std::size_t i = 0; i < points.size(); ++i)
            if ((points[i] - q).norm() <= radius)
                expected.insert(i);
        EXPECT_EQ(std::set<std::size_t>(within.begin(), within.end()), expected);
        EXPECT_EQ(within.size(), expected.size());
        for (std::size_t i = 1; i < within.size(); ++i)
            EXPECT_LE((points[within[i - 1]] - q).norm(), (points[within[i]] - q).norm());
    }
    EXPECT_EQ(map.nearestK(Position(0.0, 0.0), 5000).size(), 2000u);
    EXPECT_TRUE(map.nearestK(Position(0.0, 0.0), 0).empty());
    EXPECT_TRUE(map.withinRadius(Position(0.0, 0.0), -1.0).empty());
    EXPECT_EQ(map.withinRadius(Position(0.0, 0.0), std::numeric_limits<double>::infinity()).size(), 2000u);
    EXPECT_FALSE(RoadMap().nearest(Position(0.0, 0.0)));
}

TEST(RoadMap, EdgeCostFunctionSetsOldAndNewEdges)
{
    // Cost = length * (1 + y of the midpoint): paths low in y are cheaper than equally long ones higher up.
    const srm::RoadMap::EdgeCostFunction cost = [](const srm::Position &a, const srm::Position &b) {
        return (a - b).norm() * (1.0 + 0.5 * (a.y() + b.y()));
    };
    srm::RoadMap rm;
    const std::size_t s = rm.addVertex(srm::Position(0.0, 0.0));
    const std::size_t g = rm.addVertex(srm::Position(4.0, 0.0));
    const std::size_t up = rm.addVertex(srm::Position(2.0, 2.0));
    const std::size_t down = rm.addVertex(srm::Position(2.0, -0.5));
    rm.addEdge(s, up);
    rm.addEdge(up, g);
    EXPECT_DOUBLE_EQ(rm.edge(s, up)->cost, rm.edge(s, up)->length);
    rm.setEdgeCost(cost);
    EXPECT_TRUE(rm.hasEdgeCost());
    EXPECT_DOUBLE_EQ(rm.edge(s, up)->cost, std::sqrt(8.0) * 2.0);  // existing edges are updated
    rm.addEdge(s, down);                                           // new ones use the function
    rm.addEdge(down, g);
    EXPECT_DOUBLE_EQ(rm.edge(s, down)->cost, std::sqrt(4.25) * 0.75);
    rm.addEdge(up, g, srm::EdgeValidity::Unchecked, 0.5);  // an explicit cost wins
    EXPECT_DOUBLE_EQ(rm.edge(up, g)->cost, 0.5);

    const auto path = rm.dijkstra(s, g);
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->vertices, (std::vector<std::size_t>{s, down, g}));
    const srm::SegmentChecker free = [](const srm::Position &, const srm::Position &) { return true; };
    const auto astar = rm.findPath(s, g, free, {}, 0.0);
    ASSERT_TRUE(astar.has_value());
    EXPECT_DOUBLE_EQ(astar->cost, path->cost);

    // Copies keep the function; an empty function returns to lengths; a bad value throws naming it.
    srm::RoadMap copy = rm;
    EXPECT_TRUE(copy.hasEdgeCost());
    copy.setEdgeCost({});
    EXPECT_FALSE(copy.hasEdgeCost());
    EXPECT_DOUBLE_EQ(copy.edge(s, down)->cost, copy.edge(s, down)->length);
    try
    {
        rm.setEdgeCost([](const srm::Position &, const srm::Position &) { return -1.0; });
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
    }
}
