/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Private to srm_core (not installed): SrmFrontierDetector::Impl, the state the SRM detector keeps between calls
// (ray directions, the views of the vertices, change tracking, the frontier-cell map) and its steps. They are
// defined in SrmFrontierDetector.cpp (the call, Alg. 2: evaluating the views), SrmFrontierViews.cpp (ray casting
// and the views kept per vertex) and SrmFrontierTracking.cpp (change tracking, the frontier-cell map and the
// scope test).

#ifndef SRM_SRM_FRONTIER_DETECTOR_IMPL_H
#define SRM_SRM_FRONTIER_DETECTOR_IMPL_H

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "FrontierDetail.h"
#include "srm/FrontierDetector.h"
#include "srm/GridGeometry.h"
#include "srm/OccupancyGrid.h"
#include "srm/Types.h"

namespace srm
{
    namespace magic
    {
        /** \brief Side of the blocks in which map changes are gathered for re-opening [cells]. */
        constexpr int reopenBlockSize = 4;
        /** \brief Side of the blocks of the frontier-cell map (counts of frontier cells) that the scope test reads
            [cells]. */
        constexpr int frontierBlockSize = 16;
        /** \brief A bounded re-cast (SrmFrontierDetector::Impl::update()) stops only before a cell the ray crosses
            over at least this length [m], so that the old hits from there on are told apart by distance, far from
            rounding. */
        constexpr double sliver = 1e-3;
        /** \brief Upper bound of the number of rays around a vertex. */
        constexpr double maxRays = 1e7;
    }  // namespace magic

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

        detail::ClusterLabels labels;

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
        // Cell codes for the casts (TrackGrid only, where the changed boxes hold every changed cell): per cell
        // cellBlocks when it is not Free, cellFrontier when it is a frontier cell, 0 otherwise; kept with the
        // frontier-cell map, so a ray reads one byte per cell instead of the cell and its neighbours.
        static constexpr std::uint8_t cellFrontier = 1;
        static constexpr std::uint8_t cellBlocks = 2;
        std::vector<std::uint8_t> cellCode;
        bool codesValid{false};
        // Per call: the frontier blocks of the reported clusters with a new frontier cell (re-check triggers of the
        // skipped vertices), and a cache of the frontier blocks' "has a cell of a reported cluster".
        std::vector<std::uint32_t> fBlockStamp;
        std::vector<std::uint8_t> fBlockReported;  // bit 0: cached, bit 1: reported, bit 2: triggered
        std::uint32_t fStamp{0};
        std::vector<std::size_t> triggeredBlocks;
        std::vector<std::uint8_t> clusterTriggered;

        // Scratch of the casts.
        std::vector<Hit> newHits;
        // Per ray: 0, or its rank in markedRays plus one.
        std::vector<std::uint32_t> rayMark;
        std::vector<std::uint32_t> markedRays;
        // Per marked ray: the distance from which it is cast again [m] (0: from the vertex), and the distance
        // where it leaves the last changed box it meets within its reach [m] (past it, its cells are unchanged).
        std::vector<double> resume;
        std::vector<double> resumeEnd;
        // Per marked ray of a bounded re-cast: 1 when it stopped before reaching its end, at distance rayStop [m]
        // (where it enters the first cell it did not visit again).
        std::vector<std::uint8_t> rayStopped;
        std::vector<double> rayStop;
        // Per marked ray (by rank): the end of its hits in newHits.
        std::vector<std::uint32_t> rayHitEnd;
        // Scratch of mergeHits(): the old hits kept past the stops, per rank.
        std::vector<Hit> beyondHits, sortedBeyond;
        std::vector<std::size_t> beyondStart;
        // The blocks the rays of one cast visit (zero between casts), and the words a cast may write.
        std::vector<std::uint64_t> castBits;
        std::size_t castW0{0}, castW1{0};
        std::vector<std::uint32_t> cells;  // distinct frontier cells of an untracked cast

        void setDirections(int n);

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
            row's end sets a bit of the next row's other end, which only adds blocks); \a in is zero outside the
            words [castW0, castW1), so only the words around them are read and written. */
        void dilateInto(const std::vector<std::uint64_t> &in, std::vector<std::uint64_t> &out) const;

        /** Set [castW0, castW1) to the words of castBits that the rays from \a p may touch (the blocks of the cells
            within scopeRadius of p on each axis). */
        void castWordRange(const GridGeometry &g, const Position &p, const FrontierOptions &options);

        /** Zero castBits again after a cast (it is zero between casts; only [castW0, castW1) was written). */
        void clearCastBits()
        {
            std::fill(castBits.begin() + static_cast<std::ptrdiff_t>(castW0),
                      castBits.begin() + static_cast<std::ptrdiff_t>(castW1), std::uint64_t{0});
        }

        /** Record that cells in [lo, hi] (inside one block) changed; \a grow: one of them may have turned Free or
            Unknown. */
        void markChanged(const Index &lo, const Index &hi, bool grow);

        void clearDirty();

        void startTracking(const OccupancyGrid &grid, const FrontierOptions &options);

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
        void updateFrontierMap(const OccupancyGrid &grid, const FrontierOptions &options, FrontierStats &stats);

        /** Start the call's cache of the frontier blocks. */
        void beginFrontierBlocks();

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
                          FrontierStats &stats);

        /** The re-check triggers: the frontier blocks of every reported cluster with a cell in newFrontier (a
            reported cluster without one is made of cells that were frontier cells at the previous call, so it is
            part of a cluster that was reported then: it cannot make a skipped vertex see more). */
        void collectTriggers(const OccupancyGrid &grid, const FrontierOptions &options, FrontierStats &stats);

        /** Bounds of frontier block \a b [m]. */
        void frontierBlockRect(const GridGeometry &g, std::size_t b, Position &lo, Position &hi) const;

        /** The scope test's radius: scopeRadius, with a margin for rounding (a larger radius only casts more). */
        static double scopeTestRadius(const FrontierOptions &options)
        {
            return options.scopeRadius * (1.0 + 1e-9) + 1e-9;
        }

        /** Does a triggered block meet the scope disc of \a p? */
        bool triggeredNear(const GridGeometry &g, const Position &p, const FrontierOptions &options) const;

        /** The frontier blocks that may hold a cell within \a radius of \a p: [bx0, bx1] x [by0, by1] (empty when
            bx0 > bx1 or by0 > by1, or \a p is not finite). */
        void frontierBlockRange(const GridGeometry &g, const Position &p, double radius, int &bx0, int &bx1, int &by0,
                                int &by1) const;

        /** Is cell \a i within \a radius of \a p (distance from p to the cell's square)? */
        static bool cellWithin(const GridGeometry &g, std::size_t i, const Position &p, double radius);

        /** The scope test: is a frontier cell of a reported cluster (by the frontier-cell map) within scopeRadius
            of \a p? Every cell a ray from p passes is, so when none is, p sees no reported cluster. */
        bool reportedInScope(const OccupancyGrid &grid, const Position &p, const FrontierOptions &options,
                             FrontierStats &stats);

        /** Close \a view without casting (no reported cluster within its scope): nothing is kept. */
        static void skip(View &view, const Position &p);

        /** Would update() cast rays of \a view (its watch set meets a block of the changes it follows)? */
        bool needsUpdate(const View &view, bool growOnly) const;

        /** TrackGrid: mark the cells whose state differs from the previous call's (64 cells at a time). */
        void diffGrid(const OccupancyGrid &grid, FrontierStats &stats);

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
                const Index nb(c.x() + detail::neighbourDx[k], c.y() + detail::neighbourDy[k]);
                if (g.contains(nb) && grid.state(g.linear(nb)) == CellState::Unknown)
                    return true;
            }
            return false;
        }

        /** OccupancyGrid::isFrontier() for the Free cell (\a x, \a y) of linear index \a i on a grid of \a width x
            \a height cells, with the four neighbours, or the eight when \a eight. */
        static bool freeCellIsFrontier(const OccupancyGrid &grid, int x, int y, std::size_t i, int width, int height,
                                       bool eight)
        {
            const auto w = static_cast<std::size_t>(width);
            const auto unknown = [&](std::size_t j) { return grid.state(j) == CellState::Unknown; };
            const bool right = x + 1 < width, left = x > 0, up = y + 1 < height, down = y > 0;
            if ((right && unknown(i + 1)) || (left && unknown(i - 1)) || (up && unknown(i + w)) ||
                (down && unknown(i - w)))
                return true;
            if (!eight)
                return false;
            return (right && up && unknown(i + w + 1)) || (right && down && unknown(i - w + 1)) ||
                   (left && up && unknown(i + w - 1)) || (left && down && unknown(i - w - 1));
        }

        /** Cast the rays \a rays (all when null) from \a p, each from resume[k] on when \a rays is given (from the
            vertex when 0): their frontier cells go to newHits (rayHitEnd: where each ray's end); with \a view, the
            rays' reach and the blocks they visit (castBits) are recorded. \a bounded (with \a rays and \a view): a
            ray stops before the first cell past resumeEnd[k] that its old cast reached (rayStopped, rayStop), its
            reach then left as it was. The traversal is traverseSegment()'s (detail::GridWalk). */
        void castRays(const OccupancyGrid &grid, const Position &p, const std::vector<std::uint32_t> *rays, View *view,
                      bool bounded, const FrontierOptions &options, FrontierStats &stats);

        /** The cell test of a cast read from the grid: cellBlocks when not Free, cellFrontier for a frontier cell,
            0 for another Free cell. */
        struct GridCells
        {
            const OccupancyGrid &grid;
            int width, height;
            bool eight;

            std::uint8_t operator()(int x, int y, std::size_t i) const
            {
                if (grid.state(i) != CellState::Free)
                    return cellBlocks;
                return freeCellIsFrontier(grid, x, y, i, width, height, eight) ? cellFrontier : 0;
            }
        };

        /** The same test read from the cell codes (cellCode), one byte per cell. */
        struct CodedCells
        {
            const std::uint8_t *codes;

            std::uint8_t operator()(int, int, std::size_t i) const
            {
                return codes[i];
            }
        };

        /** castRays() with the cell test \a cellTest (`std::uint8_t cellTest(int x, int y, std::size_t i)`, a cell
            code), specialised at compile time: \a Record, \a view is given (reach, castBits); \a Bounded, a bounded
            re-cast. */
        template <bool Record, bool Bounded, class Cells>
        void castRaysWith(const Cells &cellTest, const GridGeometry &g, const Position &p,
                          const std::vector<std::uint32_t> *rays, View *view, const FrontierOptions &options,
                          FrontierStats &stats);

        /** After a re-cast of markedRays in \a view: its hits, in the order a cast of each re-cast ray to its end
            would have left them (the kept old hits, then per re-cast ray its new hits and, \a bounded, its old
            hits from where it stopped on). */
        void mergeHits(View &view, bool bounded);

        /** The distinct cells of \a hits into \a out. */
        void distinctCells(const std::vector<Hit> &hits, std::vector<std::uint32_t> &out);

        /** A full cast of \a view from \a p: everything recorded anew. */
        void fullCast(const OccupancyGrid &grid, View &view, const Position &p, const FrontierOptions &options,
                      FrontierStats &stats);

        /** Mark (in markedRays) the rays of \a view whose cells, up to the one that stopped them, may have changed
            or have a changed neighbour: those that enter the box of a dirty block's changes grown by one cell.
            Returns true when the position itself is in such a box (all rays). */
        bool affectedRays(const GridGeometry &g, const View &view, const std::vector<std::uint64_t> &bitSet,
                          const std::vector<std::size_t> &words);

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
                    FrontierStats &stats);

        /** Is one of \a seenCells in a reported cluster (classifying it)? */
        bool anyReported(const OccupancyGrid &grid, const std::vector<std::uint32_t> &seenCells,
                         const FrontierOptions &options, FrontierStats &stats);

        /** Classify the distinct frontier cells \a seenCells of vertex \a v (growing their clusters): records the
            clusters seen (touched, clusterVisible, clusterVertices); returns the gain and whether it sees a
            reported cluster. */
        std::size_t evaluate(const OccupancyGrid &grid, std::size_t v, const std::vector<std::uint32_t> &seenCells,
                             const FrontierOptions &options, FrontierStats &stats, bool &seesReported);

        /** A change within scopeRadius + sqrt(2) resolution of \a p (for vertices closed by someone else)? */
        bool dirtyWithinReach(const GridGeometry &g, const Position &p, const FrontierOptions &options) const;

    private:
        mutable std::vector<std::uint64_t> horizontal_;
    };
}  // namespace srm

#endif
