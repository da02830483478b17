/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/FrontierDetector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

namespace srm
{
    namespace magic
    {
        /** \brief Side of the blocks in which map changes are gathered for re-opening [cells]. */
        constexpr int reopenBlockSize = 4;
        /** \brief Upper bound of the number of rays around a vertex. */
        constexpr double maxRays = 1e7;
    }  // namespace magic

    namespace
    {
        using Clock = std::chrono::steady_clock;

        constexpr int neighbourDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        constexpr int neighbourDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        constexpr std::size_t noVertex = std::numeric_limits<std::size_t>::max();

        int neighbourCount(Connectivity c)
        {
            return c == Connectivity::Four ? 4 : 8;
        }

        bool validConnectivity(Connectivity c)
        {
            return c == Connectivity::Four || c == Connectivity::Eight;
        }

        double secondsSince(Clock::time_point start)
        {
            return std::chrono::duration<double>(Clock::now() - start).count();
        }

        /** Frontier classification of the cells for one call (valid while a cell's stamp is the call's), and the
            clusters grown so far: each cell's frontier test runs once per call, each cluster is filled once. */
        class ClusterLabels
        {
        public:
            static constexpr int notFrontier = -1;

            /** Start a call on a grid of geometry \a g. */
            void begin(const GridGeometry &g)
            {
                if (g != geometry_ || stamp_.size() != g.cellCount())
                {
                    geometry_ = g;
                    stamp_.assign(g.cellCount(), 0);
                    label_.assign(g.cellCount(), notFrontier);
                    current_ = 0;
                }
                if (++current_ == 0)
                {
                    std::fill(stamp_.begin(), stamp_.end(), 0u);
                    current_ = 1;
                }
                clusters_.clear();
            }

            /** Cluster id of the cell (linear index \a i, cell \a cell), or notFrontier. A frontier cell not yet in
                a cluster seeds a flood fill over neighbouring frontier cells that grows its whole cluster. */
            int classify(const OccupancyGrid &grid, const Index &cell, std::size_t i, const FrontierOptions &options,
                         FrontierStats &stats)
            {
                if (stamp_[i] == current_)
                    return label_[i];
                stamp_[i] = current_;
                if (!grid.isFrontier(cell, options.frontierConnectivity))
                {
                    label_[i] = notFrontier;
                    return notFrontier;
                }
                const int id = static_cast<int>(clusters_.size());
                clusters_.emplace_back();
                std::vector<Index> &cells = clusters_.back();
                label_[i] = id;
                cells.push_back(cell);
                const int n = neighbourCount(options.clusterConnectivity);
                for (std::size_t head = 0; head < cells.size(); ++head)
                {
                    const Index c = cells[head];
                    for (int k = 0; k < n; ++k)
                    {
                        const Index nb(c.x() + neighbourDx[k], c.y() + neighbourDy[k]);
                        if (!geometry_.contains(nb))
                            continue;
                        ++stats.cellsVisited;
                        const std::size_t j = geometry_.linear(nb);
                        if (stamp_[j] == current_)
                            continue;
                        stamp_[j] = current_;
                        if (grid.isFrontier(nb, options.frontierConnectivity))
                        {
                            label_[j] = id;
                            cells.push_back(nb);
                        }
                        else
                            label_[j] = notFrontier;
                    }
                }
                stats.frontierCells += cells.size();
                return id;
            }

            std::vector<std::vector<Index>> &clusters()
            {
                return clusters_;
            }

        private:
            GridGeometry geometry_;
            std::vector<std::uint32_t> stamp_;
            std::vector<int> label_;
            std::uint32_t current_{0};
            std::vector<std::vector<Index>> clusters_;
        };

        /** Move the clusters of at least the minimum size into \a result (with their vertex lists when given);
            returns, for each cluster id, its index in result.clusters or -1. */
        std::vector<int> emitClusters(std::vector<std::vector<Index>> &clusters,
                                      std::vector<std::vector<std::size_t>> *vertices, const GridGeometry &g,
                                      const FrontierOptions &options, FrontierResult &result)
        {
            std::vector<int> index(clusters.size(), -1);
            for (std::size_t id = 0; id < clusters.size(); ++id)
            {
                if (clusters[id].size() < options.minClusterSize)
                {
                    ++result.stats.clustersDiscarded;
                    continue;
                }
                FrontierCluster cluster;
                cluster.cells = std::move(clusters[id]);
                Position sum(0.0, 0.0);
                for (const Index &c : cluster.cells)
                    sum += g.cellCenter(c);
                cluster.centroid = sum / static_cast<double>(cluster.cells.size());
                if (vertices != nullptr && id < vertices->size())
                    cluster.vertices = std::move((*vertices)[id]);
                index[id] = static_cast<int>(result.clusters.size());
                result.clusters.push_back(std::move(cluster));
            }
            return index;
        }

        /** Distance from \a p to the rectangle [lo, hi] [m] (0 inside). */
        double distanceToRect(const Position &p, const Position &lo, const Position &hi)
        {
            const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
            const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
            return std::hypot(dx, dy);
        }
    }  // namespace

    // ---------------------------------------------------------------------------------------------------------
    // Options, result, interface

    void FrontierOptions::validate() const
    {
        auto fail = [](const std::string &field, const auto &value, const std::string &expected)
        {
            std::ostringstream s;
            s << "FrontierOptions: " << field << " = " << value << ", expected " << expected;
            throw InvalidArgument(s.str());
        };
        if (minClusterSize < 1)
            fail("minClusterSize", minClusterSize, ">= 1");
        if (!validConnectivity(frontierConnectivity))
            fail("frontierConnectivity", static_cast<int>(frontierConnectivity), "4 or 8");
        if (!validConnectivity(clusterConnectivity))
            fail("clusterConnectivity", static_cast<int>(clusterConnectivity), "4 or 8");
        if (!(scopeRadius > 0.0) || !std::isfinite(scopeRadius))
            fail("scopeRadius", scopeRadius, "> 0 and finite [m]");
        if (rays < 0)
            fail("rays", rays, ">= 0 (0 = automatic)");
        if (reopen != ReopenPolicy::TrackGrid && reopen != ReopenPolicy::Notified && reopen != ReopenPolicy::Never)
            fail("reopen", static_cast<int>(reopen), "TrackGrid, Notified or Never");
    }

    std::size_t FrontierResult::cellCount() const
    {
        std::size_t n = 0;
        for (const auto &c : clusters)
            n += c.cells.size();
        return n;
    }

    std::vector<std::size_t> FrontierResult::linearCells(const GridGeometry &geometry) const
    {
        std::vector<std::size_t> cells;
        cells.reserve(cellCount());
        for (const auto &c : clusters)
            for (const Index &i : c.cells)
                cells.push_back(geometry.linear(i));
        std::sort(cells.begin(), cells.end());
        return cells;
    }

    FrontierDetector::FrontierDetector(const FrontierOptions &options) : options_(options)
    {
        options_.validate();
    }

    FrontierDetector::~FrontierDetector() = default;

    void FrontierDetector::notifyChanged(const Index & /*min*/, const Index & /*max*/)
    {
    }

    void FrontierDetector::reset()
    {
    }

    // ---------------------------------------------------------------------------------------------------------
    // SRM (Alg. 2)

    struct SrmFrontierDetector::Impl
    {
        ClusterLabels labels;

        // Ray directions (unit vectors) for the current ray count.
        std::vector<Position> directions;

        // Per-cell stamp of the vertex that last counted the cell in its gain.
        std::vector<std::uint32_t> seen;
        std::uint32_t seenStamp{0};
        // Per cluster id: the last vertex that saw it, the number of its cells that vertex sees, its vertices.
        std::vector<std::size_t> clusterLastVertex;
        std::vector<std::size_t> clusterVisible;
        std::vector<std::vector<std::size_t>> clusterVertices;
        std::vector<int> touched;

        // Re-opening works on blocks of reopenBlockSize^2 cells, as bit sets (one bit per block).
        bool tracking{false};
        GridGeometry trackedGeometry;
        int blocksX{0}, blocksY{0};
        std::size_t blockWords{0};
        // The grid's states at the previous call (TrackGrid).
        std::vector<std::uint8_t> shadow;
        // Blocks with a cell that turned Free or Unknown since the previous call, each with the box of those cells.
        std::vector<std::uint64_t> dirtyBits;
        std::vector<Index> dirtyMin, dirtyMax;
        std::vector<std::size_t> dirtyList;
        // Per vertex: 1 when closed by this detector with its watch set in watch[v], 2 when it can never see a
        // frontier (outside the grid), 0 otherwise. The watch set holds the blocks within one cell of the cells its
        // rays visited and within two cells of the small clusters it sees: only a change there can make it see a
        // reported cluster (see the class comment).
        std::vector<std::uint8_t> watchKind;
        std::vector<std::vector<std::uint64_t>> watch;
        // Per vertex closed by this detector: the frontier cells it sees (all in clusters below the minimum size).
        std::vector<std::vector<std::uint32_t>> smallCells;
        // Frontier cells seen by the last castVertex() (when recordBlocks), each once.
        std::vector<std::uint32_t> castFrontier;
        // Scratch of recheck(): rays to cast, clusters whose surroundings were added to the watch set.
        std::vector<std::uint8_t> rayMark;
        std::vector<std::size_t> markedRays;
        std::vector<int> markedClusters;
        // Blocks visited by the last castVertex() (when recordBlocks), and whether it left the grid's cells.
        std::vector<std::uint64_t> castBits;
        bool castInGrid{false};

        void setDirections(int n)
        {
            if (static_cast<int>(directions.size()) == n)
                return;
            directions.resize(static_cast<std::size_t>(n));
            for (int k = 0; k < n; ++k)
            {
                const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
                directions[static_cast<std::size_t>(k)] = Position(std::cos(a), std::sin(a));
            }
        }

        std::size_t blockOf(int x, int y) const
        {
            return static_cast<std::size_t>(y / magic::reopenBlockSize) * static_cast<std::size_t>(blocksX) +
                   static_cast<std::size_t>(x / magic::reopenBlockSize);
        }

        static void setBit(std::vector<std::uint64_t> &bits, std::size_t b)
        {
            bits[b >> 6] |= std::uint64_t{1} << (b & 63u);
        }

        /** Set in \a bits the blocks that meet the 3 x 3 cells around (x, y) (clipped): at most four, as blocks are
            wider than three cells. The hot path of castVertex(). */
        void markAround(std::vector<std::uint64_t> &bits, int x, int y) const
        {
            static_assert(magic::reopenBlockSize >= 3, "a 3 x 3 square must meet at most 2 x 2 blocks");
            const int bx0 = std::max(x - 1, 0) / magic::reopenBlockSize;
            const int bx1 = std::min(x + 1, trackedGeometry.width - 1) / magic::reopenBlockSize;
            const int by0 = std::max(y - 1, 0) / magic::reopenBlockSize;
            const int by1 = std::min(y + 1, trackedGeometry.height - 1) / magic::reopenBlockSize;
            const std::size_t row0 = static_cast<std::size_t>(by0) * static_cast<std::size_t>(blocksX);
            setBit(bits, row0 + static_cast<std::size_t>(bx0));
            if (bx1 != bx0)
                setBit(bits, row0 + static_cast<std::size_t>(bx1));
            if (by1 != by0)
            {
                const std::size_t row1 = static_cast<std::size_t>(by1) * static_cast<std::size_t>(blocksX);
                setBit(bits, row1 + static_cast<std::size_t>(bx0));
                if (bx1 != bx0)
                    setBit(bits, row1 + static_cast<std::size_t>(bx1));
            }
        }

        /** Set in \a bits the blocks that meet the square of cells [x - r, x + r] x [y - r, y + r] (clipped). */
        void markSquare(std::vector<std::uint64_t> &bits, int x, int y, int r) const
        {
            const int x0 = std::max(x - r, 0) / magic::reopenBlockSize;
            const int x1 = std::min(x + r, trackedGeometry.width - 1) / magic::reopenBlockSize;
            const int y0 = std::max(y - r, 0) / magic::reopenBlockSize;
            const int y1 = std::min(y + r, trackedGeometry.height - 1) / magic::reopenBlockSize;
            for (int by = y0; by <= y1; ++by)
                for (int bx = x0; bx <= x1; ++bx)
                    setBit(bits, static_cast<std::size_t>(by) * static_cast<std::size_t>(blocksX) +
                                     static_cast<std::size_t>(bx));
        }

        /** Record that cells in [lo, hi] (inside one block) turned Free or Unknown. */
        void markChanged(const Index &lo, const Index &hi)
        {
            const std::size_t b = blockOf(lo.x(), lo.y());
            const std::uint64_t bit = std::uint64_t{1} << (b & 63u);
            if ((dirtyBits[b >> 6] & bit) == 0)
            {
                dirtyBits[b >> 6] |= bit;
                dirtyMin[b] = lo;
                dirtyMax[b] = hi;
                dirtyList.push_back(b);
            }
            else
            {
                dirtyMin[b] = dirtyMin[b].min(lo);
                dirtyMax[b] = dirtyMax[b].max(hi);
            }
        }

        void startTracking(const OccupancyGrid &grid, const FrontierOptions &options)
        {
            const GridGeometry &g = grid.geometry();
            tracking = true;
            trackedGeometry = g;
            blocksX = (g.width + magic::reopenBlockSize - 1) / magic::reopenBlockSize;
            blocksY = (g.height + magic::reopenBlockSize - 1) / magic::reopenBlockSize;
            const std::size_t blocks = static_cast<std::size_t>(blocksX) * static_cast<std::size_t>(blocksY);
            blockWords = (blocks + 63) / 64;
            dirtyBits.assign(blockWords, 0);
            dirtyMin.assign(blocks, Index(0, 0));
            dirtyMax.assign(blocks, Index(-1, -1));
            dirtyList.clear();
            castBits.assign(blockWords, 0);
            watchKind.clear();
            watch.clear();
            smallCells.clear();
            if (options.reopen == ReopenPolicy::TrackGrid)
            {
                shadow.resize(g.cellCount());
                for (std::size_t i = 0; i < shadow.size(); ++i)
                    shadow[i] = static_cast<std::uint8_t>(grid.state(i));
            }
            else
                shadow.clear();
        }

        void reopenVertex(RoadMapVertex &vertex, std::size_t v, FrontierStats &stats)
        {
            vertex.open = true;
            if (v < watchKind.size())
            {
                watchKind[v] = 0;
                smallCells[v].clear();
            }
            ++stats.verticesReopened;
        }

        /** Add to the watch set of \a v the surroundings (two cells) of the cluster \a id, once per recheck(). */
        void watchCluster(std::size_t v, int id)
        {
            if (std::find(markedClusters.begin(), markedClusters.end(), id) != markedClusters.end())
                return;
            markedClusters.push_back(id);
            for (const Index &c : labels.clusters()[static_cast<std::size_t>(id)])
                markSquare(watch[v], c.x(), c.y(), 2);
        }

        /** Closed vertex \a v (at \a p), whose watch set meets a change: does it now see a cell of a reported
            cluster? Only what the changes can affect is looked at again: the small clusters it saw (they may have
            grown) and the rays that cross a changed box grown by one cell (the others cross no changed cell and no
            cell next to one, so they see what they saw). Early exit at the first cell of a reported cluster; while
            it stays closed, its watch set and small cells grow by what the rays cast now reach. */
        bool recheck(const OccupancyGrid &grid, std::size_t v, const Position &p, const FrontierOptions &options,
                     FrontierStats &stats)
        {
            ++stats.verticesRechecked;
            const GridGeometry &g = grid.geometry();
            std::vector<std::uint32_t> &small = smallCells[v];
            for (const std::uint32_t i : small)
            {
                const int id = labels.classify(grid, g.fromLinear(i), i, options, stats);
                if (id >= 0 && labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize)
                    return true;
            }
            const auto start = g.worldToCell(p);
            if (!start || grid.state(*start) != CellState::Free)
                return false;  // still blind; its own cell stays in its watch set

            // The rays that cross a changed box (grown by one cell) of its watch set.
            const std::size_t n = directions.size();
            rayMark.resize(n, 0);
            markedRays.clear();
            auto markRay = [&](long long k)
            {
                const auto kk = static_cast<std::size_t>(((k % static_cast<long long>(n)) + static_cast<long long>(n)) %
                                                         static_cast<long long>(n));
                if (rayMark[kk] == 0)
                {
                    rayMark[kk] = 1;
                    markedRays.push_back(kk);
                }
            };
            const std::vector<std::uint64_t> &w = watch[v];
            const double twoPi = 2.0 * M_PI, perRadian = static_cast<double>(n) / twoPi;
            for (const std::size_t b : dirtyList)
            {
                if (((w[b >> 6] >> (b & 63u)) & 1u) == 0)
                    continue;
                const Position lo = g.origin + g.resolution * (dirtyMin[b] - 1).cast<double>().matrix();
                const Position hi = g.origin + g.resolution * (dirtyMax[b] + 2).cast<double>().matrix();
                if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y())
                {
                    for (std::size_t k = 0; k < n; ++k)
                        markRay(static_cast<long long>(k));
                    break;
                }
                const Position centre = 0.5 * (lo + hi);
                const double a0 = std::atan2(centre.y() - p.y(), centre.x() - p.x());
                double dMin = 0.0, dMax = 0.0;
                for (const Position &corner : {lo, hi, Position(lo.x(), hi.y()), Position(hi.x(), lo.y())})
                {
                    const double d = std::remainder(std::atan2(corner.y() - p.y(), corner.x() - p.x()) - a0, twoPi);
                    dMin = std::min(dMin, d);
                    dMax = std::max(dMax, d);
                }
                const auto kFrom = static_cast<long long>(std::ceil((a0 + dMin) * perRadian - 1e-6));
                const auto kTo = static_cast<long long>(std::floor((a0 + dMax) * perRadian + 1e-6));
                for (long long k = kFrom; k <= kTo; ++k)
                    markRay(k);
            }

            const std::uint32_t stamp = nextSeenStamp();
            for (const std::uint32_t i : small)
                seen[i] = stamp;
            markedClusters.clear();
            bool found = false;
            std::vector<std::uint64_t> &watchBits = watch[v];
            for (const std::size_t k : markedRays)
            {
                rayMark[k] = 0;
                if (found)
                    continue;
                traverseSegment(
                    g, p, p + options.scopeRadius * directions[k],
                    [&](const Index &c, double, double)
                    {
                        ++stats.cellsVisited;
                        markAround(watchBits, c.x(), c.y());
                        const std::size_t i = g.linear(c);
                        if (grid.state(i) != CellState::Free)
                            return false;
                        const int id = labels.classify(grid, c, i, options, stats);
                        if (id < 0)
                            return true;
                        if (labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize)
                        {
                            found = true;
                            return false;
                        }
                        if (seen[i] != stamp)
                        {
                            seen[i] = stamp;
                            small.push_back(static_cast<std::uint32_t>(i));
                            watchCluster(v, id);
                        }
                        return true;
                    });
            }
            return found;
        }

        /** Re-open the closed vertices of \a roadMap that a map change may let see a frontier. */
        void reopen(const OccupancyGrid &grid, RoadMap &roadMap, const FrontierOptions &options, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            const std::size_t n = roadMap.vertexCount();
            if (!tracking || trackedGeometry != g)
            {
                startTracking(grid, options);
                watchKind.assign(n, 0);
                smallCells.assign(n, {});
                for (std::size_t v = 0; v < n; ++v)
                {
                    RoadMapVertex &vertex = roadMap.vertex(v);
                    if (!vertex.open)
                        reopenVertex(vertex, v, stats);
                }
                return;
            }
            watchKind.resize(n, 0);
            watch.resize(n);
            smallCells.resize(n);
            if (options.reopen == ReopenPolicy::TrackGrid)
            {
                for (int y = 0; y < g.height; ++y)
                {
                    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width);
                    for (int x = 0; x < g.width; ++x)
                    {
                        const std::size_t i = row + static_cast<std::size_t>(x);
                        const auto s = static_cast<std::uint8_t>(grid.state(i));
                        if (s == shadow[i])
                            continue;
                        shadow[i] = s;
                        // A cell that became Occupied cannot make a frontier visible (see the class comment).
                        if (s == static_cast<std::uint8_t>(CellState::Occupied))
                            continue;
                        ++stats.changedCells;
                        markChanged(Index(x, y), Index(x, y));
                    }
                }
            }
            if (dirtyList.empty())
                return;
            // For vertices closed by someone else: a ray reaches the cells within scopeRadius of the vertex, and the
            // frontier test of such a cell reads neighbours up to sqrt(2) cells further.
            const double reach = options.scopeRadius + std::sqrt(2.0) * g.resolution * 1.001;
            for (std::size_t v = 0; v < n; ++v)
            {
                RoadMapVertex &vertex = roadMap.vertex(v);
                if (vertex.open || watchKind[v] == 2)
                    continue;
                bool affected = false;
                if (watchKind[v] == 1)
                {
                    const std::vector<std::uint64_t> &w = watch[v];
                    for (std::size_t k = 0; k < blockWords && !affected; ++k)
                        affected = (w[k] & dirtyBits[k]) != 0;
                    affected = affected && recheck(grid, v, vertex.position, options, stats);
                }
                else
                {
                    for (const std::size_t b : dirtyList)
                    {
                        const Position lo = g.origin + g.resolution * dirtyMin[b].cast<double>().matrix();
                        const Position hi = g.origin + g.resolution * (dirtyMax[b] + 1).cast<double>().matrix();
                        if (distanceToRect(vertex.position, lo, hi) <= reach)
                        {
                            affected = true;
                            break;
                        }
                    }
                }
                if (affected)
                    reopenVertex(vertex, v, stats);
            }
            for (const std::size_t b : dirtyList)
                dirtyBits[b >> 6] &= ~(std::uint64_t{1} << (b & 63u));
            dirtyList.clear();
        }

        /** Remember the watch set of vertex \a v, closed after the last castVertex(): the blocks it visited (within
            one cell), and those within two cells of the small clusters it sees. */
        void recordWatch(std::size_t v, const std::vector<std::vector<Index>> &clusters)
        {
            if (!tracking)
                return;
            if (watchKind.size() <= v)
                watchKind.resize(v + 1, 0);
            if (watch.size() <= v)
                watch.resize(v + 1);
            if (smallCells.size() <= v)
                smallCells.resize(v + 1);
            if (!castInGrid)
            {
                watchKind[v] = 2;  // outside the grid: no change can ever let it see a frontier
                return;
            }
            for (const int id : touched)
                for (const Index &c : clusters[static_cast<std::size_t>(id)])
                    markSquare(castBits, c.x(), c.y(), 2);
            watchKind[v] = 1;
            watch[v] = castBits;
            smallCells[v] = castFrontier;
        }

        std::uint32_t nextSeenStamp()
        {
            if (++seenStamp == 0)
            {
                std::fill(seen.begin(), seen.end(), 0u);
                seenStamp = 1;
            }
            return seenStamp;
        }

        /** Cast the rays around \a p for vertex \a v: classifies (and fills) the frontier cells seen and records,
            in touched, the clusters seen with their visible cell counts; with \a recordBlocks, in castBits, the
            blocks within one cell of the cells visited (stopping cells included). */
        void castVertex(const OccupancyGrid &grid, const Position &p, std::size_t v, const FrontierOptions &options,
                        bool recordBlocks, FrontierStats &stats)
        {
            touched.clear();
            castFrontier.clear();
            const GridGeometry &g = grid.geometry();
            const auto start = g.worldToCell(p);
            castInGrid = start.has_value();
            if (!start)
                return;
            if (recordBlocks)
            {
                std::fill(castBits.begin(), castBits.end(), std::uint64_t{0});
                markSquare(castBits, start->x(), start->y(), 1);
            }
            if (grid.state(*start) != CellState::Free)
                return;
            const std::uint32_t stamp = nextSeenStamp();
            for (const Position &d : directions)
            {
                traverseSegment(g, p, p + options.scopeRadius * d,
                                [&](const Index &c, double, double)
                                {
                                    ++stats.cellsVisited;
                                    if (recordBlocks)
                                        markAround(castBits, c.x(), c.y());
                                    const std::size_t i = g.linear(c);
                                    if (grid.state(i) != CellState::Free)
                                        return false;
                                    const int id = labels.classify(grid, c, i, options, stats);
                                    if (id < 0 || seen[i] == stamp)
                                        return true;
                                    seen[i] = stamp;
                                    if (recordBlocks)
                                        castFrontier.push_back(static_cast<std::uint32_t>(i));
                                    const auto cid = static_cast<std::size_t>(id);
                                    if (cid >= clusterLastVertex.size())
                                    {
                                        clusterLastVertex.resize(cid + 1, noVertex);
                                        clusterVisible.resize(cid + 1, 0);
                                        clusterVertices.resize(cid + 1);
                                    }
                                    if (clusterLastVertex[cid] != v)
                                    {
                                        clusterLastVertex[cid] = v;
                                        clusterVisible[cid] = 0;
                                        touched.push_back(id);
                                    }
                                    ++clusterVisible[cid];
                                    return true;
                                });
            }
        }
    };

    SrmFrontierDetector::SrmFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    SrmFrontierDetector::~SrmFrontierDetector() = default;

    std::string SrmFrontierDetector::name() const
    {
        return options_.pruning ? "srm" : "srm-unpruned";
    }

    int SrmFrontierDetector::rayCount(const FrontierOptions &options, double resolution)
    {
        if (!(resolution > 0.0) || !std::isfinite(resolution))
        {
            std::ostringstream s;
            s << "SrmFrontierDetector: resolution = " << resolution << ", expected > 0 and finite [m/cell]";
            throw InvalidArgument(s.str());
        }
        const double n = options.rays > 0 ? static_cast<double>(options.rays)
                                          : std::ceil(2.0 * M_PI * options.scopeRadius / resolution);
        if (!(n <= magic::maxRays))
        {
            std::ostringstream s;
            s << "SrmFrontierDetector: " << n << " rays (scopeRadius = " << options.scopeRadius
              << " m, resolution = " << resolution << " m/cell), expected at most " << magic::maxRays;
            throw InvalidArgument(s.str());
        }
        return std::max(1, static_cast<int>(n));
    }

    std::vector<Index> SrmFrontierDetector::scopeCells(const OccupancyGrid &grid, const Position &position,
                                                       const FrontierOptions &options)
    {
        const GridGeometry &g = grid.geometry();
        const int n = rayCount(options, g.resolution);
        std::vector<Index> cells;
        const auto start = g.worldToCell(position);
        if (!start || grid.state(*start) != CellState::Free)
            return cells;
        std::vector<bool> seen(g.cellCount(), false);
        for (int k = 0; k < n; ++k)
        {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            const Position end = position + options.scopeRadius * Position(std::cos(a), std::sin(a));
            traverseSegment(g, position, end,
                            [&](const Index &c, double, double)
                            {
                                const std::size_t i = g.linear(c);
                                if (grid.state(i) != CellState::Free)
                                    return false;
                                if (!seen[i])
                                {
                                    seen[i] = true;
                                    cells.push_back(c);
                                }
                                return true;
                            });
        }
        return cells;
    }

    void SrmFrontierDetector::notifyChanged(const Index &min, const Index &max)
    {
        Impl &m = *impl_;
        if (!m.tracking)
            return;  // the next call re-opens every closed vertex anyway
        const GridGeometry &g = m.trackedGeometry;
        const int x0 = std::max(min.x(), 0), y0 = std::max(min.y(), 0);
        const int x1 = std::min(max.x(), g.width - 1), y1 = std::min(max.y(), g.height - 1);
        if (x0 > x1 || y0 > y1)
            return;
        const int b = magic::reopenBlockSize;
        for (int by = y0 / b; by <= y1 / b; ++by)
            for (int bx = x0 / b; bx <= x1 / b; ++bx)
                m.markChanged(Index(std::max(x0, bx * b), std::max(y0, by * b)),
                              Index(std::min(x1, bx * b + b - 1), std::min(y1, by * b + b - 1)));
    }

    void SrmFrontierDetector::reset()
    {
        impl_->tracking = false;
        impl_->dirtyList.clear();
    }

    FrontierResult SrmFrontierDetector::detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position & /*robot*/)
    {
        const auto startTime = Clock::now();
        Impl &m = *impl_;
        const GridGeometry &g = grid.geometry();
        m.setDirections(rayCount(options_, g.resolution));
        FrontierResult result;
        FrontierStats &stats = result.stats;
        m.labels.begin(g);
        if (m.seen.size() != g.cellCount())
        {
            m.seen.assign(g.cellCount(), 0);
            m.seenStamp = 0;
        }
        m.clusterLastVertex.clear();
        m.clusterVisible.clear();
        m.clusterVertices.clear();
        if (options_.pruning && options_.reopen != ReopenPolicy::Never)
            m.reopen(grid, roadMap, options_, stats);

        const bool recordBlocks = options_.pruning && m.tracking;
        const std::size_t n = roadMap.vertexCount();
        result.vertexGain.assign(n, 0.0);
        // A cluster is grown whole at its first cell, so its size is final as soon as a vertex sees it: the gain and
        // the minimum-size test are settled vertex by vertex.
        for (std::size_t v = 0; v < n; ++v)
        {
            RoadMapVertex &vertex = roadMap.vertex(v);
            if (options_.pruning && !vertex.open)
            {
                vertex.informationGain = 0.0;
                continue;
            }
            ++stats.verticesChecked;
            m.castVertex(grid, vertex.position, v, options_, recordBlocks, stats);
            std::size_t gain = 0;
            bool seesReported = false;
            const auto &clusters = m.labels.clusters();
            for (const int id : m.touched)
            {
                const auto cid = static_cast<std::size_t>(id);
                m.clusterVertices[cid].push_back(v);
                if (clusters[cid].size() >= options_.minClusterSize)
                {
                    gain += m.clusterVisible[cid];
                    seesReported = true;
                }
            }
            result.vertexGain[v] = static_cast<double>(gain);
            vertex.informationGain = static_cast<double>(gain);
            if (!seesReported && options_.pruning)
            {
                vertex.open = false;
                ++stats.verticesClosed;
                m.recordWatch(v, clusters);
            }
        }
        emitClusters(m.labels.clusters(), &m.clusterVertices, g, options_, result);
        stats.time = secondsSince(startTime);
        return result;
    }

    // ---------------------------------------------------------------------------------------------------------
    // Naive

    struct NaiveFrontierDetector::Impl
    {
        ClusterLabels labels;
    };

    NaiveFrontierDetector::NaiveFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    NaiveFrontierDetector::~NaiveFrontierDetector() = default;

    std::string NaiveFrontierDetector::name() const
    {
        return "naive";
    }

    FrontierResult NaiveFrontierDetector::detect(const OccupancyGrid &grid, RoadMap & /*roadMap*/,
                                                 const Position & /*robot*/)
    {
        const auto startTime = Clock::now();
        const GridGeometry &g = grid.geometry();
        FrontierResult result;
        impl_->labels.begin(g);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                ++result.stats.cellsVisited;
                const Index c(x, y);
                impl_->labels.classify(grid, c, g.linear(c), options_, result.stats);
            }
        emitClusters(impl_->labels.clusters(), nullptr, g, options_, result);
        result.stats.time = secondsSince(startTime);
        return result;
    }

    // ---------------------------------------------------------------------------------------------------------
    // WFD (Keidar & Kaminka 2014, Alg. 1)

    struct WavefrontFrontierDetector::Impl
    {
        enum Mark : std::uint8_t
        {
            MapOpen = 1,
            MapClose = 2,
            FrontierOpen = 4,
            FrontierClose = 8
        };

        GridGeometry geometry;
        std::vector<std::uint32_t> stamp;
        std::vector<std::uint8_t> marks;
        std::uint32_t current{0};
        std::vector<Index> mapQueue;
        std::vector<Index> frontierQueue;

        void begin(const GridGeometry &g)
        {
            if (g != geometry || stamp.size() != g.cellCount())
            {
                geometry = g;
                stamp.assign(g.cellCount(), 0);
                marks.assign(g.cellCount(), 0);
                current = 0;
            }
            if (++current == 0)
            {
                std::fill(stamp.begin(), stamp.end(), 0u);
                current = 1;
            }
            mapQueue.clear();
            frontierQueue.clear();
        }

        std::uint8_t mark(const Index &c) const
        {
            const std::size_t i = geometry.linear(c);
            return stamp[i] == current ? marks[i] : std::uint8_t{0};
        }

        void setMark(const Index &c, Mark m)
        {
            const std::size_t i = geometry.linear(c);
            if (stamp[i] != current)
            {
                stamp[i] = current;
                marks[i] = 0;
            }
            marks[i] = static_cast<std::uint8_t>(marks[i] | m);
        }
    };

    WavefrontFrontierDetector::WavefrontFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    WavefrontFrontierDetector::~WavefrontFrontierDetector() = default;

    std::string WavefrontFrontierDetector::name() const
    {
        return "wfd";
    }

    FrontierResult WavefrontFrontierDetector::detect(const OccupancyGrid &grid, RoadMap & /*roadMap*/,
                                                     const Position &robot)
    {
        const auto startTime = Clock::now();
        const GridGeometry &g = grid.geometry();
        const auto robotCell = g.worldToCell(robot);
        if (!robotCell)
        {
            std::ostringstream s;
            s << "WavefrontFrontierDetector: robot position (" << robot.x() << ", " << robot.y()
              << ") is outside the grid [" << g.origin.x() << ", " << g.maxCorner().x() << "] x [" << g.origin.y()
              << ", " << g.maxCorner().y() << "]";
            throw InvalidArgument(s.str());
        }
        Impl &m = *impl_;
        m.begin(g);
        FrontierResult result;
        FrontierStats &stats = result.stats;
        std::vector<std::vector<Index>> clusters;
        const Connectivity fc = options_.frontierConnectivity;
        const int clusterNeighbours = neighbourCount(options_.clusterConnectivity);
        auto isFree = [&](const Index &c) { return grid.state(c) == CellState::Free; };

        if (isFree(*robotCell))
        {
            m.mapQueue.push_back(*robotCell);
            m.setMark(*robotCell, Impl::MapOpen);
        }
        else
        {
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                {
                    const Index c(robotCell->x() + dx, robotCell->y() + dy);
                    if ((dx != 0 || dy != 0) && g.contains(c) && isFree(c))
                    {
                        m.mapQueue.push_back(c);
                        m.setMark(c, Impl::MapOpen);
                    }
                }
        }

        for (std::size_t head = 0; head < m.mapQueue.size(); ++head)
        {
            const Index p = m.mapQueue[head];
            ++stats.cellsVisited;
            if ((m.mark(p) & Impl::MapClose) != 0)
                continue;
            if ((m.mark(p) & Impl::FrontierClose) == 0 && grid.isFrontier(p, fc))
            {
                // Inner BFS: extract the whole frontier p belongs to.
                std::vector<Index> cells;
                m.frontierQueue.clear();
                m.frontierQueue.push_back(p);
                m.setMark(p, Impl::FrontierOpen);
                for (std::size_t fh = 0; fh < m.frontierQueue.size(); ++fh)
                {
                    const Index q = m.frontierQueue[fh];
                    ++stats.cellsVisited;
                    if ((m.mark(q) & (Impl::MapClose | Impl::FrontierClose)) != 0)
                        continue;
                    if (grid.isFrontier(q, fc))
                    {
                        cells.push_back(q);
                        for (int k = 0; k < clusterNeighbours; ++k)
                        {
                            const Index w(q.x() + neighbourDx[k], q.y() + neighbourDy[k]);
                            if (!g.contains(w))
                                continue;
                            ++stats.cellsVisited;
                            if ((m.mark(w) & (Impl::FrontierOpen | Impl::FrontierClose | Impl::MapClose)) == 0)
                            {
                                m.frontierQueue.push_back(w);
                                m.setMark(w, Impl::FrontierOpen);
                            }
                        }
                    }
                    m.setMark(q, Impl::FrontierClose);
                }
                stats.frontierCells += cells.size();
                clusters.push_back(std::move(cells));
                // The paper marks the frontier's cells Map-Close here; we keep expanding through them (see the
                // class comment), and their Frontier-Close mark keeps them from starting another frontier.
            }
            for (int k = 0; k < 4; ++k)
            {
                const Index v(p.x() + neighbourDx[k], p.y() + neighbourDy[k]);
                if (!g.contains(v))
                    continue;
                ++stats.cellsVisited;
                if ((m.mark(v) & (Impl::MapOpen | Impl::MapClose)) == 0 && isFree(v))
                {
                    m.mapQueue.push_back(v);
                    m.setMark(v, Impl::MapOpen);
                }
            }
            m.setMark(p, Impl::MapClose);
        }
        emitClusters(clusters, nullptr, g, options_, result);
        stats.time = secondsSince(startTime);
        return result;
    }

    // ---------------------------------------------------------------------------------------------------------
    // Factory

    std::string toString(FrontierMethod method)
    {
        switch (method)
        {
            case FrontierMethod::Srm:
                return "srm";
            case FrontierMethod::SrmUnpruned:
                return "srm-unpruned";
            case FrontierMethod::Wavefront:
                return "wfd";
            case FrontierMethod::Naive:
                return "naive";
        }
        return "unknown";
    }

    std::unique_ptr<FrontierDetector> createFrontierDetector(FrontierMethod method, const FrontierOptions &options)
    {
        FrontierOptions o = options;
        switch (method)
        {
            case FrontierMethod::Srm:
                o.pruning = true;
                return std::make_unique<SrmFrontierDetector>(o);
            case FrontierMethod::SrmUnpruned:
                o.pruning = false;
                return std::make_unique<SrmFrontierDetector>(o);
            case FrontierMethod::Wavefront:
                return std::make_unique<WavefrontFrontierDetector>(o);
            case FrontierMethod::Naive:
                return std::make_unique<NaiveFrontierDetector>(o);
        }
        throw InvalidArgument("createFrontierDetector: unknown method " + std::to_string(static_cast<int>(method)));
    }
}  // namespace srm
