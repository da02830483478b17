/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

using srm::CellState;
using srm::Connectivity;
using srm::createFrontierDetector;
using srm::FrontierCluster;
using srm::FrontierDetector;
using srm::FrontierMethod;
using srm::FrontierOptions;
using srm::FrontierResult;
using srm::GridGeometry;
using srm::Index;
using srm::LaserScan;
using srm::NaiveFrontierDetector;
using srm::OccupancyGrid;
using srm::Position;
using srm::ReopenPolicy;
using srm::RoadMap;
using srm::SrmFrontierDetector;
using srm::WavefrontFrontierDetector;

namespace
{
    using CellSet = std::vector<std::size_t>;  // sorted linear indices
    using ClusterSets = std::vector<CellSet>;  // sorted

    const std::vector<FrontierMethod> allMethods = {FrontierMethod::Srm, FrontierMethod::SrmUnpruned,
                                                    FrontierMethod::Wavefront, FrontierMethod::Naive};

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

    void setState(OccupancyGrid &grid, const Index &c, CellState s)
    {
        const double p = s == CellState::Free ? 0.2 : (s == CellState::Occupied ? 0.9 : 0.5);
        grid.setLogOdds(c, srm::logOdds(p));
        ASSERT_EQ(grid.state(c), s);
    }

    /** A grid drawn as text, top row first: '.' free, '#' occupied, '?' unknown, a letter a free cell whose centre
        is remembered under that letter (vertices, robot). */
    struct Drawn
    {
        OccupancyGrid grid;
        std::map<char, Position> marks;
    };

    Drawn draw(const std::vector<std::string> &rows, double resolution = 0.1)
    {
        GridGeometry g;
        g.resolution = resolution;
        g.height = static_cast<int>(rows.size());
        g.width = static_cast<int>(rows.front().size());
        Drawn d{OccupancyGrid(g), {}};
        for (int r = 0; r < g.height; ++r)
        {
            EXPECT_EQ(static_cast<int>(rows[static_cast<std::size_t>(r)].size()), g.width);
            for (int x = 0; x < g.width; ++x)
            {
                const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
                const Index c(x, g.height - 1 - r);
                if (ch == '#')
                    setState(d.grid, c, CellState::Occupied);
                else if (ch == '?')
                    continue;
                else
                {
                    setState(d.grid, c, CellState::Free);
                    if (ch != '.')
                        d.marks[ch] = g.cellCenter(c);
                }
            }
        }
        return d;
    }

    /** Cells given as (x, y) pairs, as a sorted set of linear indices. */
    CellSet cellSet(const GridGeometry &g, const std::vector<std::pair<int, int>> &cells)
    {
        CellSet s;
        for (const auto &c : cells)
            s.push_back(g.linear(Index(c.first, c.second)));
        std::sort(s.begin(), s.end());
        return s;
    }

    ClusterSets clusterSets(const FrontierResult &r, const GridGeometry &g)
    {
        ClusterSets out;
        for (const FrontierCluster &c : r.clusters)
        {
            CellSet s;
            for (const Index &i : c.cells)
                s.push_back(g.linear(i));
            std::sort(s.begin(), s.end());
            EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end()) << "a cell twice in a cluster";
            out.push_back(s);
        }
        std::sort(out.begin(), out.end());
        return out;
    }

    ClusterSets sorted(ClusterSets s)
    {
        for (auto &c : s)
            std::sort(c.begin(), c.end());
        std::sort(s.begin(), s.end());
        return s;
    }

    FrontierOptions craftedOptions()
    {
        FrontierOptions o;
        o.minClusterSize = 1;
        o.scopeRadius = 2.0;
        return o;
    }

    RoadMap roadMapAt(const std::vector<Position> &points)
    {
        RoadMap m;
        for (const Position &p : points)
            m.addVertex(p);
        return m;
    }

    /** Run a fresh detector of \a method on a copy of \a roadMap. */
    FrontierResult run(FrontierMethod method, const OccupancyGrid &grid, RoadMap roadMap, const Position &robot,
                       const FrontierOptions &options)
    {
        auto d = createFrontierDetector(method, options);
        return d->detect(grid, roadMap, robot);
    }

    // ----------------------------------------------------------------------------------------- brute force

    /** Distinct frontier cells reached by the rays of the documented ray model (written independently of the
        detector): ray k at angle 2 pi k / N, from p to p + scope (cos, sin), stopping before the first cell that
        is not Free; nothing for a vertex outside the grid or in a cell that is not Free. */
    CellSet bruteVisibleFrontier(const OccupancyGrid &grid, const Position &p, const FrontierOptions &o,
                                 const std::vector<char> *frontierMap = nullptr)
    {
        const GridGeometry &g = grid.geometry();
        CellSet cells;
        const auto start = g.worldToCell(p);
        if (!start || grid.state(*start) != CellState::Free)
            return cells;
        const int n = SrmFrontierDetector::rayCount(o, g.resolution);
        for (int k = 0; k < n; ++k)
        {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            const Position d(std::cos(a), std::sin(a));
            srm::traverseSegment(
                g, p, p + o.scopeRadius * d,
                [&](const Index &c, double, double)
                {
                    if (grid.state(c) != CellState::Free)
                        return false;
                    const std::size_t i = g.linear(c);
                    if (frontierMap != nullptr ? (*frontierMap)[i] != 0 : grid.isFrontier(c, o.frontierConnectivity))
                        cells.push_back(i);
                    return true;
                });
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        return cells;
    }

    /** Every connected set of frontier cells of the grid (any size). */
    ClusterSets bruteClusters(const OccupancyGrid &grid, const FrontierOptions &o)
    {
        const GridGeometry &g = grid.geometry();
        std::vector<int> label(g.cellCount(), -1);
        ClusterSets out;
        const int n = o.clusterConnectivity == Connectivity::Four ? 4 : 8;
        const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        for (std::size_t i = 0; i < g.cellCount(); ++i)
        {
            if (label[i] >= 0 || !grid.isFrontier(g.fromLinear(i), o.frontierConnectivity))
                continue;
            CellSet cells{i};
            label[i] = static_cast<int>(out.size());
            for (std::size_t h = 0; h < cells.size(); ++h)
            {
                const Index c = g.fromLinear(cells[h]);
                for (int k = 0; k < n; ++k)
                {
                    const Index nb(c.x() + dx[k], c.y() + dy[k]);
                    if (!g.contains(nb) || label[g.linear(nb)] >= 0 || !grid.isFrontier(nb, o.frontierConnectivity))
                        continue;
                    label[g.linear(nb)] = label[i];
                    cells.push_back(g.linear(nb));
                }
            }
            out.push_back(cells);
        }
        return sorted(out);
    }

    ClusterSets atLeast(const ClusterSets &s, std::size_t minSize)
    {
        ClusterSets out;
        for (const auto &c : s)
            if (c.size() >= minSize)
                out.push_back(c);
        return out;
    }

    /** Free cells 4-connected to the robot's cell (or to the Free cells around it when it is not Free). */
    std::vector<char> bruteReachable(const OccupancyGrid &grid, const Position &robot)
    {
        const GridGeometry &g = grid.geometry();
        std::vector<char> seen(g.cellCount(), 0);
        std::vector<Index> stack;
        const Index r = *g.worldToCell(robot);
        auto push = [&](const Index &c)
        {
            if (g.contains(c) && !seen[g.linear(c)] && grid.state(c) == CellState::Free)
            {
                seen[g.linear(c)] = 1;
                stack.push_back(c);
            }
        };
        if (grid.state(r) == CellState::Free)
            push(r);
        else
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    push(Index(r.x() + dx, r.y() + dy));
        while (!stack.empty())
        {
            const Index c = stack.back();
            stack.pop_back();
            push(Index(c.x() + 1, c.y()));
            push(Index(c.x() - 1, c.y()));
            push(Index(c.x(), c.y() + 1));
            push(Index(c.x(), c.y() - 1));
        }
        return seen;
    }

    bool intersects(const CellSet &a, const CellSet &b)
    {
        std::size_t i = 0, j = 0;
        while (i < a.size() && j < b.size())
        {
            if (a[i] == b[j])
                return true;
            a[i] < b[j] ? ++i : ++j;
        }
        return false;
    }
}  // namespace

// ------------------------------------------------------------------------------------------------ options, API

TEST(FrontierOptions, ValidateRejectsBadValues)
{
    FrontierOptions o;
    EXPECT_NO_THROW(o.validate());
    o.minClusterSize = 0;
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"minClusterSize", "0"});
    o = FrontierOptions();
    o.scopeRadius = -1.0;
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"scopeRadius", "-1"});
    o.scopeRadius = std::numeric_limits<double>::infinity();
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"scopeRadius", "inf"});
    o = FrontierOptions();
    o.rays = -3;
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"rays", "-3"});
    o = FrontierOptions();
    o.clusterConnectivity = static_cast<Connectivity>(6);
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"clusterConnectivity", "6"});
    o = FrontierOptions();
    o.frontierConnectivity = static_cast<Connectivity>(3);
    expectThrowContaining<srm::InvalidArgument>([&] { o.validate(); }, {"frontierConnectivity", "3"});
    o = FrontierOptions();
    o.minClusterSize = 0;
    for (const FrontierMethod m : allMethods)
        EXPECT_THROW(createFrontierDetector(m, o), srm::InvalidArgument);
    EXPECT_THROW(SrmFrontierDetector{o}, srm::InvalidArgument);
}

TEST(FrontierDetector, FactoryMakesTheFourDetectors)
{
    FrontierOptions o;
    o.pruning = false;
    EXPECT_EQ(createFrontierDetector(FrontierMethod::Srm, o)->name(), "srm");
    EXPECT_TRUE(createFrontierDetector(FrontierMethod::Srm, o)->options().pruning);
    o.pruning = true;
    EXPECT_EQ(createFrontierDetector(FrontierMethod::SrmUnpruned, o)->name(), "srm-unpruned");
    EXPECT_FALSE(createFrontierDetector(FrontierMethod::SrmUnpruned, o)->options().pruning);
    EXPECT_EQ(createFrontierDetector(FrontierMethod::Wavefront, o)->name(), "wfd");
    EXPECT_EQ(createFrontierDetector(FrontierMethod::Naive, o)->name(), "naive");
    for (const FrontierMethod m : allMethods)
        EXPECT_EQ(srm::toString(m), createFrontierDetector(m, o)->name());
    EXPECT_THROW(createFrontierDetector(static_cast<FrontierMethod>(9), o), srm::InvalidArgument);
}

TEST(SrmFrontierDetector, RayCountSpacesRaysOneCellApartAtTheRim)
{
    FrontierOptions o;  // 8 m
    EXPECT_EQ(SrmFrontierDetector::rayCount(o, 0.05), static_cast<int>(std::ceil(2.0 * M_PI * 8.0 / 0.05)));
    EXPECT_EQ(SrmFrontierDetector::rayCount(o, 0.05), 1006);
    o.rays = 90;
    EXPECT_EQ(SrmFrontierDetector::rayCount(o, 0.05), 90);
    expectThrowContaining<srm::InvalidArgument>([&] { SrmFrontierDetector::rayCount(o, 0.0); }, {"resolution", "0"});
    o.rays = 0;
    o.scopeRadius = 1e6;
    expectThrowContaining<srm::InvalidArgument>([&] { SrmFrontierDetector::rayCount(o, 0.01); }, {"rays", "1e+06"});
}

TEST(SrmFrontierDetector, AutomaticRaysReachEveryCellOfAFreeDisc)
{
    GridGeometry g;
    g.resolution = 0.05;
    g.width = g.height = 140;
    OccupancyGrid grid(g);
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
            setState(grid, Index(x, y), CellState::Free);
    FrontierOptions o;
    o.scopeRadius = 3.0;  // 60 cells
    for (const Position &p : {Position(3.5, 3.5), Position(3.52, 3.47), Position(3.013, 3.981)})
    {
        const auto cells = SrmFrontierDetector::scopeCells(grid, p, o);
        std::set<std::size_t> seen;
        for (const Index &c : cells)
        {
            EXPECT_TRUE(seen.insert(g.linear(c)).second) << "scopeCells returned a cell twice";
            // Nothing beyond the scope (a cell is reached when the ray crosses it).
            const Position q = g.cellCenter(c);
            EXPECT_LE((q - p).norm(), o.scopeRadius + g.resolution * std::sqrt(0.5) + 1e-9);
        }
        std::size_t inner = 0;
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
                if ((g.cellCenter(Index(x, y)) - p).norm() <= o.scopeRadius - g.resolution)
                {
                    ++inner;
                    EXPECT_TRUE(seen.count(g.linear(Index(x, y)))) << "cell " << x << "," << y << " missed";
                }
        EXPECT_GT(inner, 10000u);
    }
    // Out of the grid or in a non-free cell: nothing.
    EXPECT_TRUE(SrmFrontierDetector::scopeCells(grid, Position(-1.0, 3.0), o).empty());
    setState(grid, Index(10, 10), CellState::Occupied);
    EXPECT_TRUE(SrmFrontierDetector::scopeCells(grid, g.cellCenter(Index(10, 10)), o).empty());
}

// ------------------------------------------------------------------------------------------------ crafted grids

TEST(FrontierDetector, OneCluster)
{
    const Drawn d = draw({"????????????",  //
                          "#..........#",  //
                          "#..........#",  //
                          "#....A.....#",  //
                          "############"});
    const GridGeometry &g = d.grid.geometry();
    std::vector<std::pair<int, int>> row;
    for (int x = 1; x <= 10; ++x)
        row.emplace_back(x, 3);
    const ClusterSets expected{cellSet(g, row)};
    const Position a = d.marks.at('A');
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        RoadMap roadMap = roadMapAt({a});
        auto detector = createFrontierDetector(m, craftedOptions());
        const FrontierResult r = detector->detect(d.grid, roadMap, a);
        EXPECT_EQ(clusterSets(r, g), expected);
        ASSERT_EQ(r.clusters.size(), 1u);
        EXPECT_EQ(r.clusters[0].size(), 10u);
        EXPECT_EQ(r.cellCount(), 10u);
        EXPECT_EQ(r.linearCells(g), expected[0]);
        EXPECT_NEAR(r.clusters[0].centroid.x(), 0.6, 1e-12);
        EXPECT_NEAR(r.clusters[0].centroid.y(), 0.35, 1e-12);
        EXPECT_EQ(r.stats.frontierCells, 10u);
        EXPECT_GT(r.stats.cellsVisited, 0u);
        EXPECT_GE(r.stats.time, 0.0);
        if (m == FrontierMethod::Srm || m == FrontierMethod::SrmUnpruned)
        {
            EXPECT_EQ(r.clusters[0].vertices, std::vector<std::size_t>{0});
            ASSERT_EQ(r.vertexGain.size(), 1u);
            EXPECT_EQ(r.vertexGain[0], 10.0);
            EXPECT_EQ(roadMap.vertex(0).informationGain, 10.0);
            EXPECT_TRUE(roadMap.vertex(0).open);
            EXPECT_EQ(r.stats.verticesChecked, 1u);
            EXPECT_EQ(r.stats.verticesClosed, 0u);
        }
        else
        {
            EXPECT_TRUE(r.clusters[0].vertices.empty());
            EXPECT_TRUE(r.vertexGain.empty());
            EXPECT_EQ(roadMap.vertex(0).informationGain, 0.0);
        }
    }
    // The naive scan visits every cell once, plus the flood fill's neighbour reads.
    RoadMap empty;
    EXPECT_GE(NaiveFrontierDetector(craftedOptions()).detect(d.grid, empty, a).stats.cellsVisited, g.cellCount());
}

TEST(FrontierDetector, TwoClusters)
{
    const Drawn d = draw({"##???#######",  //
                          "#..........#",  //
                          "#..........?",  //
                          "#....A.....?",  //
                          "#..........#",  //
                          "############"});
    const GridGeometry &g = d.grid.geometry();
    const ClusterSets expected = sorted({cellSet(g, {{2, 4}, {3, 4}, {4, 4}}), cellSet(g, {{10, 3}, {10, 2}})});
    const Position a = d.marks.at('A');
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        EXPECT_EQ(clusterSets(run(m, d.grid, roadMapAt({a}), a, craftedOptions()), g), expected);
    }
    // Minimum cluster size 3: the two-cell cluster is dropped (and gives no gain), the vertex stays open.
    FrontierOptions o = craftedOptions();
    o.minClusterSize = 3;
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        RoadMap roadMap = roadMapAt({a});
        const FrontierResult r = run(m, d.grid, roadMap, a, o);
        EXPECT_EQ(clusterSets(r, g), ClusterSets{cellSet(g, {{2, 4}, {3, 4}, {4, 4}})});
        EXPECT_EQ(r.stats.clustersDiscarded, 1u);
        EXPECT_EQ(r.stats.frontierCells, 5u);
        if (m == FrontierMethod::Srm || m == FrontierMethod::SrmUnpruned)
        {
            EXPECT_EQ(r.vertexGain[0], 3.0);
        }
    }
    // A vertex seeing only clusters below the minimum size is closed (gain 0) ...
    o.minClusterSize = 4;
    Drawn e = d;
    RoadMap roadMap = roadMapAt({a});
    SrmFrontierDetector srmDetector(o);
    FrontierResult r = srmDetector.detect(e.grid, roadMap, a);
    EXPECT_TRUE(r.clusters.empty());
    EXPECT_EQ(r.stats.clustersDiscarded, 2u);
    EXPECT_EQ(r.vertexGain[0], 0.0);
    EXPECT_FALSE(roadMap.vertex(0).open);
    // ... and re-opens when one of them grows to the minimum size: the wall cell next to the top opening becomes
    // Unknown, which makes (5, 4) a frontier cell too.
    setState(e.grid, Index(5, 5), CellState::Unknown);
    r = srmDetector.detect(e.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_TRUE(roadMap.vertex(0).open);
    EXPECT_EQ(clusterSets(r, e.grid.geometry()),
              ClusterSets{cellSet(e.grid.geometry(), {{2, 4}, {3, 4}, {4, 4}, {5, 4}})});
    EXPECT_EQ(r.vertexGain[0], 4.0);
}

TEST(FrontierDetector, FrontierBehindAWall)
{
    // Room A (vertex/robot A) and room B (vertex B) joined by a door at the bottom of the middle wall; B has a
    // frontier on its right that A cannot see. The pocket at the bottom left is enclosed: unreachable.
    const Drawn d = draw({"################",  //
                          "#......#.......?",  //
                          "#......#.......?",  //
                          "#..A...#.......#",  //
                          "#......#...B...#",  //
                          "#......#.......#",  //
                          "#..............#",  //
                          "################",  //
                          "#?.#############"});
    const GridGeometry &g = d.grid.geometry();
    const CellSet inB = cellSet(g, {{14, 7}, {14, 6}});
    const CellSet pocket = cellSet(g, {{2, 0}});
    const Position a = d.marks.at('A'), b = d.marks.at('B');
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 8.0;  // the whole map is within scope: only the walls hide B's frontier

    // SRM with only A: its rays are blocked, so nothing is found and A is closed.
    {
        RoadMap roadMap = roadMapAt({a});
        SrmFrontierDetector srmDetector(o);
        const FrontierResult r = srmDetector.detect(d.grid, roadMap, a);
        EXPECT_TRUE(r.clusters.empty());
        EXPECT_FALSE(roadMap.vertex(0).open);
        EXPECT_EQ(r.stats.verticesClosed, 1u);
        EXPECT_EQ(r.stats.frontierCells, 0u);
        // Closed: skipped at the next call.
        const FrontierResult again = srmDetector.detect(d.grid, roadMap, a);
        EXPECT_EQ(again.stats.verticesChecked, 0u);
        EXPECT_EQ(again.stats.cellsVisited, 0u);
        EXPECT_EQ(run(FrontierMethod::SrmUnpruned, d.grid, roadMapAt({a}), a, o).clusters.size(), 0u);
    }
    // WFD from A reaches B through the door; the naive scan also finds the enclosed pocket.
    EXPECT_EQ(clusterSets(run(FrontierMethod::Wavefront, d.grid, RoadMap(), a, o), g), ClusterSets{inB});
    EXPECT_EQ(clusterSets(run(FrontierMethod::Naive, d.grid, RoadMap(), a, o), g), sorted({inB, pocket}));
    // With a vertex in B, SRM finds B's frontier (seen by B only); A is closed, B stays open.
    for (const FrontierMethod m : {FrontierMethod::Srm, FrontierMethod::SrmUnpruned})
    {
        SCOPED_TRACE(srm::toString(m));
        RoadMap roadMap = roadMapAt({a, b});
        const FrontierResult r = createFrontierDetector(m, o)->detect(d.grid, roadMap, a);
        EXPECT_EQ(clusterSets(r, g), ClusterSets{inB});
        EXPECT_EQ(r.clusters[0].vertices, std::vector<std::size_t>{1});
        EXPECT_EQ(r.vertexGain, (std::vector<double>{0.0, 2.0}));
        EXPECT_EQ(roadMap.vertex(0).open, m == FrontierMethod::SrmUnpruned);  // unpruned leaves the flags alone
        EXPECT_TRUE(roadMap.vertex(1).open);
    }
}

TEST(FrontierDetector, FrontierCellsTouchingTheMapBorder)
{
    // No walls: the map border is no frontier; only the unknown corner cell makes two frontier cells, both on
    // the border, diagonal to each other.
    const Drawn d = draw({"?.....",  //
                          "......",  //
                          "..A...",  //
                          "......",  //
                          "......"});
    const GridGeometry &g = d.grid.geometry();
    const Position a = d.marks.at('A');
    FrontierOptions o = craftedOptions();
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        o.frontierConnectivity = Connectivity::Four;
        o.clusterConnectivity = Connectivity::Eight;
        EXPECT_EQ(clusterSets(run(m, d.grid, roadMapAt({a}), a, o), g), ClusterSets{cellSet(g, {{1, 4}, {0, 3}})});
        o.clusterConnectivity = Connectivity::Four;
        EXPECT_EQ(clusterSets(run(m, d.grid, roadMapAt({a}), a, o), g),
                  sorted({cellSet(g, {{1, 4}}), cellSet(g, {{0, 3}})}));
        o.frontierConnectivity = Connectivity::Eight;  // the diagonal neighbour joins, and links the two
        EXPECT_EQ(clusterSets(run(m, d.grid, roadMapAt({a}), a, o), g),
                  ClusterSets{cellSet(g, {{1, 4}, {0, 3}, {1, 3}})});
    }
    // A frontier along a whole border row, from corner to corner.
    const Drawn e = draw({"??????",  //
                          "......",  //
                          "..A..."});
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        const FrontierResult r = run(m, e.grid, roadMapAt({e.marks.at('A')}), e.marks.at('A'), craftedOptions());
        EXPECT_EQ(clusterSets(r, e.grid.geometry()),
                  ClusterSets{cellSet(e.grid.geometry(), {{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}})});
    }
}

TEST(FrontierDetector, NoFrontier)
{
    const Drawn closedRoom = draw({"######",  //
                                   "#....#",  //
                                   "#.A..#",  //
                                   "######"});
    const Drawn allFree = draw({"....",  //
                                ".A..",  //
                                "...."});
    const Drawn allUnknown = draw({"????",  //
                                   "????"});
    const Position unknownCell(0.15, 0.05);
    for (const FrontierMethod m : allMethods)
    {
        SCOPED_TRACE(srm::toString(m));
        for (const Drawn *d : {&closedRoom, &allFree})
        {
            RoadMap roadMap = roadMapAt({d->marks.at('A')});
            const FrontierResult r = run(m, d->grid, roadMap, d->marks.at('A'), craftedOptions());
            EXPECT_TRUE(r.clusters.empty());
            EXPECT_EQ(r.stats.frontierCells, 0u);
        }
        RoadMap roadMap = roadMapAt({unknownCell});
        EXPECT_TRUE(run(m, allUnknown.grid, roadMap, unknownCell, craftedOptions()).clusters.empty());
    }
    // The SRM detector closes the vertex; a vertex in unknown space or outside the grid sees nothing either.
    RoadMap roadMap = roadMapAt({closedRoom.marks.at('A'), Position(-5.0, 0.0)});
    SrmFrontierDetector srmDetector(craftedOptions());
    const FrontierResult r = srmDetector.detect(closedRoom.grid, roadMap, Position(0.0, 0.0));
    EXPECT_EQ(r.stats.verticesClosed, 2u);
    EXPECT_FALSE(roadMap.vertex(0).open);
    EXPECT_FALSE(roadMap.vertex(1).open);
}

TEST(FrontierDetector, GainCountsTheFrontierCellsTheRaysReach)
{
    // A 30-cell frontier row; the vertex's scope (1 m = 10 cells) reaches only part of it: the cluster is whole,
    // the gain counts what the rays reach.
    std::vector<std::string> rows = {std::string(32, '?'), "#" + std::string(30, '.') + "#",
                                     "#" + std::string(30, '.') + "#", "#.A" + std::string(28, '.') + "#",
                                     std::string(32, '#')};
    const Drawn d = draw(rows);
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 1.0;
    const Position a = d.marks.at('A');
    RoadMap roadMap = roadMapAt({a});
    const FrontierResult r = run(FrontierMethod::Srm, d.grid, roadMap, a, o);
    ASSERT_EQ(r.clusters.size(), 1u);
    EXPECT_EQ(r.clusters[0].size(), 30u);
    std::size_t visible = 0;
    for (const Index &c : SrmFrontierDetector::scopeCells(d.grid, a, o))
        visible += d.grid.isFrontier(c) ? 1 : 0;
    EXPECT_EQ(r.vertexGain[0], static_cast<double>(visible));
    EXPECT_EQ(r.vertexGain[0], static_cast<double>(bruteVisibleFrontier(d.grid, a, o).size()));
    EXPECT_GT(visible, 5u);
    EXPECT_LT(visible, 15u);
    // Fewer rays than the automatic count can miss cells: the gain may only drop.
    o.rays = 8;
    EXPECT_LE(run(FrontierMethod::Srm, d.grid, roadMapAt({a}), a, o).vertexGain[0], static_cast<double>(visible));
}

TEST(WavefrontFrontierDetector, RobotCell)
{
    const Drawn d = draw({"????????",  //
                          "????????",  //
                          "#......#",  //
                          "#......#",  //
                          "###R####"});
    const GridGeometry &g = d.grid.geometry();
    WavefrontFrontierDetector wfd(craftedOptions());
    RoadMap roadMap;
    const ClusterSets expected{cellSet(g, {{1, 2}, {2, 2}, {3, 2}, {4, 2}, {5, 2}, {6, 2}})};
    EXPECT_EQ(clusterSets(wfd.detect(d.grid, roadMap, d.marks.at('R')), g), expected);
    // Robot on a wall cell next to free space: the search starts from the free cells around it.
    EXPECT_EQ(clusterSets(wfd.detect(d.grid, roadMap, g.cellCenter(Index(2, 0))), g), expected);
    // Robot in unknown space with no free cell around: nothing.
    EXPECT_TRUE(wfd.detect(d.grid, roadMap, g.cellCenter(Index(0, 4))).clusters.empty());
    expectThrowContaining<srm::InvalidArgument>([&] { wfd.detect(d.grid, roadMap, Position(-0.5, 0.1)); },
                                                {"robot", "-0.5", "outside the grid"});
    expectThrowContaining<srm::InvalidArgument>([&] { wfd.detect(d.grid, roadMap, Position(std::nan(""), 0.1)); },
                                                {"robot", "nan"});
}

// ------------------------------------------------------------------------------------------------ re-opening

TEST(SrmFrontierDetector, ReopensWhenACellInScopeBecomesUnknownOrFree)
{
    std::vector<std::string> rows = {std::string(60, '#'), "#" + std::string(58, '.') + "#",
                                     "#...A" + std::string(54, '.') + "#", "#" + std::string(58, '.') + "#",
                                     std::string(60, '#')};
    Drawn d = draw(rows);
    const Position a = d.marks.at('A');
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 1.0;
    RoadMap roadMap = roadMapAt({a});
    SrmFrontierDetector srmDetector(o);
    FrontierResult r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesClosed, 1u);
    EXPECT_EQ(r.stats.verticesReopened, 0u);

    // A change far away (beyond scope + margin + one block) re-opens nothing; the naive scan finds it.
    setState(d.grid, Index(50, 2), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.changedCells, 1u);
    EXPECT_EQ(r.stats.verticesReopened, 0u);
    EXPECT_EQ(r.stats.verticesChecked, 0u);
    EXPECT_TRUE(r.clusters.empty());
    EXPECT_EQ(run(FrontierMethod::Naive, d.grid, RoadMap(), a, o).clusters.size(), 1u);

    // A cell near A turning Occupied cannot make a frontier appear: nothing re-opens.
    setState(d.grid, Index(6, 3), CellState::Occupied);
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.changedCells, 0u);
    EXPECT_EQ(r.stats.verticesReopened, 0u);
    EXPECT_FALSE(roadMap.vertex(0).open);

    // A cell near A turning Unknown: A re-opens and finds the frontier around it.
    setState(d.grid, Index(7, 2), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_EQ(r.stats.verticesChecked, 1u);
    EXPECT_TRUE(roadMap.vertex(0).open);
    EXPECT_EQ(clusterSets(r, d.grid.geometry()),
              ClusterSets{cellSet(d.grid.geometry(), {{6, 2}, {8, 2}, {7, 1}, {7, 3}})});
    // Known again: A closes at the next call.
    setState(d.grid, Index(7, 2), CellState::Free);
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesClosed, 1u);
    EXPECT_FALSE(roadMap.vertex(0).open);

    // reset(): the next call re-opens every closed vertex.
    srmDetector.reset();
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_EQ(r.stats.verticesClosed, 1u);
}

TEST(SrmFrontierDetector, ReopensWhenAWallOpensTheViewOfAFrontier)
{
    Drawn d = draw({"##############",  //
                    "#....#.......?",  //
                    "#.A..#.......?",  //
                    "#....#.......?",  //
                    "##############"});
    const GridGeometry &g = d.grid.geometry();
    const Position a = d.marks.at('A');
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 1.5;
    RoadMap roadMap = roadMapAt({a});
    SrmFrontierDetector srmDetector(o);
    EXPECT_TRUE(srmDetector.detect(d.grid, roadMap, a).clusters.empty());
    EXPECT_FALSE(roadMap.vertex(0).open);
    // A cell behind the wall turning Unknown, well within A's scope but out of its view (and two blocks of the
    // watch set away from the wall cells that stop A's rays): A stays closed.
    setState(d.grid, Index(9, 2), CellState::Unknown);
    FrontierResult behind = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(behind.stats.changedCells, 1u);
    EXPECT_EQ(behind.stats.verticesReopened, 0u);
    EXPECT_FALSE(roadMap.vertex(0).open);
    setState(d.grid, Index(9, 2), CellState::Free);
    EXPECT_EQ(srmDetector.detect(d.grid, roadMap, a).stats.verticesReopened, 0u);
    setState(d.grid, Index(5, 2), CellState::Free);  // Occupied -> Free: a door in the wall
    const FrontierResult r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_TRUE(roadMap.vertex(0).open);
    EXPECT_EQ(clusterSets(r, g), ClusterSets{cellSet(g, {{12, 1}, {12, 2}, {12, 3}})});
}

TEST(SrmFrontierDetector, NotifiedPolicyReopensOnlyOnNotice)
{
    std::vector<std::string> rows = {std::string(40, '#'), "#" + std::string(38, '.') + "#",
                                     "#...A" + std::string(34, '.') + "#", "#" + std::string(38, '.') + "#",
                                     std::string(40, '#')};
    Drawn d = draw(rows);
    const Position a = d.marks.at('A');
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 1.0;
    o.reopen = ReopenPolicy::Notified;
    RoadMap roadMap = roadMapAt({a});
    SrmFrontierDetector srmDetector(o);
    srmDetector.notifyChanged(Index(0, 0), Index(100, 100));  // before the first call: harmless
    EXPECT_EQ(srmDetector.detect(d.grid, roadMap, a).stats.verticesClosed, 1u);
    setState(d.grid, Index(7, 2), CellState::Unknown);
    FrontierResult r = srmDetector.detect(d.grid, roadMap, a);  // not told: stays closed
    EXPECT_EQ(r.stats.verticesReopened, 0u);
    EXPECT_TRUE(r.clusters.empty());
    srmDetector.notifyChanged(Index(36, 0), Index(38, 4));  // a change elsewhere
    EXPECT_EQ(srmDetector.detect(d.grid, roadMap, a).stats.verticesReopened, 0u);
    srmDetector.notifyChanged(Index(5, -3), Index(3, 1));  // an empty box
    EXPECT_EQ(srmDetector.detect(d.grid, roadMap, a).stats.verticesReopened, 0u);
    srmDetector.notifyChanged(Index(7, 2), Index(7, 2));
    r = srmDetector.detect(d.grid, roadMap, a);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_EQ(r.clusters.size(), 1u);
    EXPECT_EQ(r.stats.changedCells, 0u);  // the grid is not diffed
}

TEST(SrmFrontierDetector, SkipsVerticesWithoutAReportedFrontierInScopeAndRechecksThem)
{
    // A corridor 12 m long; vertex A near the left end, B in the middle, C near the right end, which is Unknown.
    std::vector<std::string> rows = {std::string(120, '#'), std::string(119, '.') + "?",
                                     "#....A" + std::string(54, '.') + "B" + std::string(49, '.') + "C" +
                                         std::string(8, '.') + "?",
                                     std::string(119, '.') + "?", std::string(120, '#')};
    rows[1][0] = rows[3][0] = '#';
    Drawn d = draw(rows);
    const GridGeometry &g = d.grid.geometry();
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 1.0;
    o.minClusterSize = 3;
    const Position a = d.marks.at('A'), b = d.marks.at('B'), c = d.marks.at('C');
    RoadMap roadMap = roadMapAt({a, b, c});
    SrmFrontierDetector srmDetector(o);

    // After every call, by brute force: a vertex is open exactly when its rays reach a reported cluster, and its
    // gain counts the cells of reported clusters they reach.
    auto check = [&](const FrontierResult &r)
    {
        const ClusterSets reported = atLeast(bruteClusters(d.grid, o), o.minClusterSize);
        EXPECT_EQ(clusterSets(r, g), reported);
        for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
        {
            std::size_t gain = 0;
            for (const std::size_t i : bruteVisibleFrontier(d.grid, roadMap.vertex(v).position, o))
                for (const auto &cluster : reported)
                    gain += std::binary_search(cluster.begin(), cluster.end(), i) ? 1 : 0;
            EXPECT_EQ(r.vertexGain[v], static_cast<double>(gain)) << "vertex " << v;
            EXPECT_EQ(roadMap.vertex(v).open, gain > 0) << "vertex " << v;
        }
    };

    // A and B have no frontier cell within scopeRadius: closed without a ray cast; only C is cast.
    FrontierResult r = srmDetector.detect(d.grid, roadMap, c);
    check(r);
    EXPECT_EQ(r.stats.verticesChecked, 1u);
    EXPECT_EQ(r.stats.verticesClosed, 2u);
    EXPECT_TRUE(roadMap.vertex(2).open);

    // Top-wall cells within A's scope turn Unknown: the frontier cells below them, a cluster below the minimum
    // size, give A nothing to see: A is not re-checked.
    setState(d.grid, Index(14, 4), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, c);
    check(r);
    EXPECT_EQ(r.stats.verticesChecked, 0u);
    setState(d.grid, Index(15, 4), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, c);
    check(r);
    EXPECT_EQ(r.stats.verticesChecked, 0u);
    EXPECT_FALSE(roadMap.vertex(0).open);

    // The cluster grows outside A's scope (cells (16..22, 3) are more than 1 m from A) to the minimum size: A is
    // re-checked (a reported cluster with a new cell has a cell within its scope), sees (14, 3) and (15, 3), and
    // re-opens; B, far from it, is not re-checked.
    for (int x = 16; x <= 22; ++x)
        setState(d.grid, Index(x, 4), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, c);
    check(r);
    EXPECT_EQ(r.stats.verticesChecked, 1u);
    EXPECT_EQ(r.stats.verticesRechecked, 1u);
    EXPECT_EQ(r.stats.verticesReopened, 1u);
    EXPECT_TRUE(roadMap.vertex(0).open);
    EXPECT_EQ(r.vertexGain[0], 2.0);
    EXPECT_FALSE(roadMap.vertex(1).open);

    // The wall closes again: A has no frontier within scope any more and is closed without casting.
    for (int x = 14; x <= 22; ++x)
        setState(d.grid, Index(x, 4), CellState::Occupied);
    r = srmDetector.detect(d.grid, roadMap, c);
    check(r);
    EXPECT_EQ(r.stats.verticesClosed, 1u);
    EXPECT_FALSE(roadMap.vertex(0).open);

    // Unpruned, every vertex is cast, and the answers agree.
    RoadMap copy = roadMap;
    FrontierOptions unpruned = o;
    unpruned.pruning = false;
    const FrontierResult u = SrmFrontierDetector(unpruned).detect(d.grid, copy, c);
    EXPECT_EQ(u.stats.verticesChecked, 3u);
    EXPECT_EQ(u.vertexGain, r.vertexGain);
    EXPECT_EQ(clusterSets(u, g), clusterSets(r, g));
}

// ------------------------------------------------------------------------------------------------ random maps

namespace
{
    /** Ground truth: a rectangle of rooms: border walls, random wall segments with doors, random boxes. */
    std::vector<char> randomWorld(const GridGeometry &g, std::mt19937 &rng)
    {
        std::vector<char> wall(g.cellCount(), 0);
        auto set = [&](int x, int y)
        {
            if (g.contains(Index(x, y)))
                wall[g.linear(Index(x, y))] = 1;
        };
        for (int x = 0; x < g.width; ++x)
        {
            set(x, 0);
            set(x, g.height - 1);
        }
        for (int y = 0; y < g.height; ++y)
        {
            set(0, y);
            set(g.width - 1, y);
        }
        std::uniform_int_distribution<int> ux(1, g.width - 2), uy(1, g.height - 2), len(8, 40), door(4, 8);
        for (int k = 0; k < 6; ++k)
        {
            const bool vertical = k % 2 == 0;
            const int x0 = ux(rng), y0 = uy(rng), l = len(rng), gap = std::uniform_int_distribution<int>(0, l)(rng);
            const int doorWidth = door(rng);
            for (int s = 0; s < l; ++s)
                if (s < gap || s >= gap + doorWidth)
                    vertical ? set(x0, y0 + s) : set(x0 + s, y0);
        }
        for (int k = 0; k < 5; ++k)
        {
            const int x0 = ux(rng), y0 = uy(rng), w = std::uniform_int_distribution<int>(1, 5)(rng),
                      h = std::uniform_int_distribution<int>(1, 5)(rng);
            for (int y = y0; y < y0 + h; ++y)
                for (int x = x0; x < x0 + w; ++x)
                    set(x, y);
        }
        return wall;
    }

    /** A scan of the ground truth from \a origin: exact ranges to the first wall cell. */
    LaserScan simulateScan(const GridGeometry &g, const std::vector<char> &wall, const Position &origin,
                           double maxRange, int beams)
    {
        LaserScan scan;
        scan.pose.x = origin.x();
        scan.pose.y = origin.y();
        scan.angleMin = 0.0;
        scan.angleIncrement = 2.0 * M_PI / beams;
        scan.maxRange = maxRange;
        for (int b = 0; b < beams; ++b)
        {
            const double a = scan.beamAngle(static_cast<std::size_t>(b));
            double range = std::numeric_limits<double>::infinity();
            srm::traverseSegment(g, origin, origin + maxRange * Position(std::cos(a), std::sin(a)),
                                 [&](const Index &c, double tEnter, double)
                                 {
                                     if (wall[g.linear(c)] == 0)
                                         return true;
                                     range = tEnter * maxRange;
                                     return false;
                                 });
            scan.ranges.push_back(range);
        }
        return scan;
    }

    std::vector<std::size_t> cellsIn(const OccupancyGrid &grid, CellState s)
    {
        std::vector<std::size_t> out;
        for (std::size_t i = 0; i < grid.geometry().cellCount(); ++i)
            if (grid.state(i) == s)
                out.push_back(i);
        return out;
    }

    struct RandomRunTotals
    {
        std::size_t closed{0}, reopened{0}, rechecked{0}, checkedPruned{0}, checkedUnpruned{0}, srmClusters{0},
            rounds{0}, missedByNever{0};
    };

    /** Rounds of scans, new vertices and random cell changes on a random world; after each round, every detector
        is run and checked against brute force. */
    void randomRounds(unsigned seed, ReopenPolicy policy, RandomRunTotals &totals)
    {
        SCOPED_TRACE("seed " + std::to_string(seed));
        std::mt19937 rng(seed);
        GridGeometry g;
        g.resolution = 0.1;
        g.width = 100;
        g.height = 80;
        const std::vector<char> wall = randomWorld(g, rng);
        OccupancyGrid grid(g);
        RoadMap roadMap;
        FrontierOptions o;
        o.minClusterSize = 3;
        o.scopeRadius = 2.0;
        o.reopen = policy;
        SrmFrontierDetector pruned(o);
        FrontierOptions unprunedOptions = o;
        unprunedOptions.pruning = false;
        SrmFrontierDetector unpruned(unprunedOptions);
        NaiveFrontierDetector naive(o);
        WavefrontFrontierDetector wfd(o);

        std::vector<std::size_t> gtFree;
        for (std::size_t i = 0; i < g.cellCount(); ++i)
            if (wall[i] == 0)
                gtFree.push_back(i);
        auto pick = [&](const std::vector<std::size_t> &v)
        { return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]; };
        std::uniform_real_distribution<double> jitter(-0.45, 0.45), unit(0.0, 1.0);
        auto inCell = [&](std::size_t i) -> Position
        { return g.cellCenter(g.fromLinear(i)) + g.resolution * Position(jitter(rng), jitter(rng)); };
        Position robot = g.cellCenter(g.fromLinear(pick(gtFree)));
        std::vector<CellState> before(g.cellCount(), CellState::Unknown);

        // Known free cells, free in the ground truth, within \a radius of \a p (all of them when none is).
        auto freeNear = [&](const Position &p, double radius)
        {
            std::vector<std::size_t> near, any;
            for (std::size_t i = 0; i < g.cellCount(); ++i)
                if (grid.state(i) == CellState::Free && wall[i] == 0)
                {
                    any.push_back(i);
                    if ((g.cellCenter(g.fromLinear(i)) - p).norm() <= radius)
                        near.push_back(i);
                }
            return near.empty() ? any : near;
        };

        for (int round = 0; round < 12; ++round)
        {
            SCOPED_TRACE("round " + std::to_string(round));
            for (std::size_t i = 0; i < g.cellCount(); ++i)
                before[i] = grid.state(i);
            // The robot walks through known free space, scanning, and the road map grows around it.
            const int scans = std::uniform_int_distribution<int>(1, 3)(rng);
            for (int s = 0; s < scans; ++s)
            {
                if (round > 0 || s > 0)
                {
                    const auto candidates = freeNear(robot, 1.5);
                    if (!candidates.empty())
                        robot = inCell(pick(candidates));
                }
                grid.integrateScan(simulateScan(g, wall, robot, 3.0, 240));
                const auto near = freeNear(robot, 2.5);
                const int added = std::uniform_int_distribution<int>(1, 3)(rng);
                for (int k = 0; k < added && !near.empty(); ++k)
                    roadMap.addVertex(inCell(pick(near)));
            }
            if (unit(rng) < 0.3)
                roadMap.addVertex(inCell(pick(gtFree)));  // anywhere, possibly in unknown space
            // Random changes: patches turned Unknown, Free or Occupied (as a moving obstacle or noise would), half
            // of them at a vertex, so that closed vertices see their scope change.
            const int patches = std::uniform_int_distribution<int>(0, 2)(rng);
            for (int k = 0; k < patches; ++k)
            {
                Index c = g.fromLinear(pick(gtFree));
                if (unit(rng) < 0.5 && roadMap.vertexCount() > 0)
                {
                    const auto v = std::uniform_int_distribution<std::size_t>(0, roadMap.vertexCount() - 1)(rng);
                    const Position q =
                        roadMap.vertex(v).position + Position(2.0 * unit(rng) - 1.0, 2.0 * unit(rng) - 1.0);
                    c = g.worldToCell(q).value_or(c);
                }
                const double u = unit(rng);
                const CellState s = u < 0.4 ? CellState::Unknown : (u < 0.7 ? CellState::Free : CellState::Occupied);
                const int size = std::uniform_int_distribution<int>(0, 2)(rng);
                for (int y = c.y() - size; y <= c.y() + size; ++y)
                    for (int x = c.x() - size; x <= c.x() + size; ++x)
                        if (g.contains(Index(x, y)))
                            setState(grid, Index(x, y), s);
            }
            const auto freeCells = cellsIn(grid, CellState::Free);
            if (policy == ReopenPolicy::Notified)
            {
                // Every change, as ScanUpdate::changedCells reports them (cells turning Occupied included: they
                // shorten the rays of open vertices and so change their gains).
                Index lo(g.width, g.height), hi(-1, -1);
                for (std::size_t i = 0; i < g.cellCount(); ++i)
                    if (grid.state(i) != before[i])
                    {
                        lo = lo.min(g.fromLinear(i));
                        hi = hi.max(g.fromLinear(i));
                    }
                pruned.notifyChanged(lo, hi);
            }
            // The robot's position for WFD: a free cell (its last scan origin may have been overwritten).
            if (grid.state(*g.worldToCell(robot)) != CellState::Free && !freeCells.empty())
                robot = inCell(pick(freeCells));

            const FrontierResult rp = pruned.detect(grid, roadMap, robot);
            std::vector<bool> openAfterPruned;
            for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                openAfterPruned.push_back(roadMap.vertex(v).open);
            const FrontierResult ru = unpruned.detect(grid, roadMap, robot);
            const FrontierResult rn = naive.detect(grid, roadMap, robot);
            const FrontierResult rw = wfd.detect(grid, roadMap, robot);
            totals.closed += rp.stats.verticesClosed;
            totals.reopened += rp.stats.verticesReopened;
            totals.rechecked += rp.stats.verticesRechecked;
            totals.checkedPruned += rp.stats.verticesChecked;
            totals.checkedUnpruned += ru.stats.verticesChecked;
            totals.srmClusters += rp.clusters.size();
            ++totals.rounds;
            EXPECT_EQ(ru.stats.verticesChecked, roadMap.vertexCount());
            for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                EXPECT_EQ(roadMap.vertex(v).open, openAfterPruned[v]) << "the unpruned detector changed a flag";

            // Naive = every cluster of the map of at least the minimum size.
            const ClusterSets all = bruteClusters(grid, o);
            const ClusterSets naiveSets = clusterSets(rn, g);
            EXPECT_EQ(naiveSets, atLeast(all, o.minClusterSize));

            // Per vertex, by brute force: the frontier cells its rays reach.
            std::vector<char> frontierMap(g.cellCount(), 0);
            for (std::size_t i = 0; i < g.cellCount(); ++i)
                frontierMap[i] = grid.isFrontier(g.fromLinear(i), o.frontierConnectivity) ? 1 : 0;
            const ClusterSets reported = atLeast(all, o.minClusterSize);
            std::vector<CellSet> visible(roadMap.vertexCount());
            CellSet visibleAny;
            for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
            {
                visible[v] = bruteVisibleFrontier(grid, roadMap.vertex(v).position, o, &frontierMap);
                // Pruning never closes a vertex that sees a frontier (a cell of a cluster of at least the minimum
                // size); and with TrackGrid, a vertex that sees none is closed after the call.
                bool seesReported = false;
                for (const std::size_t i : visible[v])
                    for (const auto &c : reported)
                        seesReported = seesReported || std::binary_search(c.begin(), c.end(), i);
                if (seesReported && policy != ReopenPolicy::Never)
                {
                    EXPECT_TRUE(openAfterPruned[v])
                        << "vertex " << v << " closed with " << visible[v].size() << " visible frontier cells";
                }
                else if (policy == ReopenPolicy::TrackGrid)
                {
                    EXPECT_FALSE(openAfterPruned[v]) << "vertex " << v;
                }
                visibleAny.insert(visibleAny.end(), visible[v].begin(), visible[v].end());
            }
            std::sort(visibleAny.begin(), visibleAny.end());

            // SRM = the naive clusters that some vertex sees, with or without pruning.
            ClusterSets seen;
            for (const auto &c : naiveSets)
                if (intersects(c, visibleAny))
                    seen.push_back(c);
            const ClusterSets prunedSets = clusterSets(rp, g);
            if (policy == ReopenPolicy::Never)
            {
                // Closed for good: some frontiers may go unseen, but what is found is right.
                EXPECT_EQ(rp.stats.verticesReopened, 0u);
                for (const auto &c : prunedSets)
                    EXPECT_TRUE(std::binary_search(seen.begin(), seen.end(), c));
                for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                {
                    std::size_t gain = 0;
                    for (const auto &c : naiveSets)
                        for (const std::size_t i : visible[v])
                            gain += std::binary_search(c.begin(), c.end(), i) ? 1 : 0;
                    EXPECT_EQ(rp.vertexGain[v], openAfterPruned[v] ? static_cast<double>(gain) : 0.0);
                }
                totals.missedByNever += seen.size() - prunedSets.size();
            }
            else
                EXPECT_EQ(prunedSets, seen);
            EXPECT_EQ(clusterSets(ru, g), seen);
            for (const FrontierCluster &c : rp.clusters)
                for (const Index &cell : c.cells)
                    EXPECT_TRUE(grid.isFrontier(cell, o.frontierConnectivity));

            // Cluster vertices and gains, by brute force; pruned and unpruned agree.
            for (const FrontierResult *r : {&rp, &ru})
            {
                if (r == &rp && policy == ReopenPolicy::Never)
                    continue;
                ASSERT_EQ(r->vertexGain.size(), roadMap.vertexCount());
                for (const FrontierCluster &c : r->clusters)
                {
                    CellSet cells;
                    for (const Index &i : c.cells)
                        cells.push_back(g.linear(i));
                    std::sort(cells.begin(), cells.end());
                    std::vector<std::size_t> expected;
                    for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                        if (intersects(cells, visible[v]))
                            expected.push_back(v);
                    EXPECT_EQ(c.vertices, expected);
                }
                for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                {
                    std::size_t gain = 0;
                    for (const auto &c : naiveSets)
                        for (const std::size_t i : visible[v])
                            gain += std::binary_search(c.begin(), c.end(), i) ? 1 : 0;
                    EXPECT_EQ(r->vertexGain[v], static_cast<double>(gain)) << "vertex " << v;
                    EXPECT_EQ(roadMap.vertex(v).informationGain, r->vertexGain[v]);
                }
            }

            // WFD = the naive clusters with a cell in the robot's free component.
            const std::vector<char> reachable = bruteReachable(grid, robot);
            ClusterSets reached;
            for (const auto &c : naiveSets)
                if (std::any_of(c.begin(), c.end(), [&](std::size_t i) { return reachable[i] != 0; }))
                    reached.push_back(c);
            EXPECT_EQ(clusterSets(rw, g), reached);
        }
    }
}  // namespace

TEST(SrmFrontierDetector, PruningMatchesBruteForceOnChangingRandomMaps)
{
    RandomRunTotals totals;
    for (unsigned seed = 1; seed <= 4; ++seed)
        randomRounds(seed, ReopenPolicy::TrackGrid, totals);
    std::printf("[ totals   ] closed %zu rechecked %zu reopened %zu checked pruned %zu unpruned %zu clusters %zu\n",
                totals.closed, totals.rechecked, totals.reopened, totals.checkedPruned, totals.checkedUnpruned,
                totals.srmClusters);
    // The rounds exercised closing, re-checking (most re-checks keep the vertex closed), re-opening and pruning.
    EXPECT_GT(totals.rechecked, totals.reopened);
    EXPECT_GT(totals.closed, 50u);
    EXPECT_GT(totals.reopened, 10u);
    EXPECT_GT(totals.srmClusters, 20u);
    // Pruning saves work: this scenario is small and dense in frontiers (most checked vertices do see one), so the
    // saving is modest here; the tour benchmark measures it on the test maps.
    EXPECT_LT(totals.checkedPruned * 10, totals.checkedUnpruned * 8);
    EXPECT_LT(totals.reopened, totals.closed);
}

TEST(SrmFrontierDetector, NotifiedPolicyMatchesBruteForceWhenToldEveryChange)
{
    RandomRunTotals totals;
    for (unsigned seed = 11; seed <= 12; ++seed)
        randomRounds(seed, ReopenPolicy::Notified, totals);
    std::printf("[ totals   ] closed %zu reopened %zu checked pruned %zu unpruned %zu clusters %zu\n", totals.closed,
                totals.reopened, totals.checkedPruned, totals.checkedUnpruned, totals.srmClusters);
    EXPECT_GT(totals.closed, 30u);
    EXPECT_GT(totals.reopened, 5u);
}

TEST(SrmFrontierDetector, NeverReopenFindsOnlyTrueFrontiers)
{
    RandomRunTotals totals;
    for (unsigned seed = 21; seed <= 22; ++seed)
        randomRounds(seed, ReopenPolicy::Never, totals);
    std::printf("[ totals   ] closed %zu checked pruned %zu unpruned %zu clusters %zu, missed %zu\n", totals.closed,
                totals.checkedPruned, totals.checkedUnpruned, totals.srmClusters, totals.missedByNever);
    EXPECT_EQ(totals.reopened, 0u);
    EXPECT_GT(totals.closed, 20u);
}
