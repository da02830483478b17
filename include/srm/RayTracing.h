/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_RAY_TRACING_H
#define SRM_RAY_TRACING_H

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "srm/GridGeometry.h"

namespace srm
{
    /** \brief Clip the segment a -> b to the closed box [lo, hi] (Liang-Barsky).
        \param[out] t0,t1 parameters of the clipped part on [0, 1] (point = a + t (b - a))
        \return false when the segment misses the box. */
    inline bool clipSegmentToBox(const Position &a, const Position &b, const Position &lo, const Position &hi,
                                 double &t0, double &t1)
    {
        t0 = 0.0;
        t1 = 1.0;
        const Position d = b - a;
        for (int k = 0; k < 2; ++k)
        {
            if (d[k] == 0.0)
            {
                if (a[k] < lo[k] || a[k] > hi[k])
                    return false;
                continue;
            }
            double ta = (lo[k] - a[k]) / d[k];
            double tb = (hi[k] - a[k]) / d[k];
            if (ta > tb)
                std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1)
                return false;
        }
        return true;
    }

    /** \brief Clip the segment a -> b to the grid's rectangle (clipSegmentToBox()).
        \param[out] t0,t1 parameters of the clipped part on [0, 1] (point = a + t (b - a))
        \return false when the segment misses the grid. */
    inline bool clipSegmentToGrid(const GridGeometry &g, const Position &a, const Position &b, double &t0, double &t1)
    {
        return clipSegmentToBox(a, b, g.origin, g.maxCorner(), t0, t1);
    }

    namespace detail
    {
        /** \brief The start of traverseSegment()'s walk (Amanatides & Woo), for loops that run it themselves (the
            frontier detector's ray casting): in grid coordinates, cell (i, j) covers [i, i+1) x [j, j+1). */
        struct GridWalk
        {
            double tc0{0.0}, tc1{1.0};  ///< the part of the segment inside the grid, on [0, 1]
            int x{0}, y{0};             ///< the first cell
            int endX{0}, endY{0};       ///< the last cell
            int stepX{0}, stepY{0};     ///< -1, 0 or 1
            double tDeltaX{0.0}, tDeltaY{0.0};  ///< parameter per cell along x, y
            double tMaxX{0.0}, tMaxY{0.0};      ///< parameter of the first x, y cell boundary
            int maxSteps{0};            ///< every step moves one cell closer to the end cell; guards against rounding

            /** \return false when the segment misses the grid (or the grid is empty). */
            bool start(const GridGeometry &g, const Position &a, const Position &b)
            {
                if (g.width <= 0 || g.height <= 0 || !clipSegmentToGrid(g, a, b, tc0, tc1))
                    return false;
                const double inv = 1.0 / g.resolution;
                const double ux = (a.x() - g.origin.x()) * inv, uy = (a.y() - g.origin.y()) * inv;
                const double dx = (b.x() - a.x()) * inv, dy = (b.y() - a.y()) * inv;
                const double sx = ux + tc0 * dx, sy = uy + tc0 * dy;
                const double ex = ux + tc1 * dx, ey = uy + tc1 * dy;
                auto cellOf = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
                x = cellOf(sx, g.width);
                y = cellOf(sy, g.height);
                endX = cellOf(ex, g.width);
                endY = cellOf(ey, g.height);
                stepX = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
                stepY = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
                constexpr double inf = std::numeric_limits<double>::infinity();
                tDeltaX = stepX != 0 ? std::abs(1.0 / dx) : inf;
                tDeltaY = stepY != 0 ? std::abs(1.0 / dy) : inf;
                tMaxX = stepX > 0 ? (x + 1 - ux) / dx : (stepX < 0 ? (x - ux) / dx : inf);
                tMaxY = stepY > 0 ? (y + 1 - uy) / dy : (stepY < 0 ? (y - uy) / dy : inf);
                maxSteps = std::abs(endX - x) + std::abs(endY - y) + 1;
                return true;
            }

            /** \brief Whether the step from cell (\a cx, \a cy), with the next boundaries at \a maxX, \a maxY,
                passes through the cell's corner (to within 1e-9 of a cell), not next to the end cell: then both
                cells beside the corner are visited before the diagonal one (traverseSegment()). */
            bool throughCorner(int cx, int cy, double maxX, double maxY) const
            {
                return stepX != 0 && stepY != 0 && std::abs(maxX - maxY) <= 1e-9 * std::min(tDeltaX, tDeltaY) &&
                       !(cx + stepX == endX && cy == endY) && !(cx == endX && cy + stepY == endY);
            }
        };
    }  // namespace detail

    /** \brief Visit every cell that the segment a -> b crosses, in order, by the grid traversal of
        Amanatides & Woo ("A fast voxel traversal algorithm for ray tracing", Eurographics 1987).

        Unlike Bresenham's line, which picks one cell per column or row and so can step diagonally past a
        cell the segment does cross, this traversal visits every cell whose interior the segment passes
        through, which is what ray casting into an occupancy grid and collision checking need (a one-cell
        wall is never jumped over). When the segment passes through a cell corner (to within 1e-9
        of a cell), both cells beside the corner are visited, the x side first, each with tEnter == tExit, before
        the diagonal cell: which side a corner crossing takes would otherwise depend on rounding, and a part of a
        segment could visit a cell the whole segment does not (a motion checker would then find the first half of a
        valid motion invalid). A corner next to the segment's end cell is stepped as usual.

        The segment is first clipped to the grid; parts outside the grid are not visited.

        \param action called as `bool action(const Index &cell, double tEnter, double tExit)`, with the
               parameters on [0, 1] of the segment where it enters and leaves the cell; return false to stop.
        \return false when the action stopped the traversal, true otherwise. */
    template <class Action>
    bool traverseSegment(const GridGeometry &g, const Position &a, const Position &b, Action &&action)
    {
        detail::GridWalk walk;
        if (!walk.start(g, a, b))
            return true;
        const auto &[tc0, tc1, x0, y0, endX, endY, stepX, stepY, tDeltaX, tDeltaY, tMaxX0, tMaxY0, maxSteps] = walk;
        int x = x0, y = y0;
        double tMaxX = tMaxX0, tMaxY = tMaxY0;
        double tEnter = tc0;
        for (int step = 0; step <= maxSteps; ++step)
        {
            const bool last = (x == endX && y == endY) || step == maxSteps;
            const double tExit = last ? tc1 : std::min({tMaxX, tMaxY, tc1});
            if (!action(Index(x, y), tEnter, tExit))
                return false;
            if (last)
                break;
            tEnter = tExit;
            if (walk.throughCorner(x, y, tMaxX, tMaxY))
            {
                // Through the corner: both side cells (those inside the grid), then the diagonal one.
                const Index xSide(x + stepX, y), ySide(x, y + stepY);
                if (xSide.x() >= 0 && xSide.x() < g.width && !action(xSide, tExit, tExit))
                    return false;
                if (ySide.y() >= 0 && ySide.y() < g.height && !action(ySide, tExit, tExit))
                    return false;
                x += stepX;
                y += stepY;
                tMaxX += tDeltaX;
                tMaxY += tDeltaY;
            }
            else if (tMaxX <= tMaxY)
            {
                x += stepX;
                tMaxX += tDeltaX;
            }
            else
            {
                y += stepY;
                tMaxY += tDeltaY;
            }
            if (x < 0 || y < 0 || x >= g.width || y >= g.height)
                break;
        }
        return true;
    }
}  // namespace srm

#endif
