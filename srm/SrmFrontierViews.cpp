/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// SrmFrontierDetector, the views of the vertices (SrmFrontierDetectorImpl.h): ray casting around a vertex, the
// watch sets of blocks, and bringing a kept view up to date by casting again only the rays a change may affect.

#include "SrmFrontierDetectorImpl.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"

namespace srm
{
    using detail::distanceToRect;
    using detail::neighbourCount;

    void SrmFrontierDetector::Impl::setDirections(int n)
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

    void SrmFrontierDetector::Impl::dilateInto(const std::vector<std::uint64_t> &in,
                                               std::vector<std::uint64_t> &out) const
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

    void SrmFrontierDetector::Impl::skip(View &view, const Position &p)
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

    bool SrmFrontierDetector::Impl::needsUpdate(const View &view, bool growOnly) const
    {
        const std::vector<std::uint64_t> &bitSet = growOnly ? growBits : dirtyBits;
        const std::vector<std::size_t> &words = growOnly ? growWords : dirtyWords;
        return view.kind == View::Cast && !words.empty() && watchMeets(view, bitSet, words);
    }

    void SrmFrontierDetector::Impl::castRays(const OccupancyGrid &grid, const Position &p,
                                             const std::vector<std::uint32_t> *rays, View *view,
                                             const FrontierOptions &options, FrontierStats &stats)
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

    void SrmFrontierDetector::Impl::distinctCells(const std::vector<Hit> &hits, std::vector<std::uint32_t> &out)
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

    void SrmFrontierDetector::Impl::fullCast(const OccupancyGrid &grid, View &view, const Position &p,
                                             const FrontierOptions &options, FrontierStats &stats)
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

    bool SrmFrontierDetector::Impl::affectedRays(const GridGeometry &g, const View &view,
                                                 const std::vector<std::uint64_t> &bitSet,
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

    bool SrmFrontierDetector::Impl::update(const OccupancyGrid &grid, View &view, bool growOnly,
                                           const FrontierOptions &options, FrontierStats &stats)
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
}  // namespace srm
