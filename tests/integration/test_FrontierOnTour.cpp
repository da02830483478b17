/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Frontier detection on the road map (Alg. 2) versus the naive full scan, on snapshots along the scripted tour of
// each of the four embedded maps at 0.05 m (every 10 % of the tour, default FrontierOptions: 8 m scope, clusters of
// at least 10 cells).
//
// One pruned SRM detector (ReopenPolicy::TrackGrid, the default) follows the tour on its own copy of the road map:
// at each snapshot the copy is refreshed from the recorder's road map (vertex ids are stable) and the open flags of
// the vertices it already had are carried over, so pruning works across snapshots as in an exploration. Also run,
// for comparison only (not asserted): SRM without pruning, SRM with ReopenPolicy::Never (the paper's rule, on its
// own road-map copy), and WFD from the robot's pose.
//
// Measures, cells and clusters (clusters: those of at least minClusterSize cells, which every detector reports):
//   precision = |SRM ∩ naive| / |SRM|, recall = |SRM ∩ naive| / |naive|.
// Asserted: precision == 100 % (cells and clusters), and recall >= 99 % of the cells of the *reachable* clusters.
//
// "Reachable from the road map" (the asserted set): a naive cluster that
//   (a) WFD finds from the robot's pose, i.e. it has a cell in the 4-connected Free component of the robot's cell
//       (frontiers seen through gaps the robot cannot pass, or islands left by range noise, are not reachable), and
//   (b) lies within scope of the road map: one of its cells has its centre within scopeRadius of some vertex
//       (Euclidean, RoadMap::nearest()).
// This is wider than what the vertices can *see* (Alg. 2 stops rays at Occupied and Unknown cells), so a miss
// behind a wall or around a corner counts against the recall. Every missed naive cluster is put in one kind:
//   - not-wfd:       not in the robot's Free component (not reachable by (a));
//   - beyond-scope:  reachable by (a) but no vertex within scopeRadius of any of its cells (not reachable by (b));
//   - occluded:      reachable, but SRM without pruning misses it too: no vertex has a line of sight (through Free
//                    cells, within the scope) to any of its cells: behind walls, behind unknown cells, or at the
//                    scope's rim between two rays;
//   - pruning:       SRM without pruning finds it and the pruned detector does not: a pruning bug, must be 0.
// The counts of every kind are printed and recorded (RecordProperty).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"

namespace ev = srm::evaluation;
using srm::FrontierResult;
using srm::Position;

namespace
{
    constexpr double resolution = 0.05;

    /** The road map \a truth with the open flags of \a previous carried over by vertex id. */
    srm::RoadMap refreshed(const srm::RoadMap &truth, const srm::RoadMap &previous)
    {
        srm::RoadMap copy = truth;
        const std::size_t n = std::min(previous.vertexCount(), copy.vertexCount());
        for (std::size_t v = 0; v < n; ++v)
            copy.vertex(v).open = previous.vertex(v).open;
        return copy;
    }

    /** Index of the naive cluster of each cell (-1: none). */
    std::vector<int> clusterOfCell(const FrontierResult &naive, const srm::GridGeometry &g)
    {
        std::vector<int> of(g.cellCount(), -1);
        for (std::size_t k = 0; k < naive.clusters.size(); ++k)
            for (const auto &c : naive.clusters[k].cells)
                of[g.linear(c)] = static_cast<int>(k);
        return of;
    }

    /** Naive clusters that have a cell in \a result. */
    std::set<int> clustersHit(const FrontierResult &result, const std::vector<int> &of, const srm::GridGeometry &g)
    {
        std::set<int> hit;
        for (const auto &cl : result.clusters)
            for (const auto &c : cl.cells)
                if (of[g.linear(c)] >= 0)
                    hit.insert(of[g.linear(c)]);
        return hit;
    }

    struct Totals
    {
        std::size_t snapshots{0};
        std::size_t naiveCells{0}, srmCells{0}, commonCells{0};
        std::size_t naiveClusters{0}, srmClusters{0}, commonClusters{0};
        std::size_t reachableCells{0}, reachableFoundCells{0}, reachableClusters{0}, reachableFoundClusters{0};
        std::size_t neverCells{0}, neverReachableFoundCells{0};
        // misses by kind: clusters, cells
        std::size_t notWfd{0}, notWfdCells{0};
        std::size_t beyondScope{0}, beyondScopeCells{0};
        std::size_t occluded{0}, occludedCells{0};
        std::size_t pruning{0}, pruningCells{0};
    };

    class FrontierOnTour : public ::testing::TestWithParam<std::string>
    {
    protected:
        void SetUp() override
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    };
}  // namespace

TEST_P(FrontierOnTour, SrmFindsTheReachableFrontiersOfTheNaiveScan)
{
    const std::string name = GetParam();
    const auto t0 = std::chrono::steady_clock::now();
    const ev::RenderedMap rendered = ev::renderEmbeddedMap(name, resolution);
    const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
    const ev::ScriptedTour tour(world);
    ev::TourRecorderOptions recorderOptions;
    recorderOptions.seed = 2024;
    ev::TourRecorder recorder(world, tour, recorderOptions);

    const srm::FrontierOptions options;  // defaults: pruning, TrackGrid
    srm::FrontierOptions neverOptions;
    neverOptions.reopen = srm::ReopenPolicy::Never;
    auto srm = srm::createFrontierDetector(srm::FrontierMethod::Srm, options);
    auto never = srm::createFrontierDetector(srm::FrontierMethod::Srm, neverOptions);
    auto unpruned = srm::createFrontierDetector(srm::FrontierMethod::SrmUnpruned, options);
    auto wfd = srm::createFrontierDetector(srm::FrontierMethod::Wavefront, options);
    auto naive = srm::createFrontierDetector(srm::FrontierMethod::Naive, options);

    srm::RoadMap srmMap, neverMap;  // the pruned detectors' copies (open flags carried over)
    Totals t;
    std::printf("[%s] frac  |V|  naive cl/cells  srm cl/cells  reach cl/cells  found  | never cells | misses: "
                "not-wfd beyond-scope occluded pruning (clusters/cells)\n",
                name.c_str());
    for (int step = 1; step <= 10; ++step)
    {
        const double fraction = step / 10.0;
        recorder.runTo(fraction);
        const srm::OccupancyGrid &grid = recorder.grid();
        const auto &g = grid.geometry();
        const Position robot = recorder.pose().position();
        srmMap = refreshed(recorder.roadMap(), srmMap);
        neverMap = refreshed(recorder.roadMap(), neverMap);
        srm::RoadMap scratch = recorder.roadMap();

        const FrontierResult rSrm = srm->detect(grid, srmMap, robot);
        const FrontierResult rNever = never->detect(grid, neverMap, robot);
        const FrontierResult rUnpruned = unpruned->detect(grid, scratch, robot);
        const FrontierResult rWfd = wfd->detect(grid, scratch, robot);
        const FrontierResult rNaive = naive->detect(grid, scratch, robot);

        const auto naiveCells = rNaive.linearCells(g);
        const auto srmCells = rSrm.linearCells(g);
        std::vector<std::size_t> common;
        std::set_intersection(naiveCells.begin(), naiveCells.end(), srmCells.begin(), srmCells.end(),
                              std::back_inserter(common));
        EXPECT_EQ(common.size(), srmCells.size())
            << name << " at " << fraction << ": SRM reports cells that are not naive frontier cells";

        const auto of = clusterOfCell(rNaive, g);
        const auto srmHit = clustersHit(rSrm, of, g);
        const auto neverHit = clustersHit(rNever, of, g);
        const auto unprunedHit = clustersHit(rUnpruned, of, g);
        const auto wfdHit = clustersHit(rWfd, of, g);
        // Clusters are whole in every detector: an SRM cluster is a naive cluster exactly.
        EXPECT_EQ(srmHit.size(), rSrm.clusters.size()) << name << " at " << fraction;

        std::size_t reachCl = 0, reachCells = 0, foundCl = 0, foundCells = 0, neverFound = 0;
        std::size_t mNotWfd[2]{}, mBeyond[2]{}, mOccl[2]{}, mPrun[2]{};
        for (std::size_t k = 0; k < rNaive.clusters.size(); ++k)
        {
            const auto &cl = rNaive.clusters[k];
            const int id = static_cast<int>(k);
            const bool found = srmHit.count(id) > 0;
            const bool inWfd = wfdHit.count(id) > 0;
            bool inScope = false;
            for (const auto &c : cl.cells)
            {
                const Position p = g.cellCenter(c);
                const auto v = recorder.roadMap().nearest(p);
                if (v && (recorder.roadMap().vertex(*v).position - p).norm() <= options.scopeRadius)
                {
                    inScope = true;
                    break;
                }
            }
            const bool reachable = inWfd && inScope;
            if (reachable)
            {
                ++reachCl;
                reachCells += cl.size();
                if (found)
                {
                    ++foundCl;
                    foundCells += cl.size();
                }
                if (neverHit.count(id) > 0)
                    neverFound += cl.size();
            }
            if (found)
                continue;
            auto &kind = !inWfd ? mNotWfd : !inScope ? mBeyond : unprunedHit.count(id) == 0 ? mOccl : mPrun;
            kind[0] += 1;
            kind[1] += cl.size();
        }
        EXPECT_EQ(mPrun[0], 0u) << name << " at " << fraction << ": pruning lost clusters the unpruned SRM finds";

        std::printf("[%s] %.1f %5zu %6zu/%-6zu %6zu/%-6zu %6zu/%-6zu %5.1f%% | %6zu | %zu/%zu %zu/%zu %zu/%zu "
                    "%zu/%zu\n",
                    name.c_str(), fraction, recorder.roadMap().vertexCount(), rNaive.clusters.size(),
                    naiveCells.size(), rSrm.clusters.size(), srmCells.size(), reachCl, reachCells,
                    reachCells ? 100.0 * static_cast<double>(foundCells) / static_cast<double>(reachCells) : 100.0,
                    rNever.cellCount(), mNotWfd[0], mNotWfd[1], mBeyond[0], mBeyond[1], mOccl[0], mOccl[1],
                    mPrun[0], mPrun[1]);

        ++t.snapshots;
        t.naiveCells += naiveCells.size();
        t.srmCells += srmCells.size();
        t.commonCells += common.size();
        t.naiveClusters += rNaive.clusters.size();
        t.srmClusters += rSrm.clusters.size();
        t.commonClusters += srmHit.size();
        t.reachableCells += reachCells;
        t.reachableFoundCells += foundCells;
        t.reachableClusters += reachCl;
        t.reachableFoundClusters += foundCl;
        t.neverCells += rNever.cellCount();
        t.neverReachableFoundCells += neverFound;
        t.notWfd += mNotWfd[0];
        t.notWfdCells += mNotWfd[1];
        t.beyondScope += mBeyond[0];
        t.beyondScopeCells += mBeyond[1];
        t.occluded += mOccl[0];
        t.occludedCells += mOccl[1];
        t.pruning += mPrun[0];
        t.pruningCells += mPrun[1];
    }

    const auto pct = [](std::size_t a, std::size_t b) { return b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 100.0; };
    const double cellPrecision = pct(t.commonCells, t.srmCells);
    const double clusterPrecision = pct(t.commonClusters, t.srmClusters);
    const double cellRecall = pct(t.commonCells, t.naiveCells);
    const double clusterRecall = pct(t.commonClusters, t.naiveClusters);
    const double reachableCellRecall = pct(t.reachableFoundCells, t.reachableCells);
    const double reachableClusterRecall = pct(t.reachableFoundClusters, t.reachableClusters);
    const double neverReachableCellRecall = pct(t.neverReachableFoundCells, t.reachableCells);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[%s] SUMMARY over %zu snapshots: precision cells %.2f%% clusters %.2f%%; recall vs naive cells "
                "%.2f%% clusters %.2f%%; recall of reachable cells %.2f%% clusters %.2f%% (Never policy: cells "
                "%.2f%%); misses (clusters/cells): not-wfd %zu/%zu, beyond-scope %zu/%zu, occluded %zu/%zu, pruning "
                "%zu/%zu; %.1f s\n",
                name.c_str(), t.snapshots, cellPrecision, clusterPrecision, cellRecall, clusterRecall,
                reachableCellRecall, reachableClusterRecall, neverReachableCellRecall, t.notWfd, t.notWfdCells,
                t.beyondScope, t.beyondScopeCells, t.occluded, t.occludedCells, t.pruning, t.pruningCells, seconds);
    RecordProperty("precision_cells_pct", std::to_string(cellPrecision));
    RecordProperty("precision_clusters_pct", std::to_string(clusterPrecision));
    RecordProperty("recall_cells_pct", std::to_string(cellRecall));
    RecordProperty("recall_clusters_pct", std::to_string(clusterRecall));
    RecordProperty("recall_reachable_cells_pct", std::to_string(reachableCellRecall));
    RecordProperty("recall_reachable_clusters_pct", std::to_string(reachableClusterRecall));
    RecordProperty("recall_reachable_cells_never_pct", std::to_string(neverReachableCellRecall));
    RecordProperty("miss_not_wfd", std::to_string(t.notWfd) + " clusters / " + std::to_string(t.notWfdCells) + " cells");
    RecordProperty("miss_beyond_scope",
                   std::to_string(t.beyondScope) + " clusters / " + std::to_string(t.beyondScopeCells) + " cells");
    RecordProperty("miss_occluded",
                   std::to_string(t.occluded) + " clusters / " + std::to_string(t.occludedCells) + " cells");
    RecordProperty("miss_pruning", std::to_string(t.pruning) + " clusters / " + std::to_string(t.pruningCells) + " cells");

    EXPECT_GT(t.naiveCells, 0u) << name << ": the tour should leave frontiers";
    EXPECT_EQ(t.commonCells, t.srmCells) << name << ": cell precision below 100 %";
    EXPECT_EQ(t.commonClusters, t.srmClusters) << name << ": cluster precision below 100 %";
    EXPECT_GE(reachableCellRecall, 99.0) << name << ": recall of the reachable cells";
    EXPECT_EQ(t.pruning, 0u) << name;
}

INSTANTIATE_TEST_SUITE_P(EmbeddedMaps, FrontierOnTour, ::testing::Values("map1", "map2", "map3", "map4"),
                         [](const ::testing::TestParamInfo<std::string> &p) { return p.param; });
