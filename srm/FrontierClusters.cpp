/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// What the frontier detectors share (FrontierDetail.h): the cluster labelling by flood fill (ClusterLabels), the
// output of the clusters (emitClusters()) and timing.

#include "FrontierDetail.h"

#include <algorithm>
#include <utility>

#include "srm/OccupancyGrid.h"

namespace srm
{
    namespace detail
    {
        double secondsSince(Clock::time_point start)
        {
            return std::chrono::duration<double>(Clock::now() - start).count();
        }

        void ClusterLabels::begin(const GridGeometry &g)
        {
            if (g != geometry_ || stamp_.size() != g.cellCount())
            {
                geometry_ = g;
                stamp_.assign(g.cellCount(), 0);
                label_.assign(g.cellCount(), notFrontier);
                current_ = 0;
            }
            if (++current_ == 0)
            {
                std::fill(stamp_.begin(), stamp_.end(), 0u);
                current_ = 1;
            }
            clusters_.clear();
        }

        int ClusterLabels::classify(const OccupancyGrid &grid, const Index &cell, std::size_t i,
                                    const FrontierOptions &options, FrontierStats &stats)
        {
            if (stamp_[i] == current_)
                return label_[i];
            stamp_[i] = current_;
            if (!grid.isFrontier(cell, options.frontierConnectivity))
            {
                label_[i] = notFrontier;
                return notFrontier;
            }
            const int id = static_cast<int>(clusters_.size());
            clusters_.emplace_back();
            std::vector<Index> &cells = clusters_.back();
            label_[i] = id;
            cells.push_back(cell);
            const int n = neighbourCount(options.clusterConnectivity);
            for (std::size_t head = 0; head < cells.size(); ++head)
            {
                const Index c = cells[head];
                for (int k = 0; k < n; ++k)
                {
                    const Index nb(c.x() + neighbourDx[k], c.y() + neighbourDy[k]);
                    if (!geometry_.contains(nb))
                        continue;
                    ++stats.cellsVisited;
                    const std::size_t j = geometry_.linear(nb);
                    if (stamp_[j] == current_)
                        continue;
                    stamp_[j] = current_;
                    if (grid.isFrontier(nb, options.frontierConnectivity))
                    {
                        label_[j] = id;
                        cells.push_back(nb);
                    }
                    else
                        label_[j] = notFrontier;
                }
            }
            stats.frontierCells += cells.size();
            return id;
        }

        std::vector<int> emitClusters(std::vector<std::vector<Index>> &clusters,
                                      std::vector<std::vector<std::size_t>> *vertices, const GridGeometry &g,
                                      const FrontierOptions &options, FrontierResult &result)
        {
            std::vector<int> index(clusters.size(), -1);
            for (std::size_t id = 0; id < clusters.size(); ++id)
            {
                if (clusters[id].size() < options.minClusterSize)
                {
                    ++result.stats.clustersDiscarded;
                    continue;
                }
                FrontierCluster cluster;
                if (vertices != nullptr)
                {
                    // SRM: only the clusters some vertex sees (the scope test and the re-check triggers grow
                    // others).
                    if (id >= vertices->size() || (*vertices)[id].empty())
                        continue;
                    cluster.vertices = std::move((*vertices)[id]);
                }
                cluster.cells = std::move(clusters[id]);
                Position sum(0.0, 0.0);
                for (const Index &c : cluster.cells)
                    sum += g.cellCenter(c);
                cluster.centroid = sum / static_cast<double>(cluster.cells.size());
                index[id] = static_cast<int>(result.clusters.size());
                result.clusters.push_back(std::move(cluster));
            }
            return index;
        }
    }  // namespace detail
}  // namespace srm
