/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::SrmFrontierDetector on crafted grids: the ray count and what the rays reach, the re-opening of closed
// vertices (TrackGrid, Notified, reset()) and the scope test that skips vertices without a frontier in scope.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "unit/core/FrontierTestMaps.h"

// ------------------------------------------------------------------------------------------------ rays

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

TEST(SrmFrontierDetector, ChangesInTheMiddleOfTheRaysRecastOnlyWhatTheyTouch)
{
    // A corridor with A at its left end and unexplored space at its right end, 4 m away (inside the 5 m scope):
    // changes halfway along A's rays (a cell turning Occupied, then Free; a cell turning Unknown, then Free) are
    // followed by re-casting the rays through them only as far as the changed cells, the far part of each ray
    // being kept. What A sees stays what a fresh cast sees (clusters, cells, vertices, gain).
    const std::string free = "#" + std::string(44, '.') + std::string(15, '?');
    std::vector<std::string> rows = {std::string(60, '#'), free, free, "#..A" + free.substr(4), free, free,
                                     std::string(60, '#')};
    Drawn d = draw(rows);
    const GridGeometry &g = d.grid.geometry();
    const Position a = d.marks.at('A');
    FrontierOptions o = craftedOptions();
    o.scopeRadius = 5.0;
    RoadMap roadMap = roadMapAt({a});
    SrmFrontierDetector srmDetector(o);
    auto expectAsFresh = [&](const FrontierResult &r, const char *what) -> FrontierResult
    {
        const FrontierResult fresh = run(FrontierMethod::SrmUnpruned, d.grid, roadMap, a, o);
        EXPECT_EQ(clusterSets(r, g), clusterSets(fresh, g)) << what;
        EXPECT_EQ(r.vertexGain, fresh.vertexGain) << what;
        EXPECT_EQ(r.clusters.size(), fresh.clusters.size()) << what;
        for (std::size_t k = 0; k < std::min(r.clusters.size(), fresh.clusters.size()); ++k)
            EXPECT_EQ(r.clusters[k].vertices, fresh.clusters[k].vertices) << what;
        return fresh;
    };
    const FrontierResult first = srmDetector.detect(d.grid, roadMap, a);
    ASSERT_EQ(first.clusters.size(), 1u);
    const FrontierResult full = expectAsFresh(first, "first call");
    EXPECT_GT(first.vertexGain[0], 0.0);

    setState(d.grid, Index(20, 3), CellState::Occupied);
    FrontierResult r = srmDetector.detect(d.grid, roadMap, a);
    expectAsFresh(r, "a cell halfway turned Occupied");
    EXPECT_EQ(r.stats.verticesChecked, 1u);
    EXPECT_LT(r.vertexGain[0], first.vertexGain[0]);  // it hides part of the frontier
    // Only the rays through the changed cell's box are cast again, from one cell before it to one cell past it.
    EXPECT_LT(r.stats.cellsVisited * 4, full.stats.cellsVisited);

    setState(d.grid, Index(20, 3), CellState::Free);
    r = srmDetector.detect(d.grid, roadMap, a);
    expectAsFresh(r, "the cell Free again");
    EXPECT_EQ(r.vertexGain[0], first.vertexGain[0]);
    EXPECT_LT(r.stats.cellsVisited * 4, full.stats.cellsVisited);

    setState(d.grid, Index(25, 1), CellState::Unknown);
    r = srmDetector.detect(d.grid, roadMap, a);
    expectAsFresh(r, "a cell halfway turned Unknown");
    EXPECT_EQ(r.clusters.size(), 2u);

    setState(d.grid, Index(25, 1), CellState::Free);
    r = srmDetector.detect(d.grid, roadMap, a);
    expectAsFresh(r, "that cell Free again");
    EXPECT_EQ(r.vertexGain[0], first.vertexGain[0]);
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
