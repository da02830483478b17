/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_TYPES_H
#define SRM_TYPES_H

#include <cstdint>

#include <Eigen/Core>

namespace srm
{
    /** \brief A position in the world frame [m]. */
    using Position = Eigen::Vector2d;
    /** \brief A cell index (x = column, y = row from the bottom). */
    using Index = Eigen::Array2i;

    /** \brief A planar pose: position [m] and heading yaw [rad]. */
    struct Pose2D
    {
        double x{0.0};
        double y{0.0};
        double yaw{0.0};

        Position position() const
        {
            return Position(x, y);
        }
    };

    /** \brief Discrete state of a cell. */
    enum class CellState : std::uint8_t
    {
        Free = 0,
        Occupied = 1,
        Unknown = 2
    };

    /** \brief Neighbourhood used by grid searches. */
    enum class Connectivity : std::uint8_t
    {
        Four = 4,
        Eight = 8
    };
}  // namespace srm

#endif
