/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// SrmFrontierDetector, fast frontier detection on the road map (Alg. 2): the public interface, the call (views
// kept, cast or skipped per vertex) and the evaluation of the views (gains, open flags, clusters' vertices).

#include "srm/FrontierDetector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "SrmFrontierDetectorImpl.h"
#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

namespace srm
{
    using detail::Clock;
    using detail::emitClusters;
    using detail::noVertex;
    using detail::secondsSince;

    // ---------------------------------------------------------------------------------------------------------
    // Evaluating the views: gains, open flags and the clusters' vertices

    bool SrmFrontierDetector::Impl::anyReported(const OccupancyGrid &grid, const std::vector<std::uint32_t> &seenCells,
                                                const FrontierOptions &options, FrontierStats &stats)
    {
        const GridGeometry &g = grid.geometry();
        for (const std::uint32_t i : seenCells)
        {
            const int id = labels.classify(grid, g.fromLinear(i), i, options, stats);
            if (id >= 0 && labels.clusters()[static_cast<std::size_t>(id)].size() >= options.minClusterSize)
                return true;
        }
        return false;
    }

    std::size_t SrmFrontierDetector::Impl::evaluate(const OccupancyGrid &grid, std::size_t v,
                                                    const std::vector<std::uint32_t> &seenCells,
                                                    const FrontierOptions &options, FrontierStats &stats,
                                                    bool &seesReported)
    {
        const GridGeometry &g = grid.geometry();
        touched.clear();
        for (const std::uint32_t i : seenCells)
        {
            const int id = labels.classify(grid, g.fromLinear(i), i, options, stats);
            if (id < 0)
                continue;  // no longer a frontier cell (Notified: a change not reported)
            const auto cid = static_cast<std::size_t>(id);
            if (cid >= clusterLastVertex.size())
            {
                clusterLastVertex.resize(cid + 1, noVertex);
                clusterVisible.resize(cid + 1, 0);
                clusterVertices.resize(cid + 1);
            }
            if (clusterLastVertex[cid] != v)
            {
                clusterLastVertex[cid] = v;
                clusterVisible[cid] = 0;
                touched.push_back(id);
            }
            ++clusterVisible[cid];
        }
        std::size_t gain = 0;
        seesReported = false;
        const auto &clusters = labels.clusters();
        for (const int id : touched)
        {
            const auto cid = static_cast<std::size_t>(id);
            clusterVertices[cid].push_back(v);
            if (clusters[cid].size() >= options.minClusterSize)
            {
                gain += clusterVisible[cid];
                seesReported = true;
            }
        }
        return gain;
    }

    // ---------------------------------------------------------------------------------------------------------
    // Interface and the call (Alg. 2)

    SrmFrontierDetector::SrmFrontierDetector(const FrontierOptions &options)
      : FrontierDetector(options), impl_(std::make_unique<Impl>())
    {
    }

    SrmFrontierDetector::~SrmFrontierDetector() = default;

    std::string SrmFrontierDetector::name() const
    {
        return options_.pruning ? "srm" : "srm-unpruned";
    }

    int SrmFrontierDetector::rayCount(const FrontierOptions &options, double resolution)
    {
        if (!(resolution > 0.0) || !std::isfinite(resolution))
        {
            std::ostringstream s;
            s << "SrmFrontierDetector: resolution = " << resolution << ", expected > 0 and finite [m/cell]";
            throw InvalidArgument(s.str());
        }
        const double n = options.rays > 0 ? static_cast<double>(options.rays)
                                          : std::ceil(2.0 * M_PI * options.scopeRadius / resolution);
        if (!(n <= magic::maxRays))
        {
            std::ostringstream s;
            s << "SrmFrontierDetector: " << n << " rays (scopeRadius = " << options.scopeRadius
              << " m, resolution = " << resolution << " m/cell), expected at most " << magic::maxRays;
            throw InvalidArgument(s.str());
        }
        return std::max(1, static_cast<int>(n));
    }

    std::vector<Index> SrmFrontierDetector::scopeCells(const OccupancyGrid &grid, const Position &position,
                                                       const FrontierOptions &options)
    {
        const GridGeometry &g = grid.geometry();
        const int n = rayCount(options, g.resolution);
        std::vector<Index> cells;
        const auto start = g.worldToCell(position);
        if (!start || grid.state(*start) != CellState::Free)
            return cells;
        std::vector<bool> seen(g.cellCount(), false);
        for (int k = 0; k < n; ++k)
        {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            const Position end = position + options.scopeRadius * Position(std::cos(a), std::sin(a));
            traverseSegment(g, position, end,
                            [&](const Index &c, double, double)
                            {
                                const std::size_t i = g.linear(c);
                                if (grid.state(i) != CellState::Free)
                                    return false;
                                if (!seen[i])
                                {
                                    seen[i] = true;
                                    cells.push_back(c);
                                }
                                return true;
                            });
        }
        return cells;
    }

    void SrmFrontierDetector::notifyChanged(const Index &min, const Index &max)
    {
        Impl &m = *impl_;
        if (!m.tracking)
            return;  // the next call re-opens every closed vertex and casts every view anyway
        const GridGeometry &g = m.trackedGeometry;
        const int x0 = std::max(min.x(), 0), y0 = std::max(min.y(), 0);
        const int x1 = std::min(max.x(), g.width - 1), y1 = std::min(max.y(), g.height - 1);
        if (x0 > x1 || y0 > y1)
            return;
        const int b = magic::reopenBlockSize;
        for (int by = y0 / b; by <= y1 / b; ++by)
            for (int bx = x0 / b; bx <= x1 / b; ++bx)
                m.markChanged(Index(std::max(x0, bx * b), std::max(y0, by * b)),
                              Index(std::min(x1, bx * b + b - 1), std::min(y1, by * b + b - 1)), true);
    }

    void SrmFrontierDetector::reset()
    {
        impl_->tracking = false;
        impl_->codesValid = false;
        impl_->views.clear();
        impl_->dirtyList.clear();
        impl_->dirtyWords.clear();
    }

    FrontierResult SrmFrontierDetector::detect(const OccupancyGrid &grid, RoadMap &roadMap, const Position & /*robot*/)
    {
        const auto startTime = Clock::now();
        Impl &m = *impl_;
        const GridGeometry &g = grid.geometry();
        m.setDirections(rayCount(options_, g.resolution));
        FrontierResult result;
        FrontierStats &stats = result.stats;
        m.labels.begin(g);
        if (m.seen.size() != g.cellCount())
        {
            m.seen.assign(g.cellCount(), 0);
            m.seenStamp = 0;
        }
        m.clusterLastVertex.clear();
        m.clusterVisible.clear();
        m.clusterVertices.clear();

        const std::size_t n = roadMap.vertexCount();
        result.vertexGain.assign(n, 0.0);
        const bool tracked = options_.pruning && options_.reopen != ReopenPolicy::Never;
        if (tracked)
        {
            if (!m.tracking || m.trackedGeometry != g)
                m.startTracking(grid, options_);
            else
            {
                m.firstTrackedCall = false;
                if (options_.reopen == ReopenPolicy::TrackGrid)
                    m.diffGrid(grid, stats);
            }
            if (m.views.size() > n)
                m.views.resize(n);
            m.views.resize(n);
            m.updateFrontierMap(grid, options_, stats);
            m.beginFrontierBlocks();
            m.collectTriggers(grid, options_, stats);
        }

        for (std::size_t v = 0; v < n; ++v)
        {
            RoadMapVertex &vertex = roadMap.vertex(v);
            if (!tracked)
            {
                // No views kept: cast every ray of every (open) vertex.
                if (options_.pruning && !vertex.open)
                {
                    vertex.informationGain = 0.0;
                    continue;
                }
                ++stats.verticesChecked;
                m.newHits.clear();
                const auto start = g.worldToCell(vertex.position);
                if (start && grid.state(*start) == CellState::Free)
                    m.castRays(grid, vertex.position, nullptr, nullptr, false, options_, stats);
                m.distinctCells(m.newHits, m.cells);
                bool seesReported = false;
                const std::size_t gain = m.evaluate(grid, v, m.cells, options_, stats, seesReported);
                result.vertexGain[v] = static_cast<double>(gain);
                vertex.informationGain = static_cast<double>(gain);
                if (!seesReported && options_.pruning)
                {
                    vertex.open = false;
                    ++stats.verticesClosed;
                }
                continue;
            }

            Impl::View &view = m.views[v];
            const bool wasOpen = vertex.open;
            if (view.kind != Impl::View::None && !(view.position == vertex.position))
                view.kind = Impl::View::None;  // not the vertex this view was cast for
            const bool ours = view.kind != Impl::View::None && !view.leftOpen;
            if (!wasOpen && !ours)
            {
                // Closed by someone else: re-opened on the first call, or on a change within its reach.
                if (!m.firstTrackedCall && !m.dirtyWithinReach(g, vertex.position, options_))
                {
                    vertex.informationGain = 0.0;
                    continue;
                }
                vertex.open = true;
                ++stats.verticesReopened;
                view.kind = Impl::View::None;
            }
            // The scope test: a vertex with no frontier cell of a reported cluster within scopeRadius sees none; it
            // is closed without casting, and re-checked when a reported cluster with a new cell comes near.
            auto skipped = [&]
            {
                Impl::skip(view, vertex.position);
                if (vertex.open)
                    ++stats.verticesClosed;
                vertex.open = false;
                vertex.informationGain = 0.0;
            };
            bool cast = false;
            if (view.kind == Impl::View::Skipped)
            {
                if (!m.triggeredNear(g, vertex.position, options_) ||
                    !m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                m.fullCast(grid, view, vertex.position, options_, stats);
                cast = true;
            }
            else if (view.kind == Impl::View::None)
            {
                if (!m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                m.fullCast(grid, view, vertex.position, options_, stats);
                cast = true;
            }
            else
            {
                // A closed vertex follows only the growing changes: its view may keep cells it no longer sees, so
                // when that superset meets a reported cluster, it is cast again in full before being re-opened.
                const bool closed = !vertex.open;
                if (m.needsUpdate(view, closed) && !m.reportedInScope(grid, vertex.position, options_, stats))
                {
                    skipped();
                    continue;
                }
                cast = m.update(grid, view, closed, options_, stats);
                if (closed && m.anyReported(grid, view.cells, options_, stats))
                {
                    m.fullCast(grid, view, vertex.position, options_, stats);
                    cast = true;
                }
            }
            if (cast)
            {
                ++stats.verticesChecked;
                if (!vertex.open)
                    ++stats.verticesRechecked;
            }
            bool seesReported = false;
            const std::size_t gain = m.evaluate(grid, v, view.cells, options_, stats, seesReported);
            if (seesReported && !vertex.open)
                ++stats.verticesReopened;
            if (!seesReported && vertex.open)
                ++stats.verticesClosed;
            vertex.open = seesReported;
            view.leftOpen = seesReported;
            result.vertexGain[v] = static_cast<double>(gain);
            vertex.informationGain = static_cast<double>(gain);
        }
        if (tracked)
            m.clearDirty();
        emitClusters(m.labels.clusters(), &m.clusterVertices, g, options_, result);
        stats.time = secondsSince(startTime);
        return result;
    }
}  // namespace srm
