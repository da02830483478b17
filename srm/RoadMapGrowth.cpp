/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: growth by Alg. 1 (grow(), addCandidate(), bridging and neighbour edges), and the grid segment
// checker.

#include "srm/RoadMap.h"

#include "srm/DistanceField.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"

#include "RoadMapGraph.h"

namespace srm
{
    void RoadMapParams::validate() const
    {
        if (!(minVertexDistance >= 0.0) || !std::isfinite(minVertexDistance))
            throw InvalidArgument("RoadMapParams.minVertexDistance must be finite and >= 0 [m], got " +
                                  numberString(minVertexDistance));
        if (!(maxEdgeLength > 0.0))
            throw InvalidArgument("RoadMapParams.maxEdgeLength must be > 0 [m], got " + numberString(maxEdgeLength));
        if (maxConnectionAttempts < 1)
            throw InvalidArgument("RoadMapParams.maxConnectionAttempts must be >= 1, got " +
                                  std::to_string(maxConnectionAttempts));
        if (beamStride < 1)
            throw InvalidArgument("RoadMapParams.beamStride must be >= 1, got " + std::to_string(beamStride));
        if (!(bridgeRadius >= 0.0) || !std::isfinite(bridgeRadius))
            throw InvalidArgument("RoadMapParams.bridgeRadius must be finite and >= 0 [m], got " +
                                  numberString(bridgeRadius));
        if (maxBridges < 1)
            throw InvalidArgument("RoadMapParams.maxBridges must be >= 1, got " + std::to_string(maxBridges));
        if (!(neighbourRadius >= 0.0) || !std::isfinite(neighbourRadius))
            throw InvalidArgument("RoadMapParams.neighbourRadius must be finite and >= 0 [m], got " +
                                  numberString(neighbourRadius));
        if (maxNeighbours < 1)
            throw InvalidArgument("RoadMapParams.maxNeighbours must be >= 1, got " + std::to_string(maxNeighbours));
    }

    void RoadMap::Impl::bridge(std::size_t v, const SegmentChecker &check, const RoadMapParams &params,
                               GrowthStats &stats, EdgeValidity newEdgeValidity)
    {
        const Position p = position(v);
        const Point q = toPoint(p);
        int checks = 0, made = 0;
        std::vector<std::size_t> joined;
        for (auto it = rtree.qbegin(bgi::nearest(q, static_cast<unsigned>(std::min<std::size_t>(size(), 64))));
             it != rtree.qend() && checks < params.maxConnectionAttempts && made < params.maxBridges; ++it)
        {
            const std::size_t u = it->second;
            if (u == v)
                continue;
            if ((position(u) - p).norm() > params.bridgeRadius)
                break;
            const std::size_t cu = findComponent(u);
            if (cu == findComponent(v) ||
                std::find(joined.begin(), joined.end(), cu) != joined.end())
                continue;
            ++checks;
            if (check)
                ++stats.segmentChecks;
            if (check && !check(position(u), p))
                continue;
            joined.push_back(cu);
            addEdge(u, v, newEdgeValidity, std::nullopt);
            ++stats.bridges;
            ++made;
        }
    }

    void RoadMap::Impl::connectNeighbours(std::size_t v, const SegmentChecker &check, const RoadMapParams &params,
                                          GrowthStats &stats, EdgeValidity newEdgeValidity)
    {
        const Position p = position(v);
        const Point q = toPoint(p);
        int checks = 0, made = 0;
        const unsigned k = static_cast<unsigned>(std::min<std::size_t>(size(), 4 * params.maxNeighbours + 4));
        for (auto it = rtree.qbegin(bgi::nearest(q, k));
             it != rtree.qend() && checks < 2 * params.maxNeighbours && made < params.maxNeighbours; ++it)
        {
            const std::size_t u = it->second;
            if (u == v || findEdge(u, v) != nullptr)
                continue;
            if ((position(u) - p).norm() > params.neighbourRadius)
                break;
            ++checks;
            if (check)
                ++stats.segmentChecks;
            if (check && !check(position(u), p))
                continue;
            addEdge(u, v, newEdgeValidity, std::nullopt);
            ++stats.neighbourEdges;
            ++made;
        }
    }

    std::optional<std::size_t> RoadMap::Impl::addCandidate(const Position &p, const SegmentChecker &check,
                                                           const RoadMapParams &params, GrowthStats &stats,
                                                           EdgeValidity newEdgeValidity)
    {
        ++stats.candidates;
        const std::size_t n = size();
        const std::size_t attempts =
            std::min(n, static_cast<std::size_t>(params.maxConnectionAttempts));  // maxConnectionAttempts >= 1
        if (attempts == 0)
        {
            ++stats.droppedNoConnection;
            return std::nullopt;
        }
        // The common case first: the nearest vertex lies within minVertexDistance and sees p, so p is dropped as
        // too close, exactly as the loop below would find (its first vertex is that one), with the same counts.
        // When that vertex does not see p, the loop goes on from the next one.
        std::optional<std::size_t> blockedNearest;
        if (params.minVertexDistance > 0.0)
        {
            if (buckets.side != params.minVertexDistance)
                bucketVertices(params.minVertexDistance);
            if (const auto near = nearestWithin(p, params.minVertexDistance);
                near && near->second <= params.maxEdgeLength)
            {
                bool free = true;
                if (check)
                {
                    ++stats.segmentChecks;
                    free = check(position(near->first), p);
                }
                if (free)
                {
                    ++stats.droppedTooClose;
                    return std::nullopt;
                }
                blockedNearest = near->first;
            }
        }
        const Point q = toPoint(p);
        for (auto it = rtree.qbegin(bgi::nearest(q, static_cast<unsigned>(attempts))); it != rtree.qend(); ++it)
        {
            const std::size_t id = it->second;
            const double d = (position(id) - p).norm();
            if (d > params.maxEdgeLength)
                break;  // nearest first: every later vertex is farther
            if (blockedNearest && id == *blockedNearest)
                continue;  // checked above
            bool free = true;
            if (check)
            {
                ++stats.segmentChecks;
                // The new vertex gets the highest id: check from the existing vertex, as checkEdge() does.
                free = check(position(id), p);
            }
            if (!free)
                continue;
            if (d < params.minVertexDistance)
            {
                ++stats.droppedTooClose;
                return std::nullopt;
            }
            const std::size_t v = addVertex(p);
            addEdge(id, v, newEdgeValidity, std::nullopt);
            ++stats.added;
            if (params.bridgeRadius > 0.0)
                bridge(v, check, params, stats, newEdgeValidity);
            if (params.neighbourRadius > 0.0)
                connectNeighbours(v, check, params, stats, newEdgeValidity);
            return v;
        }
        ++stats.droppedNoConnection;
        return std::nullopt;
    }

    GrowthStats RoadMap::grow(const LaserScan &scan, const SegmentChecker &check, const UniformSource &uniform,
                              const RoadMapParams &params, EdgeValidity newEdgeValidity)
    {
        params.validate();
        if (!uniform)
            throw InvalidArgument("RoadMap::grow: empty uniform source");
        const Position origin = scan.pose.position();
        if (!isFinite(origin))
            throw InvalidArgument("RoadMap::grow: scan origin " + positionString(origin) + " is not finite");

        // Alg. 1, lines 5-8: one random point per beam, on [0, free length] along it.
        std::vector<Position> candidates;
        const std::size_t stride = static_cast<std::size_t>(params.beamStride);
        candidates.reserve(scan.ranges.size() / stride + 1);
        for (std::size_t i = 0; i < scan.ranges.size(); i += stride)
        {
            const double u = uniform();
            if (!(u >= 0.0 && u <= 1.0))
                throw InvalidArgument("RoadMap::grow: uniform source returned " + numberString(u) + ", outside [0, 1]");
            const double length = scan.freeLength(i);
            const double angle = scan.beamAngle(i);
            const Position c = origin + u * length * Position(std::cos(angle), std::sin(angle));
            if (!isFinite(c))
                throw InvalidArgument("RoadMap::grow: beam " + std::to_string(i) + " gives the non-finite candidate " +
                                      positionString(c) + " (free length " + numberString(length) + ", angle " +
                                      numberString(angle) + ")");
            candidates.push_back(c);
        }

        Impl &m = impl();
        GrowthStats stats;
        if (m.size() == 0)
        {
            m.addVertex(origin);
            stats.rootAdded = true;
        }
        // Alg. 1, lines 10-22, candidates in beam order.
        for (const Position &c : candidates)
            m.addCandidate(c, check, params, stats, newEdgeValidity);
        return stats;
    }

    std::optional<std::size_t> RoadMap::addCandidate(const Position &p, const SegmentChecker &check,
                                                     const RoadMapParams &params, GrowthStats *stats,
                                                     EdgeValidity newEdgeValidity)
    {
        params.validate();
        if (!isFinite(p))
            throw InvalidArgument("RoadMap::addCandidate: candidate " + positionString(p) + " is not finite");
        GrowthStats local;
        const auto result = impl().addCandidate(p, check, params, stats ? *stats : local, newEdgeValidity);
        return result;
    }

    SegmentChecker makeGridSegmentChecker(const OccupancyGrid &grid, const DistanceField &distances, double robotRadius)
    {
        if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
            throw InvalidArgument("makeGridSegmentChecker: robotRadius must be finite and >= 0 [m], got " +
                                  numberString(robotRadius));
        if (distances.geometry() != grid.geometry())
            throw InvalidArgument("makeGridSegmentChecker: the distance field's geometry is not the grid's");
        if (distances.maxDistance() < robotRadius)
            throw InvalidArgument("makeGridSegmentChecker: the distance field is truncated at " +
                                  numberString(distances.maxDistance()) + " m, below robotRadius " +
                                  numberString(robotRadius) + " m");
        const GridGeometry *geometry = &grid.geometry();
        const DistanceField *field = &distances;
        // distance(cell) > 0 and >= robotRadius, as squared cells. The field must not change its geometry or
        // truncation while the checker lives (update() does neither).
        const DistanceField::ClearanceTest clear = distances.clearanceTest(robotRadius, true);
        return [geometry, field, clear](const Position &a, const Position &b)
        {
            // The grid is a rectangle: with both end points inside, so is the whole segment.
            if (!geometry->worldToCell(a) || !geometry->worldToCell(b))
                return false;
            return traverseSegment(*geometry, a, b,
                                   [&](const Index &cell, double, double)
                                   { return geometry->contains(cell) && field->clears(cell, clear); });
        };
    }
}  // namespace srm