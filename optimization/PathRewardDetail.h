/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Private to optimization/: the tunables of PathReward and the ray casting its evaluations share
// (PathReward.cpp: exact evaluation; PathRewardCache.cpp: the fast, cached one).

#ifndef SRM_OPTIMIZATION_PATH_REWARD_DETAIL_H
#define SRM_OPTIMIZATION_PATH_REWARD_DETAIL_H

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/RayTracing.h"
#include "srm/Types.h"

namespace srm
{
    namespace optimization
    {
        namespace magic
        {
            /** \brief Side of a block of the fast evaluation [cells]: 8 x 8 cells, one 64-bit mask. */
            constexpr int kBlockCells = 8;
            static_assert(kBlockCells * kBlockCells == 64, "a block's mask is one std::uint64_t (see maskGain())");
            /** \brief Segments shorter than this have no direction [m]. */
            constexpr double kDegenerateLength = 1e-9;
            /** \brief Arc-length slack of the scan schedule [m]: a scan this close to the end is the end scan. */
            constexpr double kArcSlack = 1e-9;
            /** \brief Bytes of one cached block entry: block index, mask, summed gain. */
            constexpr std::size_t kEntryBytes = sizeof(std::uint32_t) + sizeof(std::uint64_t) + sizeof(float);
        }  // namespace magic

        namespace internal
        {
            constexpr double kTwoPi = 2.0 * M_PI;

            /** \brief \a a wrapped to [0, 2 pi). */
            inline double wrapPositive(double a)
            {
                double w = std::fmod(a, kTwoPi);
                if (w < 0.0)
                    w += kTwoPi;
                return w >= kTwoPi ? 0.0 : w;
            }

            /** \brief Cast the rays of one scan as OccupancyGrid::informationGain() does (same beam angles, same
                traversal): visit(cell, linear index) for every cell a ray reaches, including the occupied cell that
                ends it. Nothing is visited from outside the grid. */
            template <class Visit>
            void castScan(const GridGeometry &g, const std::vector<std::uint8_t> &opaque, const Position &x, double yaw,
                          int beams, double fov, double range, Visit &&visit)
            {
                if (!g.worldToCell(x) || beams <= 0)
                    return;
                const bool fullCircle = fov >= kTwoPi - 1e-12;
                const double step = fullCircle ? fov / beams : (beams > 1 ? fov / (beams - 1) : 0.0);
                const double first = yaw - (fullCircle ? M_PI : 0.5 * fov);
                for (int b = 0; b < beams; ++b)
                {
                    const double a = first + b * step;
                    const Position end = x + range * Position(std::cos(a), std::sin(a));
                    traverseSegment(g, x, end,
                                    [&](const Index &c, double, double)
                                    {
                                        const std::size_t i = g.linear(c);
                                        visit(c, i);
                                        return opaque[i] == 0;
                                    });
                }
            }
        }  // namespace internal
    }  // namespace optimization
}  // namespace srm

#endif
