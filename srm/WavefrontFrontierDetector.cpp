/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// WavefrontFrontierDetector, the baseline WFD of Keidar & Kaminka 2014 (Alg. 1): a breadth-first search over
// known free space from the robot, extracting each frontier it meets by an inner breadth-first search.

#include "srm/FrontierDetector.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "FrontierDetail.h"
#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"

namespace srm
{
    using detail::Clock;
    using detail::emitClusters;
    using detail::neighbourCount;
    using detail::neighbourDx;
    using detail::neighbourDy;
    using detail::secondsSince;

    struct WavefrontFrontierDetector::Impl
    {
        enum Mark : std::uint8_t
        {
            MapOpen = 1,
            MapClose = 2,
            FrontierOpen = 4,
            FrontierClose = 8
        };

        GridGeometry geometry;
        std::vector<std::uint32_t> stamp;
        std::vector<std::uint8_t> marks;
        std::uint32_t current{0};
        std::vector<Index> mapQueue;
        std::vector<Index> frontierQueue;

        void begin(const GridGeometry &g)
        {
            if (g != geometry || stamp.size() != g.cellCount())
            {
                geometry = g;
                stamp.assign(g.cellCount(), 0);
                marks.assign(g.cellCount(), 0);
                current = 0;
            }
            if (++current == 0)
            {
                std::fill(stamp.begin(), stamp.end(), 0u);
                current = 1;
            }
            mapQueue.clear();
            frontierQueue.clear();
        }

        std::uint8_t mark(const Index &c) const
        {
            const std::size_t i = geometry.linear(c);
            return stamp[i] == current ? marks[i] : std::uint8_t{0};
        }

        void setMark(const Index &c, Mark m)
        {
            const std::size_t i = geometry.linear(c);
            if (stamp[i] != current)
            {
                stamp[i] = current;
                marks[i] = 0;
            }
            marks[i] = static_cast<std::uint8_t>(marks[i] | m);
        }
    };

    WavefrontFrontierDetector::WavefrontFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    WavefrontFrontierDetector::~WavefrontFrontierDetector() = default;

    std::string WavefrontFrontierDetector::name() const
    {
        return "wfd";
    }

    FrontierResult WavefrontFrontierDetector::detect(const OccupancyGrid &grid, RoadMap & /*roadMap*/,
                                                     const Position &robot)
    {
        const auto startTime = Clock::now();
        const GridGeometry &g = grid.geometry();
        const auto robotCell = g.worldToCell(robot);
        if (!robotCell)
        {
            std::ostringstream s;
            s << "WavefrontFrontierDetector: robot position (" << robot.x() << ", " << robot.y()
              << ") is outside the grid [" << g.origin.x() << ", " << g.maxCorner().x() << "] x [" << g.origin.y()
              << ", " << g.maxCorner().y() << "]";
            throw InvalidArgument(s.str());
        }
        Impl &m = *impl_;
        m.begin(g);
        FrontierResult result;
        FrontierStats &stats = result.stats;
        std::vector<std::vector<Index>> clusters;
        const Connectivity fc = options_.frontierConnectivity;
        const int clusterNeighbours = neighbourCount(options_.clusterConnectivity);
        auto isFree = [&](const Index &c) { return grid.state(c) == CellState::Free; };

        if (isFree(*robotCell))
        {
            m.mapQueue.push_back(*robotCell);
            m.setMark(*robotCell, Impl::MapOpen);
        }
        else
        {
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                {
                    const Index c(robotCell->x() + dx, robotCell->y() + dy);
                    if ((dx != 0 || dy != 0) && g.contains(c) && isFree(c))
                    {
                        m.mapQueue.push_back(c);
                        m.setMark(c, Impl::MapOpen);
                    }
                }
        }

        for (std::size_t head = 0; head < m.mapQueue.size(); ++head)
        {
            const Index p = m.mapQueue[head];
            ++stats.cellsVisited;
            if ((m.mark(p) & Impl::MapClose) != 0)
                continue;
            if ((m.mark(p) & Impl::FrontierClose) == 0 && grid.isFrontier(p, fc))
            {
                // Inner BFS: extract the whole frontier p belongs to.
                std::vector<Index> cells;
                m.frontierQueue.clear();
                m.frontierQueue.push_back(p);
                m.setMark(p, Impl::FrontierOpen);
                for (std::size_t fh = 0; fh < m.frontierQueue.size(); ++fh)
                {
                    const Index q = m.frontierQueue[fh];
                    ++stats.cellsVisited;
                    if ((m.mark(q) & (Impl::MapClose | Impl::FrontierClose)) != 0)
                        continue;
                    if (grid.isFrontier(q, fc))
                    {
                        cells.push_back(q);
                        for (int k = 0; k < clusterNeighbours; ++k)
                        {
                            const Index w(q.x() + neighbourDx[k], q.y() + neighbourDy[k]);
                            if (!g.contains(w))
                                continue;
                            ++stats.cellsVisited;
                            if ((m.mark(w) & (Impl::FrontierOpen | Impl::FrontierClose | Impl::MapClose)) == 0)
                            {
                                m.frontierQueue.push_back(w);
                                m.setMark(w, Impl::FrontierOpen);
                            }
                        }
                    }
                    m.setMark(q, Impl::FrontierClose);
                }
                stats.frontierCells += cells.size();
                clusters.push_back(std::move(cells));
                // The paper marks the frontier's cells Map-Close here; we keep expanding through them (see the
                // class comment), and their Frontier-Close mark keeps them from starting another frontier.
            }
            for (int k = 0; k < 4; ++k)
            {
                const Index v(p.x() + neighbourDx[k], p.y() + neighbourDy[k]);
                if (!g.contains(v))
                    continue;
                ++stats.cellsVisited;
                if ((m.mark(v) & (Impl::MapOpen | Impl::MapClose)) == 0 && isFree(v))
                {
                    m.mapQueue.push_back(v);
                    m.setMark(v, Impl::MapOpen);
                }
            }
            m.setMark(p, Impl::MapClose);
        }
        emitClusters(clusters, nullptr, g, options_, result);
        stats.time = secondsSince(startTime);
        return result;
    }
}  // namespace srm
