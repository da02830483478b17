/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::FrontierDetector, the interface common to the frontier detectors: options, factory, and the four detectors
// side by side on crafted grids (clusters, connectivity, the map border, the minimum size, vertex gains).

#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "unit/core/FrontierTestMaps.h"

namespace
{
    const std::vector<FrontierMethod> allMethods = {FrontierMethod::Srm, FrontierMethod::SrmUnpruned,
                                                    FrontierMethod::Wavefront, FrontierMethod::Naive};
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
