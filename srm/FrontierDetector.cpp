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
        /** \brief Side of the blocks of the frontier-cell map (counts of frontier cells) that the scope test reads
            [cells]. */
        constexpr int frontierBlockSize = 16;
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

        /** Move the clusters of at least the minimum size into \a result (when vertex lists are given, only those
            with a vertex, with their lists);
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
                if (vertices != nullptr)
                {
                    // SRM: only the clusters some vertex sees (the scope test and the re-check triggers grow
                    // others).
                    if (id >= vertices->size() || (*vertices)[id].empty())
                        continue;
                    cluster.vertices = std::move((*vertices)[id]);
                }
                cluster.cells = std::move(clusters[id]);
                Position sum(0.0, 0.0);
                for (const Index &c : cluster.cells)
                    sum += g.cellCenter(c);
                cluster.centroid = sum / static_cast<double>(cluster.cells.size());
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
        /** A frontier cell seen by one ray. */
        struct Hit
        {
            std::uint32_t ray;
            std::uint32_t cell;
            float exit;  // distance along the ray where it leaves the cell [m]
        };

        /** What a vertex sees, as its last casts left it (with pruning and a change source: TrackGrid, Notified). */
        struct View
        {
            enum Kind : std::uint8_t
            {
                None = 0,     // not cast by this detector (or forgotten)
                Cast = 1,     // reach, hits, cells and watch are valid
                Outside = 2,  // outside the grid: never sees anything
                Skipped = 3   // closed without casting: no frontier cell of a reported cluster within its scope
            };
            Kind kind{None};
            // The open flag this detector left (the caller may change it in between).
            bool leftOpen{true};
            // Cast from a cell that was not Free: sees nothing (reach and hits empty).
            bool blind{false};
            Position position{0.0, 0.0};
            // Per ray: distance from the position to where the ray leaves the last cell it visited (its stopping
            // cell included) [m].
            std::vector<float> reach;
            // Frontier cells seen, per ray (any cluster size).
            std::vector<Hit> hits;
            // The distinct cells of hits.
            std::vector<std::uint32_t> cells;
            // Blocks (reopenBlockSize^2 cells) within one block of a block a ray visited: a superset of where a
            // change can alter what the vertex sees.
            std::vector<std::uint64_t> watch;
        };

        ClusterLabels labels;

        // Ray directions (unit vectors) for the current ray count.
        std::vector<Position> directions;

        // Per-cell stamp (distinct cells of a vertex).
        std::vector<std::uint32_t> seen;
        std::uint32_t seenStamp{0};
        // Per cluster id: the last vertex that saw it, the number of its cells that vertex sees, its vertices.
        std::vector<std::size_t> clusterLastVertex;
        std::vector<std::size_t> clusterVisible;
        std::vector<std::vector<std::size_t>> clusterVertices;
        std::vector<int> touched;

        // Change tracking works on blocks of reopenBlockSize^2 cells, as bit sets (one bit per block).
        bool tracking{false};
        bool firstTrackedCall{false};
        GridGeometry trackedGeometry;
        int blocksX{0}, blocksY{0};
        std::size_t blockWords{0};
        // The grid's states at the previous call (TrackGrid).
        std::vector<std::uint8_t> shadow;
        // Blocks with a changed cell since the previous call, each with the box of those cells; the words of
        // dirtyBits that are not zero.
        std::vector<std::uint64_t> dirtyBits;
        std::vector<Index> dirtyMin, dirtyMax;
        std::vector<std::size_t> dirtyList;
        std::vector<std::size_t> dirtyWords;
        // The dirty blocks with a cell that turned Free or Unknown ("growing" changes: they can let a vertex see
        // more); the others only had cells turning Occupied, which can only shorten rays and remove frontier cells.
        std::vector<std::uint64_t> growBits;
        std::vector<std::size_t> growWords;
        std::vector<View> views;

        // The frontier-cell map (with a change source): per cell 1 when it was a frontier cell at the last update
        // (the cells of the changed boxes grown by one are tested again at each call), per block of
        // frontierBlockSize^2 cells the number of such cells; the cells that became frontier cells at this call.
        std::vector<std::uint8_t> frontierFlag;
        // Per frontier block, its frontier cells (by the map); per frontier cell, its place in that list.
        std::vector<std::vector<std::uint32_t>> blockCells;
        std::vector<std::uint32_t> placeInBlock;
        int fBlocksX{0}, fBlocksY{0};
        std::vector<std::uint32_t> newFrontier;
        // Per call: the frontier blocks of the reported clusters with a new frontier cell (re-check triggers of the
        // skipped vertices), and a cache of the frontier blocks' "has a cell of a reported cluster".
        std::vector<std::uint32_t> fBlockStamp;
        std::vector<std::uint8_t> fBlockReported;  // bit 0: cached, bit 1: reported, bit 2: triggered
        std::uint32_t fStamp{0};
        std::vector<std::size_t> triggeredBlocks;
        std::vector<std::uint8_t> clusterTriggered;

        // Scratch of the casts.
        std::vector<Hit> newHits;
        std::vector<std::uint8_t> rayMark;
        std::vector<std::uint32_t> markedRays;
        // Per marked ray: the distance from which it is cast again [m] (0: from the vertex).
        std::vector<double> resume;
        std::vector<std::uint64_t> castBits;
        std::vector<std::uint32_t> cells;  // distinct frontier cells of an untracked cast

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
            views.clear();  // the reach and hits are per ray
            rayMark.assign(static_cast<std::size_t>(n), 0);
            resume.assign(static_cast<std::size_t>(n), 0.0);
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

        static bool testBit(const std::vector<std::uint64_t> &bits, std::size_t b)
        {
            return ((bits[b >> 6] >> (b & 63u)) & 1u) != 0;
        }

        /** OR into \a out the blocks of \a in and their eight neighbours (a row-major bit set; a shift across a
            row's end sets a bit of the next row's other end, which only adds blocks). */
        void dilateInto(const std::vector<std::uint64_t> &in, std::vector<std::uint64_t> &out) const
        {
            const std::size_t nw = blockWords;
            const auto bx = static_cast<std::size_t>(blocksX);
            const std::size_t blocks = bx * static_cast<std::size_t>(blocksY);
            // Horizontal: in | in << 1 | in >> 1 (with the carries between words).
            horizontal_.resize(nw);
            for (std::size_t w = 0; w < nw; ++w)
            {
                const std::uint64_t v = in[w];
                const std::uint64_t lo = w > 0 ? in[w - 1] >> 63 : 0;
                const std::uint64_t hi = w + 1 < nw ? in[w + 1] << 63 : 0;
                horizontal_[w] = v | (v << 1) | lo | (v >> 1) | hi;
            }
            // Vertical: shifts by one row of blocks (bx bits).
            const std::size_t ws = bx >> 6, bs = bx & 63u;
            for (std::size_t w = 0; w < nw; ++w)
            {
                std::uint64_t acc = horizontal_[w];
                // up: bit b gets bit b - bx
                if (w >= ws)
                {
                    const std::size_t s = w - ws;
                    std::uint64_t x = horizontal_[s] << bs;
                    if (bs != 0 && s > 0)
                        x |= horizontal_[s - 1] >> (64 - bs);
                    acc |= x;
                }
                // down: bit b gets bit b + bx
                if (w + ws < nw)
                {
                    const std::size_t s = w + ws;
                    std::uint64_t x = horizontal_[s] >> bs;
                    if (bs != 0 && s + 1 < nw)
                        x |= horizontal_[s + 1] << (64 - bs);
                    acc |= x;
                }
                out[w] |= acc;
            }
            if (blocks % 64 != 0)
                out[nw - 1] &= (std::uint64_t{1} << (blocks % 64)) - 1;
        }

        /** Record that cells in [lo, hi] (inside one block) changed; \a grow: one of them may have turned Free or
            Unknown. */
        void markChanged(const Index &lo, const Index &hi, bool grow)
        {
            const std::size_t b = blockOf(lo.x(), lo.y());
            const std::uint64_t bit = std::uint64_t{1} << (b & 63u);
            if (grow && (growBits[b >> 6] & bit) == 0)
            {
                if (growBits[b >> 6] == 0)
                    growWords.push_back(b >> 6);
                growBits[b >> 6] |= bit;
            }
            if ((dirtyBits[b >> 6] & bit) == 0)
            {
                if (dirtyBits[b >> 6] == 0)
                    dirtyWords.push_back(b >> 6);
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

        void clearDirty()
        {
            for (const std::size_t w : dirtyWords)
                dirtyBits[w] = 0;
            for (const std::size_t w : growWords)
                growBits[w] = 0;
            dirtyWords.clear();
            growWords.clear();
            dirtyList.clear();
        }

        void startTracking(const OccupancyGrid &grid, const FrontierOptions &options)
        {
            const GridGeometry &g = grid.geometry();
            tracking = true;
            firstTrackedCall = true;
            trackedGeometry = g;
            blocksX = (g.width + magic::reopenBlockSize - 1) / magic::reopenBlockSize;
            blocksY = (g.height + magic::reopenBlockSize - 1) / magic::reopenBlockSize;
            const std::size_t blocks = static_cast<std::size_t>(blocksX) * static_cast<std::size_t>(blocksY);
            blockWords = (blocks + 63) / 64;
            dirtyBits.assign(blockWords, 0);
            growBits.assign(blockWords, 0);
            growWords.clear();
            dirtyMin.assign(blocks, Index(0, 0));
            dirtyMax.assign(blocks, Index(-1, -1));
            dirtyList.clear();
            dirtyWords.clear();
            castBits.assign(blockWords, 0);
            views.clear();
            if (options.reopen == ReopenPolicy::TrackGrid)
            {
                shadow.resize(g.cellCount());
                for (std::size_t i = 0; i < shadow.size(); ++i)
                    shadow[i] = static_cast<std::uint8_t>(grid.state(i));
            }
            else
                shadow.clear();
            const int fb = magic::frontierBlockSize;
            fBlocksX = (g.width + fb - 1) / fb;
            fBlocksY = (g.height + fb - 1) / fb;
            const std::size_t fBlocks = static_cast<std::size_t>(fBlocksX) * static_cast<std::size_t>(fBlocksY);
            blockCells.assign(fBlocks, {});
            placeInBlock.assign(g.cellCount(), 0);
            fBlockStamp.assign(fBlocks, 0);
            fBlockReported.assign(fBlocks, 0);
            fStamp = 0;
            frontierFlag.assign(g.cellCount(), 0);
            newFrontier.clear();
            const int fn = neighbourCount(options.frontierConnectivity);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const Index c(x, y);
                    const std::size_t i = g.linear(c);
                    if (grid.state(i) == CellState::Free && freeCellIsFrontier(grid, g, c, i, fn))
                    {
                        frontierFlag[i] = 1;
                        addFrontierCell(frontierBlockOf(x, y), i);
                    }
                }
        }

        void addFrontierCell(std::size_t b, std::size_t i)
        {
            placeInBlock[i] = static_cast<std::uint32_t>(blockCells[b].size());
            blockCells[b].push_back(static_cast<std::uint32_t>(i));
        }

        std::size_t frontierBlockOf(int x, int y) const
        {
            return static_cast<std::size_t>(y / magic::frontierBlockSize) * static_cast<std::size_t>(fBlocksX) +
                   static_cast<std::size_t>(x / magic::frontierBlockSize);
        }

        /** Test again the cells of the changed boxes (grown by one cell: a cell's frontier test reads its
            neighbours) for being frontier cells; those that became one go to newFrontier. */
        void updateFrontierMap(const OccupancyGrid &grid, const FrontierOptions &options, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            const int fn = neighbourCount(options.frontierConnectivity);
            newFrontier.clear();
            for (const std::size_t b : dirtyList)
            {
                const int x0 = std::max(dirtyMin[b].x() - 1, 0), y0 = std::max(dirtyMin[b].y() - 1, 0);
                const int x1 = std::min(dirtyMax[b].x() + 1, g.width - 1);
                const int y1 = std::min(dirtyMax[b].y() + 1, g.height - 1);
                for (int y = y0; y <= y1; ++y)
                    for (int x = x0; x <= x1; ++x)
                    {
                        ++stats.cellsVisited;
                        const Index c(x, y);
                        const std::size_t i = g.linear(c);
                        const std::uint8_t f =
                            grid.state(i) == CellState::Free && freeCellIsFrontier(grid, g, c, i, fn) ? 1 : 0;
                        if (f == frontierFlag[i])
                            continue;
                        frontierFlag[i] = f;
                        if (f != 0)
                        {
                            addFrontierCell(frontierBlockOf(x, y), i);
                            newFrontier.push_back(static_cast<std::uint32_t>(i));
                        }
                        else
                        {
                            // Swap-remove from its block's list.
                            std::vector<std::uint32_t> &list = blockCells[frontierBlockOf(x, y)];
                            const std::uint32_t place = placeInBlock[i];
                            list[place] = list.back();
                            placeInBlock[list[place]] = place;
                            list.pop_back();
                        }
                    }
            }
        }

        /** Start the call's cache of the frontier blocks. */
        void beginFrontierBlocks()
        {
            if (++fStamp == 0)
            {
                std::fill(fBlockStamp.begin(), fBlockStamp.end(), 0u);
                fStamp = 1;
            }
            triggeredBlocks.clear();
            clusterTriggered.clear();
        }

        std::uint8_t &frontierBlockState(std::size_t b)
        {
            if (fBlockStamp[b] != fStamp)
            {
                fBlockStamp[b] = fStamp;
                fBlockReported[b] = 0;
            }
            return fBlockReported[b];
        }

        /** Is the frontier cell \a i (by the map) in a reported cluster (classifying it when minClusterSize > 1)? */
        bool cellReported(const OccupancyGrid &grid, std::size_t i, const FrontierOptions &options,
                          FrontierStats &stats)
        {
            if (options.minClusterSize <= 1)
                return true;  // every frontier cell is in a reported cluster
            const int id = labels.classify(grid, grid.geometry().fromLinear(i), i, options, stats);
            return id >= 0 && labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize;
        }

        /** The re-check triggers: the frontier blocks of every reported cluster with a cell in newFrontier (a
            reported cluster without one is made of cells that were frontier cells at the previous call, so it is
            part of a cluster that was reported then: it cannot make a skipped vertex see more). */
        void collectTriggers(const OccupancyGrid &grid, const FrontierOptions &options, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            auto trigger = [&](int x, int y)
            {
                const std::size_t b = frontierBlockOf(x, y);
                std::uint8_t &state = frontierBlockState(b);
                if ((state & 4u) == 0)
                {
                    state = static_cast<std::uint8_t>(state | 4u);
                    triggeredBlocks.push_back(b);
                }
            };
            for (const std::uint32_t i : newFrontier)
            {
                if (frontierFlag[i] == 0)
                    continue;
                const Index c = g.fromLinear(i);
                if (options.minClusterSize <= 1)
                {
                    // Every frontier cell is reported: a new one is the only thing a skipped vertex may now see.
                    trigger(c.x(), c.y());
                    continue;
                }
                const int id = labels.classify(grid, c, i, options, stats);
                if (id < 0)
                    continue;
                const auto cid = static_cast<std::size_t>(id);
                const auto &clusterCells = labels.clusters()[cid];
                if (clusterCells.size() < options.minClusterSize)
                    continue;
                if (cid >= clusterTriggered.size())
                    clusterTriggered.resize(cid + 1, 0);
                if (clusterTriggered[cid] != 0)
                    continue;
                clusterTriggered[cid] = 1;
                for (const Index &cell : clusterCells)
                    trigger(cell.x(), cell.y());
            }
        }

        /** Bounds of frontier block \a b [m]. */
        void frontierBlockRect(const GridGeometry &g, std::size_t b, Position &lo, Position &hi) const
        {
            const double side = g.resolution * magic::frontierBlockSize;
            const auto bx = static_cast<double>(b % static_cast<std::size_t>(fBlocksX));
            const auto by = static_cast<double>(b / static_cast<std::size_t>(fBlocksX));
            lo = g.origin + side * Position(bx, by);
            hi = lo + Position(side, side);
        }

        /** The scope test's radius: scopeRadius, with a margin for rounding (a larger radius only casts more). */
        static double scopeTestRadius(const FrontierOptions &options)
        {
            return options.scopeRadius * (1.0 + 1e-9) + 1e-9;
        }

        /** Does a triggered block meet the scope disc of \a p? */
        bool triggeredNear(const GridGeometry &g, const Position &p, const FrontierOptions &options) const
        {
            const double radius = scopeTestRadius(options);
            Position lo, hi;
            for (const std::size_t b : triggeredBlocks)
            {
                frontierBlockRect(g, b, lo, hi);
                if (distanceToRect(p, lo, hi) <= radius)
                    return true;
            }
            return false;
        }

        /** The frontier blocks that may hold a cell within \a radius of \a p: [bx0, bx1] x [by0, by1] (empty when
            bx0 > bx1 or by0 > by1, or \a p is not finite). */
        void frontierBlockRange(const GridGeometry &g, const Position &p, double radius, int &bx0, int &bx1, int &by0,
                                int &by1) const
        {
            bx0 = by0 = 0;
            bx1 = by1 = -1;
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
                return;
            const double side = g.resolution * magic::frontierBlockSize;
            auto range = [&](double lo, double hi, int count, int &from, int &to)
            {
                from = static_cast<int>(std::clamp(std::floor(lo / side), -1.0, static_cast<double>(count)));
                to = static_cast<int>(std::clamp(std::floor(hi / side), -1.0, static_cast<double>(count)));
                from = std::max(from, 0);
                to = std::min(to, count - 1);
            };
            range(p.x() - radius - g.origin.x(), p.x() + radius - g.origin.x(), fBlocksX, bx0, bx1);
            range(p.y() - radius - g.origin.y(), p.y() + radius - g.origin.y(), fBlocksY, by0, by1);
        }

        /** Is cell \a i within \a radius of \a p (distance from p to the cell's square)? */
        static bool cellWithin(const GridGeometry &g, std::size_t i, const Position &p, double radius)
        {
            const Index c = g.fromLinear(i);
            const double half = 0.5 * g.resolution;
            const Position centre = g.cellCenter(c);
            const double dx = std::max(std::abs(p.x() - centre.x()) - half, 0.0);
            const double dy = std::max(std::abs(p.y() - centre.y()) - half, 0.0);
            return dx * dx + dy * dy <= radius * radius;
        }

        /** The scope test: is a frontier cell of a reported cluster (by the frontier-cell map) within scopeRadius
            of \a p? Every cell a ray from p passes is, so when none is, p sees no reported cluster. */
        bool reportedInScope(const OccupancyGrid &grid, const Position &p, const FrontierOptions &options,
                             FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            const double radius = scopeTestRadius(options);
            int bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;
            frontierBlockRange(g, p, radius, bx0, bx1, by0, by1);
            for (int by = by0; by <= by1; ++by)
                for (int bx = bx0; bx <= bx1; ++bx)
                {
                    const std::size_t b =
                        static_cast<std::size_t>(by) * static_cast<std::size_t>(fBlocksX) + static_cast<std::size_t>(bx);
                    const std::vector<std::uint32_t> &list = blockCells[b];
                    if (list.empty())
                        continue;
                    Position lo, hi;
                    frontierBlockRect(g, b, lo, hi);
                    if (distanceToRect(p, lo, hi) > radius)
                        continue;
                    std::uint8_t &state = frontierBlockState(b);
                    if ((state & 1u) == 0)
                    {
                        // Cache: does the block hold a cell of a reported cluster?
                        bool any = false;
                        for (std::size_t k = 0; k < list.size() && !any; ++k)
                        {
                            ++stats.cellsVisited;
                            any = cellReported(grid, list[k], options, stats);
                        }
                        state = static_cast<std::uint8_t>(state | 1u | (any ? 2u : 0u));
                    }
                    if ((state & 2u) == 0)
                        continue;
                    const double fx = std::max(std::abs(p.x() - lo.x()), std::abs(p.x() - hi.x()));
                    const double fy = std::max(std::abs(p.y() - lo.y()), std::abs(p.y() - hi.y()));
                    if (std::hypot(fx, fy) <= radius)
                        return true;  // the whole block is within the scope
                    for (const std::uint32_t i : list)
                    {
                        ++stats.cellsVisited;
                        if (cellWithin(g, i, p, radius) && cellReported(grid, i, options, stats))
                            return true;
                    }
                }
            return false;
        }

        /** Close \a view without casting (no reported cluster within its scope): nothing is kept. */
        static void skip(View &view, const Position &p)
        {
            view.kind = View::Skipped;
            view.position = p;
            view.leftOpen = false;
            view.blind = false;
            std::vector<float>().swap(view.reach);
            std::vector<Hit>().swap(view.hits);
            std::vector<std::uint32_t>().swap(view.cells);
            std::vector<std::uint64_t>().swap(view.watch);
        }

        /** Would update() cast rays of \a view (its watch set meets a block of the changes it follows)? */
        bool needsUpdate(const View &view, bool growOnly) const
        {
            const std::vector<std::uint64_t> &bitSet = growOnly ? growBits : dirtyBits;
            const std::vector<std::size_t> &words = growOnly ? growWords : dirtyWords;
            return view.kind == View::Cast && !words.empty() && watchMeets(view, bitSet, words);
        }

        /** TrackGrid: mark the cells whose state differs from the previous call's (64 cells at a time). */
        void diffGrid(const OccupancyGrid &grid, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            const std::size_t n = g.cellCount();
            constexpr std::size_t chunk = 64;
            const auto w = static_cast<std::size_t>(g.width);
            for (std::size_t c0 = 0; c0 < n; c0 += chunk)
            {
                const std::size_t c1 = std::min(n, c0 + chunk);
                unsigned diff = 0;
                for (std::size_t i = c0; i < c1; ++i)
                    diff |= static_cast<unsigned>(static_cast<std::uint8_t>(grid.state(i)) ^ shadow[i]);
                if (diff == 0)
                    continue;
                for (std::size_t i = c0; i < c1; ++i)
                {
                    const auto s = static_cast<std::uint8_t>(grid.state(i));
                    if (s == shadow[i])
                        continue;
                    shadow[i] = s;
                    const bool grow = s != static_cast<std::uint8_t>(CellState::Occupied);
                    if (grow)
                        ++stats.changedCells;
                    const Index c(static_cast<int>(i % w), static_cast<int>(i / w));
                    markChanged(c, c, grow);
                }
            }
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

        /** OccupancyGrid::isFrontier() for a Free cell \a c (linear \a i), inlined. */
        static bool freeCellIsFrontier(const OccupancyGrid &grid, const GridGeometry &g, const Index &c,
                                       std::size_t i, int neighbours)
        {
            const auto w = static_cast<std::size_t>(g.width);
            const auto unknown = [&](std::size_t j) { return grid.state(j) == CellState::Unknown; };
            if (c.x() + 1 < g.width && unknown(i + 1))
                return true;
            if (c.x() > 0 && unknown(i - 1))
                return true;
            if (c.y() + 1 < g.height && unknown(i + w))
                return true;
            if (c.y() > 0 && unknown(i - w))
                return true;
            if (neighbours == 4)
                return false;
            for (int k = 4; k < 8; ++k)
            {
                const Index nb(c.x() + neighbourDx[k], c.y() + neighbourDy[k]);
                if (g.contains(nb) && grid.state(g.linear(nb)) == CellState::Unknown)
                    return true;
            }
            return false;
        }

        /** Cast the rays \a rays (all when null) from \a p, each from resume[k] on when \a rays is given (from the
            vertex when 0): their frontier cells go to newHits; with \a view, the rays' reach and the blocks they
            visit (castBits) are recorded. */
        void castRays(const OccupancyGrid &grid, const Position &p, const std::vector<std::uint32_t> *rays,
                      View *view, const FrontierOptions &options, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            const int fn = neighbourCount(options.frontierConnectivity);
            const auto n = static_cast<std::uint32_t>(directions.size());
            const std::uint32_t count = rays != nullptr ? static_cast<std::uint32_t>(rays->size()) : n;
            for (std::uint32_t r = 0; r < count; ++r)
            {
                const std::uint32_t k = rays != nullptr ? (*rays)[r] : r;
                const double from = rays != nullptr ? resume[k] : 0.0;
                const double length = options.scopeRadius - from;
                double tLast = 0.0;
                std::size_t lastBlock = std::numeric_limits<std::size_t>::max();
                const Position &d = directions[k];
                // From the vertex exactly as the model says; a resumed ray follows the same line from a point on it.
                const Position a = from > 0.0 ? Position(p + from * d) : p;
                traverseSegment(g, a, p + options.scopeRadius * d,
                                [&](const Index &c, double, double tExit)
                                {
                                    ++stats.cellsVisited;
                                    tLast = tExit;
                                    if (view != nullptr)
                                    {
                                        const std::size_t b = blockOf(c.x(), c.y());
                                        if (b != lastBlock)
                                        {
                                            setBit(castBits, b);
                                            lastBlock = b;
                                        }
                                    }
                                    const std::size_t i = g.linear(c);
                                    if (grid.state(i) != CellState::Free)
                                        return false;
                                    if (freeCellIsFrontier(grid, g, c, i, fn))
                                        newHits.push_back({k, static_cast<std::uint32_t>(i),
                                                           static_cast<float>(from + tExit * length)});
                                    return true;
                                });
                if (view != nullptr)
                    view->reach[k] = static_cast<float>(from + tLast * length);
            }
        }

        /** The distinct cells of \a hits into \a out. */
        void distinctCells(const std::vector<Hit> &hits, std::vector<std::uint32_t> &out)
        {
            out.clear();
            const std::uint32_t stamp = nextSeenStamp();
            for (const Hit &h : hits)
                if (seen[h.cell] != stamp)
                {
                    seen[h.cell] = stamp;
                    out.push_back(h.cell);
                }
        }

        /** A full cast of \a view from \a p: everything recorded anew. */
        void fullCast(const OccupancyGrid &grid, View &view, const Position &p, const FrontierOptions &options,
                      FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            view.position = p;
            view.hits.clear();
            view.cells.clear();
            view.watch.assign(blockWords, 0);
            const auto start = g.worldToCell(p);
            if (!start)
            {
                view.kind = View::Outside;
                view.reach.clear();
                return;
            }
            view.kind = View::Cast;
            std::fill(castBits.begin(), castBits.end(), std::uint64_t{0});
            setBit(castBits, blockOf(start->x(), start->y()));
            view.blind = grid.state(*start) != CellState::Free;
            if (view.blind)
                view.reach.clear();
            else
            {
                view.reach.assign(directions.size(), 0.0f);
                newHits.clear();
                castRays(grid, p, nullptr, &view, options, stats);
                view.hits.swap(newHits);
                distinctCells(view.hits, view.cells);
            }
            dilateInto(castBits, view.watch);
        }

        /** Mark (in markedRays) the rays of \a view whose cells, up to the one that stopped them, may have changed
            or have a changed neighbour: those that enter the box of a dirty block's changes grown by one cell.
            Returns true when the position itself is in such a box (all rays). */
        bool affectedRays(const GridGeometry &g, const View &view, const std::vector<std::uint64_t> &bitSet,
                          const std::vector<std::size_t> &words)
        {
            markedRays.clear();
            const Position &p = view.position;
            const std::size_t n = directions.size();
            const double twoPi = 2.0 * M_PI, perRadian = static_cast<double>(n) / twoPi;
            for (const std::size_t w : words)
            {
                std::uint64_t bits = view.watch[w] & bitSet[w];
                while (bits != 0)
                {
                    const std::size_t b = w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits));
                    bits &= bits - 1;
                    const Position lo = g.origin + g.resolution * (dirtyMin[b] - 1).cast<double>().matrix();
                    const Position hi = g.origin + g.resolution * (dirtyMax[b] + 2).cast<double>().matrix();
                    if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y())
                        return true;
                    const double d = distanceToRect(p, lo, hi) - 1e-6;
                    const Position centre = 0.5 * (lo + hi);
                    const double a0 = std::atan2(centre.y() - p.y(), centre.x() - p.x());
                    double dMin = 0.0, dMax = 0.0;
                    for (const Position &corner : {lo, hi, Position(lo.x(), hi.y()), Position(hi.x(), lo.y())})
                    {
                        const double da =
                            std::remainder(std::atan2(corner.y() - p.y(), corner.x() - p.x()) - a0, twoPi);
                        dMin = std::min(dMin, da);
                        dMax = std::max(dMax, da);
                    }
                    const auto kFrom = static_cast<long long>(std::ceil((a0 + dMin) * perRadian - 1e-6));
                    const auto kTo = static_cast<long long>(std::floor((a0 + dMax) * perRadian + 1e-6));
                    const auto nn = static_cast<long long>(n);
                    for (long long kk = kFrom; kk <= kTo; ++kk)
                    {
                        const auto k = static_cast<std::size_t>(((kk % nn) + nn) % nn);
                        const double reach = static_cast<double>(view.reach[k]);
                        if (reach < d)
                            continue;
                        // Where the ray enters the box (slab test); it is affected when that is within its reach.
                        const Position &u = directions[k];
                        double tIn = 0.0, tOut = reach + 1e-6;
                        for (int axis = 0; axis < 2 && tIn <= tOut; ++axis)
                        {
                            const double o = p[axis], du = u[axis], l = lo[axis], h = hi[axis];
                            if (std::abs(du) < 1e-15)
                            {
                                if (o < l || o > h)
                                    tIn = tOut + 1.0;
                                continue;
                            }
                            const double t1 = (l - o) / du, t2 = (h - o) / du;
                            tIn = std::max(tIn, std::min(t1, t2));
                            tOut = std::min(tOut, std::max(t1, t2));
                        }
                        if (tIn > tOut)
                            continue;
                        // Cast again from one cell before the box: the cells before it did not change and have no
                        // changed neighbour.
                        const double from = std::max(0.0, tIn - g.resolution);
                        if (rayMark[k] == 0)
                        {
                            rayMark[k] = 1;
                            resume[k] = from;
                            markedRays.push_back(static_cast<std::uint32_t>(k));
                        }
                        else
                            resume[k] = std::min(resume[k], from);
                    }
                }
            }
            return false;
        }

        /** Does \a view's watch set meet a block of \a bitSet (non-zero words \a words)? */
        static bool watchMeets(const View &view, const std::vector<std::uint64_t> &bitSet,
                               const std::vector<std::size_t> &words)
        {
            for (const std::size_t w : words)
                if ((view.watch[w] & bitSet[w]) != 0)
                    return true;
            return false;
        }

        /** Bring \a view up to date with the changes (with \a growOnly, only with the blocks of growing changes:
            the view then stays a superset of what the vertex sees); returns true when rays were cast. */
        bool update(const OccupancyGrid &grid, View &view, bool growOnly, const FrontierOptions &options,
                    FrontierStats &stats)
        {
            const std::vector<std::uint64_t> &bitSet = growOnly ? growBits : dirtyBits;
            const std::vector<std::size_t> &words = growOnly ? growWords : dirtyWords;
            if (view.kind != View::Cast || words.empty() || !watchMeets(view, bitSet, words))
                return false;
            const GridGeometry &g = grid.geometry();
            if (view.blind || affectedRays(g, view, bitSet, words))
            {
                for (const std::uint32_t k : markedRays)
                    rayMark[k] = 0;
                fullCast(grid, view, view.position, options, stats);
                return true;
            }
            if (markedRays.empty())
                return false;
            std::fill(castBits.begin(), castBits.end(), std::uint64_t{0});
            newHits.clear();
            castRays(grid, view.position, &markedRays, &view, options, stats);
            // Drop the old hits of the recast rays past where they were cast again from, add the new ones.
            std::size_t kept = 0;
            for (const Hit &h : view.hits)
                if (rayMark[h.ray] == 0 || static_cast<double>(h.exit) <= resume[h.ray])
                    view.hits[kept++] = h;
            view.hits.resize(kept);
            view.hits.insert(view.hits.end(), newHits.begin(), newHits.end());
            for (const std::uint32_t k : markedRays)
                rayMark[k] = 0;
            distinctCells(view.hits, view.cells);
            dilateInto(castBits, view.watch);
            return true;
        }

        /** Is one of \a seenCells in a reported cluster (classifying it)? */
        bool anyReported(const OccupancyGrid &grid, const std::vector<std::uint32_t> &seenCells,
                         const FrontierOptions &options, FrontierStats &stats)
        {
            const GridGeometry &g = grid.geometry();
            for (const std::uint32_t i : seenCells)
            {
                const int id = labels.classify(grid, g.fromLinear(i), i, options, stats);
                if (id >= 0 && labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize)
                    return true;
            }
            return false;
        }

        /** Classify the distinct frontier cells \a seenCells of vertex \a v (growing their clusters): records the
            clusters seen (touched, clusterVisible, clusterVertices); returns the gain and whether it sees a
            reported cluster. */
        std::size_t evaluate(const OccupancyGrid &grid, std::size_t v, const std::vector<std::uint32_t> &seenCells,
                             const FrontierOptions &options, FrontierStats &stats, bool &seesReported)
        {
            const GridGeometry &g = grid.geometry();
            touched.clear();
            for (const std::uint32_t i : seenCells)
            {
                const int id = labels.classify(grid, g.fromLinear(i), i, options, stats);
                if (id < 0)
                    continue;  // no longer a frontier cell (Notified: a change not reported)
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
            }
            std::size_t gain = 0;
            seesReported = false;
            const auto &clusters = labels.clusters();
            for (const int id : touched)
            {
                const auto cid = static_cast<std::size_t>(id);
                clusterVertices[cid].push_back(v);
                if (clusters[cid].size() >= options.minClusterSize)
                {
                    gain += clusterVisible[cid];
                    seesReported = true;
                }
            }
            return gain;
        }

        /** A change within scopeRadius + sqrt(2) resolution of \a p (for vertices closed by someone else)? */
        bool dirtyWithinReach(const GridGeometry &g, const Position &p, const FrontierOptions &options) const
        {
            const double reach = options.scopeRadius + std::sqrt(2.0) * g.resolution * 1.001;
            for (const std::size_t b : dirtyList)
            {
                const Position lo = g.origin + g.resolution * dirtyMin[b].cast<double>().matrix();
                const Position hi = g.origin + g.resolution * (dirtyMax[b] + 1).cast<double>().matrix();
                if (distanceToRect(p, lo, hi) <= reach)
                    return true;
            }
            return false;
        }

    private:
        mutable std::vector<std::uint64_t> horizontal_;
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
            return;  // the next call re-opens every closed vertex and casts every view anyway
        const GridGeometry &g = m.trackedGeometry;
        const int x0 = std::max(min.x(), 0), y0 = std::max(min.y(), 0);
        const int x1 = std::min(max.x(), g.width - 1), y1 = std::min(max.y(), g.height - 1);
        if (x0 > x1 || y0 > y1)
            return;
        const int b = magic::reopenBlockSize;
        for (int by = y0 / b; by <= y1 / b; ++by)
            for (int bx = x0 / b; bx <= x1 / b; ++bx)
                m.markChanged(Index(std::max(x0, bx * b), std::max(y0, by * b)),
                              Index(std::min(x1, bx * b + b - 1), std::min(y1, by * b + b - 1)), true);
    }

    void SrmFrontierDetector::reset()
    {
        impl_->tracking = false;
        impl_->views.clear();
        impl_->dirtyList.clear();
        impl_->dirtyWords.clear();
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

        const std::size_t n = roadMap.vertexCount();
        result.vertexGain.assign(n, 0.0);
        const bool tracked = options_.pruning && options_.reopen != ReopenPolicy::Never;
        if (tracked)
        {
            if (!m.tracking || m.trackedGeometry != g)
                m.startTracking(grid, options_);
            else
            {
                m.firstTrackedCall = false;
                if (options_.reopen == ReopenPolicy::TrackGrid)
                    m.diffGrid(grid, stats);
            }
            if (m.views.size() > n)
                m.views.resize(n);
            m.views.resize(n);
            m.updateFrontierMap(grid, options_, stats);
            m.beginFrontierBlocks();
            m.collectTriggers(grid, options_, stats);
        }

        for (std::size_t v = 0; v < n; ++v)
        {
            RoadMapVertex &vertex = roadMap.vertex(v);
            if (!tracked)
            {
                // No views kept: cast every ray of every (open) vertex.
                if (options_.pruning && !vertex.open)
                {
                    vertex.informationGain = 0.0;
                    continue;
                }
                ++stats.verticesChecked;
                m.newHits.clear();
                const auto start = g.worldToCell(vertex.position);
                if (start && grid.state(*start) == CellState::Free)
                    m.castRays(grid, vertex.position, nullptr, nullptr, options_, stats);
                m.distinctCells(m.newHits, m.cells);
                bool seesReported = false;
                const std::size_t gain = m.evaluate(grid, v, m.cells, options_, stats, seesReported);
                result.vertexGain[v] = static_cast<double>(gain);
                vertex.informationGain = static_cast<double>(gain);
                if (!seesReported && options_.pruning)
                {
                    vertex.open = false;
                    ++stats.verticesClosed;
                }
                continue;
            }

            Impl::View &view = m.views[v];
            const bool wasOpen = vertex.open;
            if (view.kind != Impl::View::None && !(view.position == vertex.position))
                view.kind = Impl::View::None;  // not the vertex this view was cast for
            const bool ours = view.kind != Impl::View::None && !view.leftOpen;
            if (!wasOpen && !ours)
            {
                // Closed by someone else: re-opened on the first call, or on a change within its reach.
                if (!m.firstTrackedCall && !m.dirtyWithinReach(g, vertex.position, options_))
                {
                    vertex.informationGain = 0.0;
                    continue;
                }
                vertex.open = true;
                ++stats.verticesReopened;
                view.kind = Impl::View::None;
            }
            // The scope test: a vertex with no frontier cell of a reported cluster within scopeRadius sees none; it
            // is closed without casting, and re-checked when a reported cluster with a new cell comes near.
            auto skipped = [&]
            {
                Impl::skip(view, vertex.position);
                if (vertex.open)
                    ++stats.verticesClosed;
                vertex.open = false;
                vertex.informationGain = 0.0;
            };
            bool cast = false;
            if (view.kind == Impl::View::Skipped)
            {
                if (!m.triggeredNear(g, vertex.position, options_) ||
                    !m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                m.fullCast(grid, view, vertex.position, options_, stats);
                cast = true;
            }
            else if (view.kind == Impl::View::None)
            {
                if (!m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                m.fullCast(grid, view, vertex.position, options_, stats);
                cast = true;
            }
            else
            {
                // A closed vertex follows only the growing changes: its view may keep cells it no longer sees, so
                // when that superset meets a reported cluster, it is cast again in full before being re-opened.
                const bool closed = !vertex.open;
                if (m.needsUpdate(view, closed) && !m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                cast = m.update(grid, view, closed, options_, stats);
                if (closed && m.anyReported(grid, view.cells, options_, stats))
                {
                    m.fullCast(grid, view, vertex.position, options_, stats);
                    cast = true;
                }
            }
            if (cast)
            {
                ++stats.verticesChecked;
                if (!vertex.open)
                    ++stats.verticesRechecked;
            }
            bool seesReported = false;
            const std::size_t gain = m.evaluate(grid, v, view.cells, options_, stats, seesReported);
            if (seesReported && !vertex.open)
                ++stats.verticesReopened;
            if (!seesReported && vertex.open)
                ++stats.verticesClosed;
            vertex.open = seesReported;
            view.leftOpen = seesReported;
            result.vertexGain[v] = static_cast<double>(gain);
            vertex.informationGain = static_cast<double>(gain);
        }
        if (tracked)
            m.clearDirty();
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
