/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::SrmFrontierDetector's pruning against brute force on changing random maps, with each re-opening policy
// (TrackGrid, Notified, Never); the unpruned SRM, naive and WFD detectors run side by side and are checked too.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"
#include "unit/core/FrontierTestMaps.h"

// ------------------------------------------------------------------------------------------------ random maps

namespace
{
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
