/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_DISTANCE_FIELD_H
#define SRM_DISTANCE_FIELD_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Types.h"

namespace srm
{
    /** \brief Truncated exact Euclidean distance transform of the obstacle cells of a grid.

        @par Short description
        For every cell, the distance between its centre and the centre of the nearest obstacle cell, exact (no
        chamfer approximation), computed by the separable algorithm of Felzenszwalb and Huttenlocher: a 1D
        lower envelope of parabolas along every column, then along every row of the column results, O(cells).
        Squared distances are kept as exact integers in cells^2; distances are reported in metres.

        The field is truncated at maxDistance: a cell with no obstacle within maxDistance reports exactly
        maxDistance (and distanceSquaredCells() reports kBeyond). Truncation is what makes update() local, see
        there. An infinite maxDistance gives the untruncated field (update() then recomputes the whole grid).

        The space outside the grid is free: only obstacle cells inside the grid count as sources, and the
        grid border is not an obstacle. A grid without obstacles has distance maxDistance everywhere; a newly
        constructed field is the field of an obstacle-free grid.

        @par External documentation
        P. F. Felzenszwalb and D. P. Huttenlocher, Distance Transforms of Sampled Functions, Theory of Computing
        8(19):415-428, 2012. DOI: [10.4086/toc.2012.v008a019](https://doi.org/10.4086/toc.2012.v008a019) */
    class DistanceField
    {
    public:
        /** \brief Predicate telling whether a cell (always inside the grid) is an obstacle. */
        using ObstacleTest = std::function<bool(const Index &)>;

        /** \brief distanceSquaredCells() of a cell with no obstacle within maxDistance. */
        static constexpr std::int64_t kBeyond = std::numeric_limits<std::int64_t>::max();

        /** \brief A field over \a geometry, initially without obstacles.
            \param geometry the grid; width and height >= 0, resolution > 0 and finite
            \param maxDistance truncation distance [m], > 0 (may be infinite)
            @throw InvalidArgument when the geometry or maxDistance is invalid (the message names the value). */
        DistanceField(const GridGeometry &geometry, double maxDistance);

        /** \brief Recompute the whole field; \a isObstacle is called once for every cell of the grid. */
        void compute(const ObstacleTest &isObstacle);

        /** \brief Bring the field up to date after the obstacle cells changed inside the box
            [changedMin, changedMax] (inclusive cell indices; the part outside the grid is ignored).

            Only the cells within the truncation radius R = maxDistance of the box are recomputed, from the
            obstacle cells within 2R of the box; \a isObstacle (the new state) is called for those source
            cells only. The result is exactly what compute() would give:
            - a cell farther than R from every changed cell has the same obstacles within R before and after,
              and its truncated distance depends only on those, so it cannot change;
            - a recomputed cell c lies within R of the box, so any obstacle within R of c lies within 2R of
              the box: the nearest obstacle is among the sources when it is within R, and when it is not, the
              sources give a distance beyond R as well, so both report the truncated value.
            Every cell outside the box must be unchanged since the last compute() or update().
            Cost: O((box side + 4 R / resolution)^2) cells.
            @throw InvalidArgument when changedMin exceeds changedMax in x or y. */
        void update(const ObstacleTest &isObstacle, const Index &changedMin, const Index &changedMax);

        /** \brief As update(isObstacle, box) after the obstacle flag of the cells \a changed flipped (cells outside
            the grid are ignored): one window over their bounding box, or, when cheaper, one per tile of side 2R
            (at least 16 cells) over the box of the tile's changed cells, so that a few changes far apart cost a few
            small windows. The result is exactly what compute() would give. */
        void update(const ObstacleTest &isObstacle, const std::vector<Index> &changed);

        /** \brief Obstacles as a per-cell code array: a cell is an obstacle when its code (by linear index) equals
            \a obstacle. Read inline, without a call per cell. */
        struct ObstacleMask
        {
            const std::vector<std::uint8_t> *codes{nullptr};
            std::uint8_t obstacle{1};
        };

        /** \brief update(isObstacle, changed) with the obstacles of \a mask.
            @throw InvalidArgument when the mask does not have one code per cell of the grid. */
        void update(const ObstacleMask &mask, const std::vector<Index> &changed);

        /** \brief Distance from the centre of \a cell to the centre of the nearest obstacle cell [m]: 0 for an
            obstacle cell, maxDistance() when no obstacle is within maxDistance.
            @throw InvalidArgument when \a cell is outside the grid. */
        double distance(const Index &cell) const;

        /** \brief distance() of the cell containing \a position [m], or nothing when \a position is outside the
            grid (or not finite). */
        std::optional<double> distanceAt(const Position &position) const;

        /** \brief Exact squared distance of \a cell to the nearest obstacle cell [cells^2], or kBeyond when
            that distance exceeds the truncation radius (truncationSquaredCells()).
            @throw InvalidArgument when \a cell is outside the grid. */
        std::int64_t distanceSquaredCells(const Index &cell) const;

        /** \brief distanceSquaredCells() without the bounds check, for inner loops: \a cell must be inside the grid. */
        std::int64_t distanceSquaredCellsUnchecked(const Index &cell) const
        {
            return squared_[geometry_.linear(cell)];
        }

        /** \brief "distance(cell) >= radius" as a comparison of the stored squared distance, for inner loops
            (clears()). */
        struct ClearanceTest
        {
            /** \brief The least squared distance [cells^2] whose distance() is at least the radius (the largest
                int64 when none is). */
            std::int64_t minSquared{0};
            /** \brief Whether a cell beyond the truncation radius (distance() = maxDistance()) passes. */
            bool beyondPasses{false};
        };

        /** \brief The test of clears() for \a radius [m]: clears(cell, clearanceTest(r)) equals distance(cell) >= r
            for every cell, to the bit (distance() is non-decreasing in the squared distance, and the threshold is
            found on distance()'s own arithmetic). With \a positive, also distance(cell) > 0.
            @throw InvalidArgument when \a radius is NaN. */
        ClearanceTest clearanceTest(double radius, bool positive = false) const;

        /** \brief clearanceTest()'s comparison without the bounds check: \a cell must be inside the grid. */
        bool clears(const Index &cell, const ClearanceTest &test) const
        {
            const std::int64_t d = squared_[geometry_.linear(cell)];
            return d == kBeyond ? test.beyondPasses : d >= test.minSquared;
        }

        /** \brief The largest squared distance [cells^2] that is stored exactly: floor((maxDistance /
            resolution)^2), or kBeyond - 1 for an infinite maxDistance. */
        std::int64_t truncationSquaredCells() const
        {
            return limitSq_;
        }

        /** \brief The truncation distance [m]. */
        double maxDistance() const
        {
            return maxDistance_;
        }

        /** \brief The grid the field is defined on. */
        const GridGeometry &geometry() const
        {
            return geometry_;
        }

    private:
        /** \brief Recompute the cells of the target box [t0, t1] from the obstacles of the source box [s0, s1]
            (both inside the grid, target inside source). */
        template <class Read>
        void computeWindow(const Read &isObstacle, const Index &s0, const Index &s1, const Index &t0, const Index &t1);
        template <class Read>
        void updateBox(const Read &isObstacle, const Index &changedMin, const Index &changedMax);
        template <class Read>
        void updateCells(const Read &isObstacle, const std::vector<Index> &changed);

        void checkInside(const Index &cell) const;

        GridGeometry geometry_;
        double maxDistance_;
        /** \brief Truncation radius, squared [cells^2]. */
        std::int64_t limitSq_;
        /** \brief Truncation radius [cells], floor(sqrt(limitSq_)), capped by the grid size. */
        int margin_;
        /** \brief Squared distance per cell [cells^2], row-major; kBeyond past the truncation. */
        std::vector<std::int64_t> squared_;

        /** \brief Scratch of update() and computeWindow(), kept so that updates do not allocate. */
        struct TileBox
        {
            std::int64_t tile;
            Index min, max;
        };
        std::vector<TileBox> tileBoxes_;
        std::vector<std::uint8_t> obstacleScratch_;
        std::vector<std::int64_t> columnScratch_;
        std::vector<int> rowScratch_;
        std::vector<std::int64_t> outScratch_;
        std::vector<int> envelopeV_;
        std::vector<std::int64_t> envelopeNum_, envelopeDen_;
    };
}  // namespace srm

#endif
