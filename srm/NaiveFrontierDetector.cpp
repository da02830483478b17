/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// NaiveFrontierDetector, the baseline that tests every cell of the grid.

#include "srm/FrontierDetector.h"

#include "FrontierDetail.h"
#include "srm/OccupancyGrid.h"

namespace srm
{
    using detail::Clock;
    using detail::ClusterLabels;
    using detail::emitClusters;
    using detail::secondsSince;

    struct NaiveFrontierDetector::Impl
    {
        ClusterLabels labels;
    };

    NaiveFrontierDetector::NaiveFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    NaiveFrontierDetector::~NaiveFrontierDetector() = default;

    std::string NaiveFrontierDetector::name() const
    {
        return "naive";
    }

    FrontierResult NaiveFrontierDetector::detect(const OccupancyGrid &grid, RoadMap & /*roadMap*/,
                                                 const Position & /*robot*/)
    {
        const auto startTime = Clock::now();
        const GridGeometry &g = grid.geometry();
        FrontierResult result;
        impl_->labels.begin(g);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                ++result.stats.cellsVisited;
                const Index c(x, y);
                impl_->labels.classify(grid, c, g.linear(c), options_, result.stats);
            }
        emitClusters(impl_->labels.clusters(), nullptr, g, options_, result);
        result.stats.time = secondsSince(startTime);
        return result;
    }
}  // namespace srm
