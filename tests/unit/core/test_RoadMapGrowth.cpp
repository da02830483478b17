/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: growth by Alg. 1 (addCandidate(), grow() on a grid), the grid segment checker, bridging.

#include "RoadMapTestFixtures.h"

namespace
{
    /** A two-room test world: 10 m x 8 m at 0.05 m, a known free interior inside a wall ring, an inner wall with a
        1 m door at x = 5 m, a pillar, and an Unknown patch in the right room. */
    struct TestWorld
    {
        GridGeometry geometry;
        OccupancyGrid grid;
        DistanceField field;
        std::vector<Position> occupiedCentres;

        static GridGeometry makeGeometry()
        {
            GridGeometry g;
            g.resolution = 0.05;
            g.origin = Position(0.0, 0.0);
            g.width = 200;
            g.height = 160;
            return g;
        }

        TestWorld() : geometry(makeGeometry()), grid(geometry), field(geometry, 1.0)
        {
            auto wall = [](int x, int y)
            {
                const bool ring = (x == 10 || x == 189) ? (y >= 10 && y <= 149) : (y == 10 || y == 149);
                const bool ringSpan = x >= 10 && x <= 189 && y >= 10 && y <= 149;
                const bool inner = x == 100 && y >= 10 && y <= 149 && !(y >= 70 && y < 90);
                const bool pillar = x >= 140 && x <= 145 && y >= 40 && y <= 45;
                return (ring && ringSpan) || inner || pillar;
            };
            for (int y = 0; y < geometry.height; ++y)
                for (int x = 0; x < geometry.width; ++x)
                {
                    const Index c(x, y);
                    if (wall(x, y))
                    {
                        grid.setLogOdds(c, 3.0);
                        occupiedCentres.push_back(geometry.cellCenter(c));
                    }
                    else if (x > 10 && x < 189 && y > 10 && y < 149 && !(x >= 150 && y >= 100))
                        grid.setLogOdds(c, -3.0);
                    else
                    {
                        // cells outside the ring and the patch in the right room stay Unknown
                    }
                }
            // A few observations through the model, as a scan would apply them.
            grid.updateCell(Index(50, 50), false);
            std::sort(occupiedCentres.begin(), occupiedCentres.end(),
                      [](const Position &a, const Position &b) { return a.x() < b.x(); });
            field.compute([this](const Index &c) { return grid.state(c) == CellState::Occupied; });
        }

        /** Synthetic 720-beam scan from \a origin: each beam ends at the first Occupied cell. */
        LaserScan scan(const Position &origin, double maxRange = 6.0, std::size_t beams = 720) const
        {
            LaserScan s;
            s.pose.x = origin.x();
            s.pose.y = origin.y();
            s.pose.yaw = 0.3;
            s.angleMin = -M_PI;
            s.angleIncrement = 2.0 * M_PI / static_cast<double>(beams);
            s.maxRange = maxRange;
            for (std::size_t i = 0; i < beams; ++i)
            {
                const double a = s.beamAngle(i);
                const Position end = origin + maxRange * Position(std::cos(a), std::sin(a));
                double range = std::numeric_limits<double>::infinity();
                srm::traverseSegment(geometry, origin, end,
                                     [&](const Index &c, double tEnter, double)
                                     {
                                         if (grid.state(c) != CellState::Occupied)
                                             return true;
                                         range = tEnter * maxRange;
                                         return false;
                                     });
                s.ranges.push_back(range);
            }
            return s;
        }

        /** Brute-force clearance of \a p from the Occupied cell centres [m], up to \a limit (the centres are sorted
            by x, so only those with |x - p.x| <= limit are visited; all of them are). */
        double clearance(const Position &p, double limit = 1.0) const
        {
            double best = limit * limit;
            auto it = std::lower_bound(occupiedCentres.begin(), occupiedCentres.end(), p.x() - limit,
                                       [](const Position &c, double x) { return c.x() < x; });
            for (; it != occupiedCentres.end() && it->x() <= p.x() + limit; ++it)
                best = std::min(best, (*it - p).squaredNorm());
            return std::sqrt(best);
        }
    };
}  // namespace

TEST(RoadMap, AddCandidateFollowsAlgorithm1)
{
    RoadMapParams params;
    params.minVertexDistance = 0.5;
    RoadMap map;
    GrowthStats stats;
    EXPECT_FALSE(map.addCandidate(Position(1.0, 1.0), SegmentChecker(), params, &stats));
    EXPECT_EQ(stats.droppedNoConnection, 1u);

    map.addVertex(Position(0.0, 0.0));  // A, blocked from everywhere
    map.addVertex(Position(3.0, 0.0));  // B
    const SegmentChecker check = [](const Position &a, const Position &b)
    { return a.norm() > 1e-12 && b.norm() > 1e-12; };
    stats = GrowthStats();
    // Nearest vertex A (0.3 m) is not connectable: B (2.7 m) is the nearest connectable one.
    const auto c = map.addCandidate(Position(0.3, 0.0), check, params, &stats, EdgeValidity::Valid);
    ASSERT_TRUE(c);
    EXPECT_EQ(*c, 2u);
    EXPECT_TRUE(map.hasEdge(1, 2));
    EXPECT_FALSE(map.hasEdge(0, 2));
    EXPECT_EQ(map.edge(1, 2)->validity, EdgeValidity::Valid);
    EXPECT_EQ(stats.segmentChecks, 2u);
    EXPECT_EQ(stats.added, 1u);

    // Nearest connectable vertex B at 0.2 m < minVertexDistance: dropped.
    EXPECT_FALSE(map.addCandidate(Position(3.2, 0.0), check, params, &stats));
    EXPECT_EQ(stats.droppedTooClose, 1u);
    EXPECT_EQ(map.vertexCount(), 3u);

    // Out of maxEdgeLength: no connection and no check.
    params.maxEdgeLength = 4.0;
    const std::size_t checksBefore = stats.segmentChecks;
    EXPECT_FALSE(map.addCandidate(Position(20.0, 0.0), check, params, &stats));
    EXPECT_EQ(stats.droppedNoConnection, 1u);
    EXPECT_EQ(stats.segmentChecks, checksBefore);

    // One attempt only, and the nearest is blocked.
    params.maxEdgeLength = std::numeric_limits<double>::infinity();
    params.maxConnectionAttempts = 1;
    EXPECT_FALSE(map.addCandidate(Position(-0.8, 0.0), check, params, &stats));
    EXPECT_EQ(stats.droppedNoConnection, 2u);
    EXPECT_EQ(stats.candidates, stats.added + stats.droppedTooClose + stats.droppedNoConnection);

    RoadMapParams bad;
    bad.minVertexDistance = -0.1;
    expectThrowContaining<srm::InvalidArgument>([&] { bad.validate(); }, {"minVertexDistance", "-0.1"});
    bad = RoadMapParams();
    bad.maxConnectionAttempts = 0;
    expectThrowContaining<srm::InvalidArgument>([&] { bad.validate(); }, {"maxConnectionAttempts", "0"});
    bad = RoadMapParams();
    bad.beamStride = 0;
    expectThrowContaining<srm::InvalidArgument>([&] { map.addCandidate(Position(1.0, 1.0), check, bad); },
                                                {"beamStride", "0"});
    bad = RoadMapParams();
    bad.maxEdgeLength = 0.0;
    expectThrowContaining<srm::InvalidArgument>([&] { bad.validate(); }, {"maxEdgeLength"});
}

TEST(RoadMap, GridSegmentCheckerKeepsClearance)
{
    TestWorld w;
    const double radius = 0.2;
    const SegmentChecker check = srm::makeGridSegmentChecker(w.grid, w.field, radius);
    EXPECT_TRUE(check(Position(2.0, 2.0), Position(4.0, 6.0)));
    EXPECT_FALSE(check(Position(2.0, 2.0), Position(8.0, 2.0)));   // through the inner wall
    EXPECT_TRUE(check(Position(4.0, 4.0), Position(6.0, 4.0)));    // through the door
    EXPECT_FALSE(check(Position(4.0, 3.4), Position(6.0, 3.4)));   // 0.1 m from the door post
    EXPECT_FALSE(check(Position(2.0, 2.0), Position(2.0, 0.6)));   // into the outer wall's clearance
    EXPECT_FALSE(check(Position(2.0, 2.0), Position(-1.0, 2.0)));  // leaves the grid
    EXPECT_TRUE(check(Position(6.0, 6.0), Position(8.5, 6.5)));    // into the Unknown patch: free
    EXPECT_TRUE(check(Position(2.0, 2.0), Position(2.0, 2.0)));

    expectThrowContaining<srm::InvalidArgument>([&] { srm::makeGridSegmentChecker(w.grid, w.field, -1.0); },
                                                {"robotRadius", "-1"});
    expectThrowContaining<srm::InvalidArgument>([&] { srm::makeGridSegmentChecker(w.grid, w.field, 2.0); },
                                                {"truncated", "2"});
    GridGeometry other = w.geometry;
    other.width = 10;
    const DistanceField small(other, 1.0);
    expectThrowContaining<srm::InvalidArgument>([&] { srm::makeGridSegmentChecker(w.grid, small, 0.1); }, {"geometry"});
}

TEST(RoadMap, GrowOnAGridKeepsClearOfWalls)
{
    TestWorld w;
    const double radius = 0.2;
    const SegmentChecker check = srm::makeGridSegmentChecker(w.grid, w.field, radius);
    RoadMapParams params;
    params.minVertexDistance = 0.5;
    const std::vector<Position> poses = {Position(2.0, 2.0), Position(4.0, 5.0), Position(6.5, 4.0),
                                         Position(8.0, 6.5)};

    auto build = [&](unsigned seed, std::vector<GrowthStats> *stats)
    {
        std::mt19937 gen(seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const srm::UniformSource uniform = [&] { return unit(gen); };
        RoadMap map;
        for (const auto &p : poses)
        {
            const std::size_t before = map.vertexCount();
            const GrowthStats s = map.grow(w.scan(p), check, uniform, params, EdgeValidity::Valid);
            EXPECT_EQ(s.rootAdded, before == 0);
            EXPECT_EQ(s.candidates, 720u);
            EXPECT_EQ(s.candidates, s.added + s.droppedTooClose + s.droppedNoConnection);
            EXPECT_EQ(map.vertexCount(), before + s.added + (s.rootAdded ? 1u : 0u));
            if (stats)
                stats->push_back(s);
        }
        return map;
    };

    std::vector<GrowthStats> stats;
    const RoadMap map = build(42, &stats);
    ASSERT_GT(map.vertexCount(), 40u);
    EXPECT_EQ(map.edgeCount(), map.vertexCount() - 1);  // a tree: one edge per added vertex
    EXPECT_GT(stats[0].droppedTooClose, 0u);

    const double halfDiagonal = w.geometry.resolution * std::sqrt(2.0) / 2.0;
    bool rightRoom = false;
    for (std::size_t v = 0; v < map.vertexCount(); ++v)
    {
        const Position &p = map.vertex(v).position;
        const auto cell = w.geometry.worldToCell(p);
        ASSERT_TRUE(cell);
        EXPECT_NE(w.grid.state(*cell), CellState::Occupied);
        EXPECT_GE(w.clearance(p), radius - halfDiagonal - 1e-9);
        rightRoom = rightRoom || p.x() > 5.1;
        if (v == 0)
            continue;
        // The vertex it connected to is its only neighbour with a lower id.
        std::vector<std::size_t> lower;
        for (const auto n : map.neighbors(v))
            if (n < v)
                lower.push_back(n);
        ASSERT_EQ(lower.size(), 1u) << v;
        EXPECT_GE((map.vertex(lower[0]).position - p).norm(), params.minVertexDistance) << v;
    }
    EXPECT_TRUE(rightRoom);  // grown through the door

    double minClearance = std::numeric_limits<double>::infinity();
    // Every edge passes an independent fine check: samples every 0.01 m against the occupied cell centres.
    for (const auto &[u, v] : map.edges())
    {
        const Position a = map.vertex(u).position, b = map.vertex(v).position;
        EXPECT_EQ(map.edge(u, v)->validity, EdgeValidity::Valid);
        const double length = (b - a).norm();
        const int samples = static_cast<int>(std::ceil(length / 0.01));
        for (int k = 0; k <= samples; ++k)
        {
            const Position q = a + (samples == 0 ? 0.0 : static_cast<double>(k) / samples) * (b - a);
            const double c = w.clearance(q);
            minClearance = std::min(minClearance, c);
            ASSERT_GE(c, radius - halfDiagonal - 1e-9) << u << "-" << v << " at " << q.transpose();
        }
    }
    // The edges do come close to the walls, so the check above is a real one.
    EXPECT_LT(minClearance, radius + halfDiagonal);
    ::testing::Test::RecordProperty("minClearance", std::to_string(minClearance));
    ::testing::Test::RecordProperty("vertices", std::to_string(map.vertexCount()));

    // Same uniform sequence, same graph; another sequence, another graph.
    expectSameRoadMap(map, build(42, nullptr));
    const RoadMap other = build(43, nullptr);
    EXPECT_FALSE(other.vertexCount() == map.vertexCount() && other.vertex(1).position == map.vertex(1).position);

    // beamStride: one candidate (and one uniform draw) per used beam.
    RoadMapParams strided = params;
    strided.beamStride = 7;
    std::size_t draws = 0;
    RoadMap sparse;
    const GrowthStats s = sparse.grow(
        w.scan(poses[0]), check, [&] { return static_cast<double>(draws++ % 10) / 10.0; }, strided);
    EXPECT_EQ(s.candidates, 103u);  // ceil(720 / 7)
    EXPECT_EQ(draws, 103u);
    EXPECT_EQ(sparse.edge(0, 1) ? sparse.edge(0, 1)->validity : EdgeValidity::Unchecked, EdgeValidity::Unchecked);

    expectThrowContaining<srm::InvalidArgument>(
        [&]
        {
            sparse.grow(
                w.scan(poses[0]), check, [] { return 1.5; }, params);
        },
        {"1.5"});
    expectThrowContaining<srm::InvalidArgument>(
        [&] { sparse.grow(w.scan(poses[0]), check, srm::UniformSource(), params); }, {"uniform"});
}

TEST(RoadMap, BridgingJoinsTwoTrees)
{
    // Two roots far apart; candidates between them connect by Alg. 1 to the nearest, and with bridging also to
    // the other tree once it is within the bridge radius.
    srm::RoadMapParams params;
    params.minVertexDistance = 0.1;
    const srm::SegmentChecker free = [](const srm::Position &, const srm::Position &) { return true; };
    for (const double bridge : {0.0, 1.5})
    {
        params.bridgeRadius = bridge;
        srm::RoadMap rm;
        rm.addVertex(srm::Position(0.0, 0.0));
        rm.addVertex(srm::Position(10.0, 0.0));
        srm::GrowthStats stats;
        for (int i = 1; i < 10; ++i)
            rm.addCandidate(srm::Position(i, 0.0), free, params, &stats);
        if (bridge == 0.0)
        {
            EXPECT_EQ(rm.componentCount(), 2u) << "Alg. 1 alone never joins two roots";
            EXPECT_EQ(stats.bridges, 0u);
            EXPECT_EQ(rm.edgeCount(), rm.vertexCount() - 2);
        }
        else
        {
            EXPECT_EQ(rm.componentCount(), 1u);
            EXPECT_GE(stats.bridges, 1u);
            EXPECT_TRUE(rm.dijkstra(0, 1).has_value());
        }
    }
}
