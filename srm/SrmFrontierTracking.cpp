/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// SrmFrontierDetector, what it learns of the map changes (SrmFrontierDetectorImpl.h): the changed blocks
// (TrackGrid: by diffing the grid with its copy), the frontier-cell map, the re-check triggers and the scope test.

#include "SrmFrontierDetectorImpl.h"

#include <algorithm>
#include <cmath>

#include "srm/OccupancyGrid.h"

namespace srm
{
    using detail::distanceToRect;
    using detail::neighbourCount;

    void SrmFrontierDetector::Impl::markChanged(const Index &lo, const Index &hi, bool grow)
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

    void SrmFrontierDetector::Impl::clearDirty()
    {
        for (const std::size_t w : dirtyWords)
            dirtyBits[w] = 0;
        for (const std::size_t w : growWords)
            growBits[w] = 0;
        dirtyWords.clear();
        growWords.clear();
        dirtyList.clear();
    }

    void SrmFrontierDetector::Impl::startTracking(const OccupancyGrid &grid, const FrontierOptions &options)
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
        codesValid = options.reopen == ReopenPolicy::TrackGrid;
        if (codesValid)
            cellCode.assign(g.cellCount(), 0);
        else
            std::vector<std::uint8_t>().swap(cellCode);
        const int fn = neighbourCount(options.frontierConnectivity);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const Index c(x, y);
                const std::size_t i = g.linear(c);
                const bool free = grid.state(i) == CellState::Free;
                if (free && freeCellIsFrontier(grid, g, c, i, fn))
                {
                    frontierFlag[i] = 1;
                    addFrontierCell(frontierBlockOf(x, y), i);
                }
                if (codesValid)
                    cellCode[i] = static_cast<std::uint8_t>((free ? 0 : cellBlocks) | frontierFlag[i]);
            }
    }

    void SrmFrontierDetector::Impl::updateFrontierMap(const OccupancyGrid &grid, const FrontierOptions &options,
                                                      FrontierStats &stats)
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
                    const bool free = grid.state(i) == CellState::Free;
                    const std::uint8_t f = free && freeCellIsFrontier(grid, g, c, i, fn) ? 1 : 0;
                    if (codesValid)
                        cellCode[i] = static_cast<std::uint8_t>((free ? 0 : cellBlocks) | f);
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

    void SrmFrontierDetector::Impl::beginFrontierBlocks()
    {
        if (++fStamp == 0)
        {
            std::fill(fBlockStamp.begin(), fBlockStamp.end(), 0u);
            fStamp = 1;
        }
        triggeredBlocks.clear();
        clusterTriggered.clear();
    }

    bool SrmFrontierDetector::Impl::cellReported(const OccupancyGrid &grid, std::size_t i,
                                                 const FrontierOptions &options, FrontierStats &stats)
    {
        if (options.minClusterSize <= 1)
            return true;  // every frontier cell is in a reported cluster
        const int id = labels.classify(grid, grid.geometry().fromLinear(i), i, options, stats);
        return id >= 0 && labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize;
    }

    void SrmFrontierDetector::Impl::collectTriggers(const OccupancyGrid &grid, const FrontierOptions &options,
                                                    FrontierStats &stats)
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

    void SrmFrontierDetector::Impl::frontierBlockRect(const GridGeometry &g, std::size_t b, Position &lo,
                                                      Position &hi) const
    {
        const double side = g.resolution * magic::frontierBlockSize;
        const auto bx = static_cast<double>(b % static_cast<std::size_t>(fBlocksX));
        const auto by = static_cast<double>(b / static_cast<std::size_t>(fBlocksX));
        lo = g.origin + side * Position(bx, by);
        hi = lo + Position(side, side);
    }

    bool SrmFrontierDetector::Impl::triggeredNear(const GridGeometry &g, const Position &p,
                                                  const FrontierOptions &options) const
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

    void SrmFrontierDetector::Impl::frontierBlockRange(const GridGeometry &g, const Position &p, double radius,
                                                       int &bx0, int &bx1, int &by0, int &by1) const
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

    bool SrmFrontierDetector::Impl::cellWithin(const GridGeometry &g, std::size_t i, const Position &p, double radius)
    {
        const Index c = g.fromLinear(i);
        const double half = 0.5 * g.resolution;
        const Position centre = g.cellCenter(c);
        const double dx = std::max(std::abs(p.x() - centre.x()) - half, 0.0);
        const double dy = std::max(std::abs(p.y() - centre.y()) - half, 0.0);
        return dx * dx + dy * dy <= radius * radius;
    }

    bool SrmFrontierDetector::Impl::reportedInScope(const OccupancyGrid &grid, const Position &p,
                                                    const FrontierOptions &options, FrontierStats &stats)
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

    void SrmFrontierDetector::Impl::diffGrid(const OccupancyGrid &grid, FrontierStats &stats)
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

    bool SrmFrontierDetector::Impl::dirtyWithinReach(const GridGeometry &g, const Position &p,
                                                     const FrontierOptions &options) const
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
}  // namespace srm
