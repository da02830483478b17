/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Private to srm_core (not installed): the helpers the frontier detectors share: neighbour offsets, the cluster
// labelling (ClusterLabels), the output of the clusters (emitClusters()) and timing. Those not inline here are
// defined in FrontierClusters.cpp.

#ifndef SRM_FRONTIER_DETAIL_H
#define SRM_FRONTIER_DETAIL_H

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/GridGeometry.h"
#include "srm/Types.h"

namespace srm
{
    class OccupancyGrid;

    namespace detail
    {
        using Clock = std::chrono::steady_clock;

        constexpr int neighbourDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        constexpr int neighbourDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        constexpr std::size_t noVertex = std::numeric_limits<std::size_t>::max();

        inline int neighbourCount(Connectivity c)
        {
            return c == Connectivity::Four ? 4 : 8;
        }

        double secondsSince(Clock::time_point start);

        /** Frontier classification of the cells for one call (valid while a cell's stamp is the call's), and the
            clusters grown so far: each cell's frontier test runs once per call, each cluster is filled once. */
        class ClusterLabels
        {
        public:
            static constexpr int notFrontier = -1;

            /** Start a call on a grid of geometry \a g. */
            void begin(const GridGeometry &g);

            /** Cluster id of the cell (linear index \a i, cell \a cell), or notFrontier. A frontier cell not yet in
                a cluster seeds a flood fill over neighbouring frontier cells that grows its whole cluster. */
            int classify(const OccupancyGrid &grid, const Index &cell, std::size_t i, const FrontierOptions &options,
                         FrontierStats &stats);

            std::vector<std::vector<Index>> &clusters()
            {
                return clusters_;
            }

        private:
            GridGeometry geometry_;
            std::vector<std::uint32_t> stamp_;
            std::vector<int> label_;
            std::uint32_t current_{0};
            std::vector<std::vector<Index>> clusters_;
        };

        /** Move the clusters of at least the minimum size into \a result (when vertex lists are given, only those
            with a vertex, with their lists);
            returns, for each cluster id, its index in result.clusters or -1. */
        std::vector<int> emitClusters(std::vector<std::vector<Index>> &clusters,
                                      std::vector<std::vector<std::size_t>> *vertices, const GridGeometry &g,
                                      const FrontierOptions &options, FrontierResult &result);

        /** Distance from \a p to the rectangle [lo, hi] [m] (0 inside). */
        inline double distanceToRect(const Position &p, const Position &lo, const Position &hi)
        {
            const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
            const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
            return std::hypot(dx, dy);
        }
    }  // namespace detail
}  // namespace srm

#endif
