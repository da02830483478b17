/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

using srm::CellState;
using srm::DistanceField;
using srm::EdgeValidity;
using srm::GridGeometry;
using srm::GrowthStats;
using srm::Index;
using srm::LaserScan;
using srm::OccupancyGrid;
using srm::PlaceType;
using srm::Position;
using srm::RoadMap;
using srm::RoadMapParams;
using srm::RoadMapPath;
using srm::SegmentChecker;

namespace
{
    /** Expect \a f to throw E with a message containing every one of \a parts. */
    template <class E, class F>
    void expectThrowContaining(F &&f, const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception thrown";
        }
        catch (const E &e)
        {
            const std::string message = e.what();
            for (const auto &p : parts)
                EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
        }
    }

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

    /** Random geometric graph: n points uniform on [0, size]^2, edges between points within radius. With
        randomCosts, every other edge costs up to twice its length (A* stays admissible). */
    RoadMap randomGeometricGraph(std::mt19937 &gen, int n, double size, double radius, bool randomCosts,
                                 double costScale = 1.0)
    {
        std::uniform_real_distribution<double> coord(0.0, size), unit(0.0, 1.0);
        RoadMap map;
        for (int i = 0; i < n; ++i)
            map.addVertex(Position(coord(gen), coord(gen)));
        for (std::size_t u = 0; u < map.vertexCount(); ++u)
            for (std::size_t v = u + 1; v < map.vertexCount(); ++v)
            {
                const double d = (map.vertex(u).position - map.vertex(v).position).norm();
                if (d > radius)
                    continue;
                double cost = d * costScale;
                if (randomCosts && (u + v) % 2 == 0)
                    cost *= 1.0 + unit(gen);
                map.addEdge(u, v, EdgeValidity::Unchecked, cost);
            }
        return map;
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

    /** Exact equality of two road maps: vertices, attributes, edges. */
    void expectSameRoadMap(const RoadMap &a, const RoadMap &b)
    {
        ASSERT_EQ(a.vertexCount(), b.vertexCount());
        for (std::size_t v = 0; v < a.vertexCount(); ++v)
        {
            const auto &x = a.vertex(v), &y = b.vertex(v);
            EXPECT_EQ(x.position.x(), y.position.x()) << v;
            EXPECT_EQ(x.position.y(), y.position.y()) << v;
            EXPECT_EQ(x.label, y.label) << v;
            EXPECT_EQ(x.roomId, y.roomId) << v;
            EXPECT_EQ(x.informationGain, y.informationGain) << v;
            EXPECT_EQ(x.open, y.open) << v;
        }
        ASSERT_EQ(a.edges(), b.edges());
        for (const auto &[u, v] : a.edges())
        {
            const auto *x = a.edge(u, v), *y = b.edge(u, v);
            ASSERT_NE(y, nullptr);
            EXPECT_EQ(x->length, y->length);
            EXPECT_EQ(x->cost, y->cost);
            EXPECT_EQ(x->validity, y->validity);
        }
    }

    std::string tempPath(const std::string &name)
    {
        return (std::filesystem::path(::testing::TempDir()) / ("srm_test_RoadMap_" + name)).string();
    }

    void writeText(const std::string &path, const std::string &text)
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
    }
}  // namespace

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

TEST(RoadMap, SaveLoadRoundTrip)
{
    std::mt19937 gen(5);
    RoadMap map = randomGeometricGraph(gen, 150, 10.0, 1.5, true);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t v = 0; v < map.vertexCount(); ++v)
    {
        auto &a = map.vertex(v);
        a.label = v % 3 == 0 ? PlaceType::Connection : PlaceType::Room;
        a.roomId = static_cast<int>(v % 7) - 1;
        a.informationGain = unit(gen) * 100.0 / 3.0;
        a.open = v % 2 == 0;
    }
    int i = 0;
    for (const auto &[u, v] : map.edges())
        map.edge(u, v)->validity = static_cast<EdgeValidity>(i++ % 3);
    ASSERT_GT(map.edgeCount(), 100u);

    const std::string path = tempPath("roundtrip.txt");
    map.save(path);
    {
        std::ifstream in(path);
        std::string first;
        std::getline(in, first);
        EXPECT_EQ(first, "srm-roadmap 1");
    }
    const RoadMap loaded = RoadMap::load(path);
    expectSameRoadMap(map, loaded);
    EXPECT_EQ(*loaded.nearest(map.vertex(17).position), 17u);  // the R-tree is rebuilt

    // An empty road map round-trips too.
    RoadMap().save(path);
    EXPECT_EQ(RoadMap::load(path).vertexCount(), 0u);
    std::filesystem::remove(path);

    expectThrowContaining<srm::FileError>([&] { map.save(tempPath("no/such/folder/x.txt")); }, {"no/such/folder"});
}

TEST(RoadMap, LoadRejectsMalformedFiles)
{
    const std::string path = tempPath("malformed.txt");
    const std::string good =
        "srm-roadmap 1\n"
        "vertices 2\n"
        "0 0 0 room 1 0 1\n"
        "1 3 4 connection 2 1.5 0\n"
        "edges 1\n"
        "0 1 5 5 valid\n";
    writeText(path, good);
    const RoadMap ok = RoadMap::load(path);
    EXPECT_EQ(ok.vertexCount(), 2u);
    EXPECT_EQ(ok.vertex(1).label, PlaceType::Connection);
    EXPECT_EQ(ok.edge(0, 1)->validity, EdgeValidity::Valid);

    // 1. Unknown version.
    writeText(path, "srm-roadmap 2\nvertices 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "version", "line 1", "'2'"});

    // 2. A bad number, on line 4 (comment lines count).
    writeText(path, "srm-roadmap 1\n# comment\nvertices 2\n0 abc 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "'x'", "line 4", "'abc'"});

    // 3. An edge to a vertex that does not exist.
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 1\n0 7 5 5 valid\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "line 6", "'7'", "does not exist"});

    // More: truncated file, wrong length, bad keyword, not a road map, missing file.
    writeText(path, "srm-roadmap 1\nvertices 3\n0 0 0 room 1 0 1\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"1 of 3 vertices"});
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 room 1 0 1\n1 3 4 room 2 1.5 0\nedges 1\n0 1 6 5 valid\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"length", "line 6", "'6'"});
    writeText(path, "srm-roadmap 1\nvertices 2\n0 0 0 kitchen 1 0 1\n1 3 4 room 2 1.5 0\nedges 0\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"label", "line 3", "'kitchen'"});
    writeText(path, "P5\n10 10\n255\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"header", "line 1", "'P5'"});
    writeText(path, good + "garbage\n");
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {"line 7", "garbage"});
    std::filesystem::remove(path);
    expectThrowContaining<srm::FileError>([&] { RoadMap::load(path); }, {path, "cannot open"});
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
