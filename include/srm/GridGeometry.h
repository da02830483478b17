/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_GRID_GEOMETRY_H
#define SRM_GRID_GEOMETRY_H

#include <cmath>
#include <cstddef>
#include <optional>

#include "srm/Types.h"

namespace srm
{
    /** \brief Placement of a regular 2D grid in the world.

        Cell (x, y) covers [origin.x + x*res, origin.x + (x+1)*res) x [origin.y + y*res, origin.y + (y+1)*res).
        Index x is the column, y the row counted from the bottom (world y grows upward). Image row 0 of a
        map_server image is the top of the map, i.e. y = height - 1. Cells are stored row-major:
        linear index = y * width + x. */
    struct GridGeometry
    {
        /** \brief Cell side length [m/cell]; strictly positive. */
        double resolution{0.05};
        /** \brief World position of the lower-left corner of cell (0, 0) [m]. */
        Position origin{0.0, 0.0};
        /** \brief Number of columns [cells]. */
        int width{0};
        /** \brief Number of rows [cells]. */
        int height{0};

        /** \brief Number of cells. */
        std::size_t cellCount() const
        {
            return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
        }

        /** \brief True when \a index lies inside the grid. */
        bool contains(const Index &index) const
        {
            return index.x() >= 0 && index.y() >= 0 && index.x() < width && index.y() < height;
        }

        /** \brief Linear (row-major) index of a cell; \a index must be inside the grid. */
        std::size_t linear(const Index &index) const
        {
            return static_cast<std::size_t>(index.y()) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(index.x());
        }

        /** \brief Cell of a linear index. */
        Index fromLinear(std::size_t i) const
        {
            return Index(static_cast<int>(i % static_cast<std::size_t>(width)),
                         static_cast<int>(i / static_cast<std::size_t>(width)));
        }

        /** \brief The cell containing world position \a p [m], or nothing when \a p is outside the grid
            (or not finite). */
        std::optional<Index> worldToCell(const Position &p) const
        {
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
                return std::nullopt;
            const double fx = std::floor((p.x() - origin.x()) / resolution);
            const double fy = std::floor((p.y() - origin.y()) / resolution);
            if (fx < 0.0 || fy < 0.0 || fx >= static_cast<double>(width) || fy >= static_cast<double>(height))
                return std::nullopt;
            return Index(static_cast<int>(fx), static_cast<int>(fy));
        }

        /** \brief World position of the centre of cell \a index [m] (defined for any index, in or out). */
        Position cellCenter(const Index &index) const
        {
            return Position(origin.x() + (index.x() + 0.5) * resolution, origin.y() + (index.y() + 0.5) * resolution);
        }

        /** \brief World position of the upper-right corner of the grid [m]. */
        Position maxCorner() const
        {
            return Position(origin.x() + width * resolution, origin.y() + height * resolution);
        }

        /** \brief Area of one cell [m^2]. */
        double cellArea() const
        {
            return resolution * resolution;
        }

        bool operator==(const GridGeometry &o) const
        {
            return resolution == o.resolution && origin == o.origin && width == o.width && height == o.height;
        }
        bool operator!=(const GridGeometry &o) const
        {
            return !(*this == o);
        }
    };
}  // namespace srm

#endif
