/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_LASER_SCAN_H
#define SRM_LASER_SCAN_H

#include <cmath>
#include <cstddef>
#include <vector>

#include "srm/Types.h"

namespace srm
{
    /** \brief One planar laser scan, in the world frame.

        Beam i points along pose.yaw + angleMin + i * angleIncrement [rad]. A range that is not finite
        or is >= maxRange means "no return within range": the beam is free up to maxRange and marks no
        obstacle. */
    struct LaserScan
    {
        /** \brief Sensor pose when the scan was taken. */
        Pose2D pose;
        /** \brief Angle of the first beam relative to the heading [rad]. */
        double angleMin{0.0};
        /** \brief Angle between consecutive beams [rad]. */
        double angleIncrement{0.0};
        /** \brief Maximum range of the sensor [m]. */
        double maxRange{8.0};
        /** \brief Measured ranges [m], one per beam. */
        std::vector<double> ranges;

        /** \brief World-frame angle of beam \a i [rad]. */
        double beamAngle(std::size_t i) const
        {
            return pose.yaw + angleMin + static_cast<double>(i) * angleIncrement;
        }

        /** \brief True when beam \a i returned an obstacle within range. */
        bool isHit(std::size_t i) const
        {
            return std::isfinite(ranges[i]) && ranges[i] < maxRange;
        }

        /** \brief Length of free space seen along beam \a i [m]: the range, or maxRange without a return. */
        double freeLength(std::size_t i) const
        {
            return isHit(i) ? std::max(0.0, ranges[i]) : maxRange;
        }
    };
}  // namespace srm

#endif
