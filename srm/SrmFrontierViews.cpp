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
        resumeEnd.assign(static_cast<std::size_t>(n), 0.0);
        rayStop.assign(static_cast<std::size_t>(n), 0.0);
        rayStopped.assign(static_cast<std::size_t>(n), 0);
    }

    void SrmFrontierDetector::Impl::castWordRange(const GridGeometry &g, const Position &p,
                                                  const FrontierOptions &options)
    {
        // The cells within scopeRadius of p on each axis (one cell of margin for rounding), clipped to the grid:
        // every cell a ray from p visits is among them, so their blocks lie between the first and the last.
        const double r = options.scopeRadius;
        auto cell = [&](double v, double o, int n)
        {
            const double c = std::floor((v - o) / g.resolution);
            return static_cast<int>(std::clamp(c, -2.0, static_cast<double>(n) + 1.0));
        };
        const int x0 = std::clamp(cell(p.x() - r, g.origin.x(), g.width) - 1, 0, g.width - 1);
        const int x1 = std::clamp(cell(p.x() + r, g.origin.x(), g.width) + 1, 0, g.width - 1);
        const int y0 = std::clamp(cell(p.y() - r, g.origin.y(), g.height) - 1, 0, g.height - 1);
        const int y1 = std::clamp(cell(p.y() + r, g.origin.y(), g.height) + 1, 0, g.height - 1);
        castW0 = blockOf(x0, y0) >> 6;
        castW1 = (blockOf(x1, y1) >> 6) + 1;
    }

    void SrmFrontierDetector::Impl::dilateInto(const std::vector<std::uint64_t> &in,
                                               std::vector<std::uint64_t> &out) const
    {
        const std::size_t nw = blockWords;
        const auto bx = static_cast<std::size_t>(blocksX);
        const std::size_t blocks = bx * static_cast<std::size_t>(blocksY);
        const std::size_t ws = bx >> 6, bs = bx & 63u;
        // \a in is zero outside [castW0, castW1): the horizontal pass is non-zero in one more word each side, the
        // vertical one in one more row of blocks (ws + 1 words) each side of that.
        const std::size_t h0 = castW0 > 0 ? castW0 - 1 : 0, h1 = std::min(nw, castW1 + 1);
        const std::size_t o0 = h0 > ws + 1 ? h0 - ws - 1 : 0, o1 = std::min(nw, h1 + ws + 1);
        // Horizontal: in | in << 1 | in >> 1 (with the carries between words).
        horizontal_.resize(nw);
        for (std::size_t w = h0; w < h1; ++w)
        {
            const std::uint64_t v = in[w];
            const std::uint64_t lo = w > 0 ? in[w - 1] >> 63 : 0;
            const std::uint64_t hi = w + 1 < nw ? in[w + 1] << 63 : 0;
            horizontal_[w] = v | (v << 1) | lo | (v >> 1) | hi;
        }
        const auto horizontal = [&](std::size_t j) { return j >= h0 && j < h1 ? horizontal_[j] : 0; };
        // Vertical: shifts by one row of blocks (bx bits).
        for (std::size_t w = o0; w < o1; ++w)
        {
            std::uint64_t acc = horizontal(w);
            // up: bit b gets bit b - bx
            if (w >= ws)
            {
                const std::size_t s = w - ws;
                std::uint64_t x = horizontal(s) << bs;
                if (bs != 0 && s > 0)
                    x |= horizontal(s - 1) >> (64 - bs);
                acc |= x;
            }
            // down: bit b gets bit b + bx
            if (w + ws < nw)
            {
                const std::size_t s = w + ws;
                std::uint64_t x = horizontal(s) >> bs;
                if (bs != 0 && s + 1 < nw)
                    x |= horizontal(s + 1) << (64 - bs);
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

    template <bool Record, bool Bounded, class Cells>
    void SrmFrontierDetector::Impl::castRaysWith(const Cells &cellTest, const GridGeometry &g, const Position &p,
                                                 const std::vector<std::uint32_t> *rays, View *view,
                                                 const FrontierOptions &options, FrontierStats &stats)
    {
        const auto n = static_cast<std::uint32_t>(directions.size());
        const std::uint32_t count = rays != nullptr ? static_cast<std::uint32_t>(rays->size()) : n;
        if (g.width <= 0 || g.height <= 0)
            return;
        const int width = g.width, height = g.height;
        // Locals, so that the loop keeps them in registers (the stores into castBits and newHits could alias them).
        const Cells test = cellTest;
        std::uint64_t *const cast = castBits.data();
        const auto blocksPerRow = static_cast<std::size_t>(blocksX);
        const auto w = static_cast<std::size_t>(width);
        constexpr double inf = std::numeric_limits<double>::infinity();
        std::size_t visited = 0;
        if (rays != nullptr)
            rayHitEnd.resize(count);
        for (std::uint32_t r = 0; r < count; ++r)
        {
            const std::uint32_t k = rays != nullptr ? (*rays)[r] : r;
            const double from = rays != nullptr ? resume[k] : 0.0;
            const double length = options.scopeRadius - from;
            // Bounded re-cast: past stopAfter [m] the ray's cells and their neighbours did not change, so once it
            // gets there (and its old cast got past it too) the rest of the ray is as the old cast left it.
            const double stopAfter = Bounded ? resumeEnd[k] : inf;
            const double oldReach = Bounded ? static_cast<double>(view->reach[k]) : 0.0;
            bool stopped = false;
            double tLast = 0.0;
            const Position &d = directions[k];
            // From the vertex exactly as the model says; a resumed ray follows the same line from a point on it.
            const Position a = from > 0.0 ? Position(p + from * d) : p;
            const Position b = p + options.scopeRadius * d;
            // The traversal of traverseSegment() (RayTracing.h, detail::GridWalk: the same cells with the same
            // parameters, corners included), specialised to the ray's test (inlined, the linear index followed step
            // by step).
            detail::GridWalk walk;
            if (walk.start(g, a, b))
            {
                const auto &[tc0, tc1, x0, y0, endX, endY, stepX, stepY, tDeltaX, tDeltaY, tMaxX0, tMaxY0,
                             maxSteps] = walk;
                int x = x0, y = y0;
                double tMaxX = tMaxX0, tMaxY = tMaxY0;
                double tEnter = tc0;
                const std::ptrdiff_t rowStep = stepY * static_cast<std::ptrdiff_t>(w);
                std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
                // One cell (cx, cy), linear index ci, entered and left at tIn, tOut: false ends the ray.
                auto visit = [&](int cx, int cy, std::size_t ci, double tIn, double tOut)
                {
                    if constexpr (Bounded)
                    {
                        // The first cell wholly past stopAfter that is not a sliver (so that the old hits can be
                        // told apart by distance) and that the old cast reached: stop before it.
                        const double dEnter = from + tIn * length;
                        if (dEnter >= stopAfter && (tOut - tIn) * length >= magic::sliver &&
                            oldReach > dEnter + 0.5 * magic::sliver)
                        {
                            stopped = true;
                            rayStop[k] = dEnter;
                            return false;
                        }
                    }
                    ++visited;
                    tLast = tOut;
                    if constexpr (Record)
                    {
                        // cx, cy >= 0 here: unsigned division, a shift.
                        const std::size_t blk =
                            static_cast<std::size_t>(static_cast<unsigned>(cy) / magic::reopenBlockSize) * blocksPerRow +
                            static_cast<std::size_t>(static_cast<unsigned>(cx) / magic::reopenBlockSize);
                        // Unconditionally: a branch on "new block" would be mispredicted every few cells.
                        cast[blk >> 6] |= std::uint64_t{1} << (blk & 63u);
                    }
                    const std::uint8_t code = test(cx, cy, ci);
                    if (code != 0)
                    {
                        if ((code & cellBlocks) != 0)
                            return false;
                        newHits.push_back({k, static_cast<std::uint32_t>(ci), static_cast<float>(from + tOut * length)});
                    }
                    return true;
                };
                for (int step = 0; step <= maxSteps; ++step)
                {
                    const bool last = (x == endX && y == endY) || step == maxSteps;
                    const double tExit = last ? tc1 : std::min({tMaxX, tMaxY, tc1});
                    if (!visit(x, y, i, tEnter, tExit) || last)
                        break;
                    tEnter = tExit;
                    if (walk.throughCorner(x, y, tMaxX, tMaxY))
                    {
                        // Through the corner: both side cells (those inside the grid), then the diagonal one.
                        const int sx = x + stepX, sy = y + stepY;
                        if (sx >= 0 && sx < width &&
                            !visit(sx, y, static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + stepX), tExit,
                                   tExit))
                            break;
                        if (sy >= 0 && sy < height &&
                            !visit(x, sy, static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + rowStep), tExit,
                                   tExit))
                            break;
                        x = sx;
                        y = sy;
                        i = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + stepX + rowStep);
                        tMaxX += tDeltaX;
                        tMaxY += tDeltaY;
                    }
                    else
                    {
                        // One step along x or y, written as selects (no branch to mispredict on diagonal rays).
                        const bool alongX = tMaxX <= tMaxY;
                        x += alongX ? stepX : 0;
                        y += alongX ? 0 : stepY;
                        i = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + (alongX ? stepX : rowStep));
                        tMaxX = alongX ? tMaxX + tDeltaX : tMaxX;
                        tMaxY = alongX ? tMaxY : tMaxY + tDeltaY;
                    }
                    if (x < 0 || y < 0 || x >= width || y >= height)
                        break;
                }
            }
            if (rays != nullptr)
            {
                rayHitEnd[r] = static_cast<std::uint32_t>(newHits.size());
                if constexpr (Bounded)
                    rayStopped[k] = stopped ? 1 : 0;
            }
            if constexpr (Record)
            {
                if (!stopped)
                    view->reach[k] = static_cast<float>(from + tLast * length);
            }
        }
        stats.cellsVisited += visited;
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
        castWordRange(g, p, options);
        setBit(castBits, blockOf(start->x(), start->y()));
        view.blind = grid.state(*start) != CellState::Free;
        if (view.blind)
            view.reach.clear();
        else
        {
            view.reach.assign(directions.size(), 0.0f);
            newHits.clear();
            castRays(grid, p, nullptr, &view, false, options, stats);
            view.hits.swap(newHits);
            distinctCells(view.hits, view.cells);
        }
        dilateInto(castBits, view.watch);
        clearCastBits();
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
                // The rays to test: an angular range holding the box's extent seen from p, then the slab test per
                // ray below decides. Far from the box (the usual case) the range of its circumscribed circle, one
                // asin; near it, the range of its corners.
                double dMin = 0.0, dMax = 0.0;
                const double radius = 0.5 * (hi - lo).norm(), distance = (centre - p).norm();
                if (distance > 1.01 * radius)
                {
                    dMax = std::asin(radius / distance) + 1e-9;
                    dMin = -dMax;
                }
                else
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
                // The ray index wraps around (kk modulo n), computed once and then stepped (no division per ray).
                std::size_t next = static_cast<std::size_t>(((kFrom % nn) + nn) % nn);
                for (long long kk = kFrom; kk <= kTo; ++kk)
                {
                    const std::size_t k = next;
                    next = next + 1 == n ? 0 : next + 1;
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
                    // changed neighbour; past the last box it meets (within its old reach), nothing changed either.
                    const double from = std::max(0.0, tIn - g.resolution);
                    if (rayMark[k] == 0)
                    {
                        markedRays.push_back(static_cast<std::uint32_t>(k));
                        rayMark[k] = static_cast<std::uint32_t>(markedRays.size());
                        resume[k] = from;
                        resumeEnd[k] = tOut;
                    }
                    else
                    {
                        resume[k] = std::min(resume[k], from);
                        resumeEnd[k] = std::max(resumeEnd[k], tOut);
                    }
                }
            }
        }
        return false;
    }

    void SrmFrontierDetector::Impl::castRays(const OccupancyGrid &grid, const Position &p,
                                             const std::vector<std::uint32_t> *rays, View *view, bool bounded,
                                             const FrontierOptions &options, FrontierStats &stats)
    {
        const GridGeometry &g = grid.geometry();
        // Specialised loops: which cell test, whether the view is recorded, whether the re-cast is bounded.
        auto cast = [&](const auto &test)
        {
            if (view == nullptr)
                castRaysWith<false, false>(test, g, p, rays, view, options, stats);
            else if (bounded && rays != nullptr)
                castRaysWith<true, true>(test, g, p, rays, view, options, stats);
            else
                castRaysWith<true, false>(test, g, p, rays, view, options, stats);
        };
        if (codesValid)
            cast(CodedCells{cellCode.data()});
        else
            cast(GridCells{grid, g.width, g.height, neighbourCount(options.frontierConnectivity) == 8});
    }

    void SrmFrontierDetector::Impl::mergeHits(View &view, bool bounded)
    {
        const auto nm = static_cast<std::uint32_t>(markedRays.size());
        // The old hits of the re-cast rays: dropped past where they were cast again from, except, for a ray that
        // stopped early, those from its stop on (they are still valid), set aside per ray (a counting sort by the
        // ray's rank in markedRays, which keeps their order along the ray).
        std::size_t kept = 0;
        beyondHits.clear();
        if (bounded)
            beyondStart.assign(nm + 1, 0);
        for (const Hit &h : view.hits)
        {
            const std::uint32_t rank = rayMark[h.ray];
            if (rank == 0 || static_cast<double>(h.exit) <= resume[h.ray])
                view.hits[kept++] = h;
            else if (bounded && rayStopped[h.ray] != 0 &&
                     static_cast<double>(h.exit) > rayStop[h.ray] + 0.5 * magic::sliver)
            {
                beyondHits.push_back(h);
                ++beyondStart[rank];
            }
        }
        view.hits.resize(kept);
        if (beyondHits.empty())
        {
            view.hits.insert(view.hits.end(), newHits.begin(), newHits.end());
            return;
        }
        // Per ray in markedRays order: its new hits, then its old hits past its stop, as a cast to the ray's end
        // would have found them.
        for (std::uint32_t r = 1; r <= nm; ++r)
            beyondStart[r] += beyondStart[r - 1];
        sortedBeyond.resize(beyondHits.size());
        for (const Hit &h : beyondHits)
            sortedBeyond[beyondStart[rayMark[h.ray] - 1]++] = h;
        // beyondStart[r] is now the end of rank r + 1's hits (rank r + 1 = markedRays[r]).
        std::size_t newFrom = 0, beyondFrom = 0;
        for (std::uint32_t r = 0; r < nm; ++r)
        {
            const std::size_t newTo = rayHitEnd[r];
            view.hits.insert(view.hits.end(), newHits.begin() + static_cast<std::ptrdiff_t>(newFrom),
                             newHits.begin() + static_cast<std::ptrdiff_t>(newTo));
            const std::size_t beyondTo = beyondStart[r];
            view.hits.insert(view.hits.end(), sortedBeyond.begin() + static_cast<std::ptrdiff_t>(beyondFrom),
                             sortedBeyond.begin() + static_cast<std::ptrdiff_t>(beyondTo));
            newFrom = newTo;
            beyondFrom = beyondTo;
        }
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
        castWordRange(g, view.position, options);
        newHits.clear();
        // Following every change (an open vertex), a re-cast ray stops past the last changed box it meets and
        // keeps its old cells from there; following only the growing ones (a closed vertex, whose view is a
        // superset), it runs to its end as before, refreshing what lies past the boxes too.
        const bool bounded = !growOnly;
        castRays(grid, view.position, &markedRays, &view, bounded, options, stats);
        mergeHits(view, bounded);
        for (const std::uint32_t k : markedRays)
            rayMark[k] = 0;
        distinctCells(view.hits, view.cells);
        dilateInto(castBits, view.watch);
        clearCastBits();
        return true;
    }
}  // namespace srm
