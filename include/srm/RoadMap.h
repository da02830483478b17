/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_ROAD_MAP_H
#define SRM_ROAD_MAP_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "srm/LabelMap.h"
#include "srm/LaserScan.h"
#include "srm/Types.h"

namespace srm
{
    class OccupancyGrid;
    class DistanceField;

    /** \brief Validity of a road-map edge on the map it was last checked on. */
    enum class EdgeValidity : std::uint8_t
    {
        Unchecked = 0,  ///< created through unknown space, or never checked since: assumed free (lazy)
        Valid = 1,
        Invalid = 2
    };

    /** \brief Vertex attributes of the semantic road map G (paper Sec. III, IV-B). */
    struct RoadMapVertex
    {
        Position position{0.0, 0.0};
        /** \brief Semantic label (set by the semantic map; Room until then). */
        PlaceType label{PlaceType::Room};
        /** \brief Room / region id (0 = none yet). */
        int roomId{0};
        /** \brief Information gain I of the vertex (set by frontier detection). */
        double informationGain{0.0};
        /** \brief Open vertices are checked by frontier detection; closed ones are skipped (Alg. 2). */
        bool open{true};
    };

    /** \brief Edge attributes of G. */
    struct RoadMapEdge
    {
        /** \brief Euclidean length [m]. */
        double length{0.0};
        /** \brief Edge cost used by searches (the length unless set otherwise, e.g. from an OMPL objective). */
        double cost{0.0};
        EdgeValidity validity{EdgeValidity::Unchecked};
    };

    /** \brief Checks the straight segment between two positions. Returns true when it is collision-free. */
    using SegmentChecker = std::function<bool(const Position &, const Position &)>;

    /** \brief A source of uniform random numbers on [0, 1) (the planners pass ompl::RNG through this, so that a
        seed makes a run reproducible; the core does not depend on OMPL). */
    using UniformSource = std::function<double()>;

    /** \brief Parameters of the road-map growth of Alg. 1. */
    struct RoadMapParams
    {
        /** \brief A candidate whose nearest connectable vertex is nearer than this is dropped [m]. */
        double minVertexDistance{0.5};
        /** \brief Candidates connect only to vertices within this distance [m]
            (default: unlimited, as in Alg. 1; the sensor range is the natural bound). */
        double maxEdgeLength{std::numeric_limits<double>::infinity()};
        /** \brief At most this many nearest vertices are tried for one candidate before it is given up. */
        int maxConnectionAttempts{10};
        /** \brief Use every k-th beam of a scan for a candidate (1 = every beam, as in Alg. 1). */
        int beamStride{1};

        /** \brief \throw InvalidArgument naming the field and value. */
        void validate() const;
    };

    /** \brief Counters of one growth step. */
    struct GrowthStats
    {
        std::size_t candidates{0};
        std::size_t added{0};
        std::size_t droppedTooClose{0};
        std::size_t droppedNoConnection{0};
        std::size_t segmentChecks{0};
    };

    /** \brief Result of a road-map query. */
    struct RoadMapPath
    {
        std::vector<std::size_t> vertices;
        /** \brief Sum of edge costs. */
        double cost{0.0};
        /** \brief Edges found invalid and deleted while answering this query. */
        std::size_t repairs{0};
        /** \brief Searches run (1 + re-searches after repairs). */
        std::size_t searches{0};
    };

    /** \brief The semantic road map G = {V, E} of the paper (Sec. IV-B1, Alg. 1).

        An undirected Boost.Graph adjacency list with vertex and edge attributes, and a Boost.Geometry
        R-tree over vertex positions for nearest-vertex queries. Vertices are never removed (their ids are
        stable); edges are deleted when found invalid. */
    class RoadMap
    {
    public:
        RoadMap();
        ~RoadMap();
        RoadMap(const RoadMap &other);
        RoadMap &operator=(const RoadMap &other);
        RoadMap(RoadMap &&) noexcept;
        RoadMap &operator=(RoadMap &&) noexcept;

        std::size_t vertexCount() const;
        std::size_t edgeCount() const;
        std::size_t addVertex(const Position &p);
        /** \brief Add (or update) the undirected edge u-v; cost defaults to its length. */
        void addEdge(std::size_t u, std::size_t v, EdgeValidity validity = EdgeValidity::Unchecked,
                     std::optional<double> cost = std::nullopt);
        void removeEdge(std::size_t u, std::size_t v);
        bool hasEdge(std::size_t u, std::size_t v) const;
        const RoadMapVertex &vertex(std::size_t v) const;
        RoadMapVertex &vertex(std::size_t v);
        const RoadMapEdge *edge(std::size_t u, std::size_t v) const;
        RoadMapEdge *edge(std::size_t u, std::size_t v);
        std::vector<std::size_t> neighbors(std::size_t v) const;
        /** \brief All edges as (u, v) pairs with u < v. */
        std::vector<std::pair<std::size_t, std::size_t>> edges() const;

        /** \brief Vertex nearest to \a p, or nothing for an empty map. R-tree query, O(log n). */
        std::optional<std::size_t> nearest(const Position &p) const;
        /** \brief Up to \a k vertices nearest to \a p, nearest first. */
        std::vector<std::size_t> nearestK(const Position &p, std::size_t k) const;
        /** \brief Vertices within \a radius of \a p [m]. */
        std::vector<std::size_t> withinRadius(const Position &p, double radius) const;

        /** \brief Alg. 1 for one scan: for each beam a candidate at a uniform random distance on
            [0, freeLength(beam)] along it; each candidate (in beam order) connects to the nearest vertex whose
            segment \a check accepts (nearest first, at most params.maxConnectionAttempts tries, only within
            maxEdgeLength), and is dropped when that vertex is nearer than params.minVertexDistance. An empty
            road map first gets the scan's origin as its root. Edges made here are marked Valid when \a check
            was exact on known space, so callers pass \a newEdgeValidity (Unchecked when the check treated unknown
            space as free). */
        GrowthStats grow(const LaserScan &scan, const SegmentChecker &check, const UniformSource &uniform,
                         const RoadMapParams &params = RoadMapParams(),
                         EdgeValidity newEdgeValidity = EdgeValidity::Unchecked);

        /** \brief Add one candidate point by the rule of Alg. 1 (as grow() does for each beam). Returns the new
            vertex id, or nothing when it was dropped. */
        std::optional<std::size_t> addCandidate(const Position &p, const SegmentChecker &check,
                                                const RoadMapParams &params, GrowthStats *stats = nullptr,
                                                EdgeValidity newEdgeValidity = EdgeValidity::Unchecked);

        /** \brief A* from \a start to \a goal with the Euclidean distance as heuristic (admissible when edge
            costs are at least their lengths; with other costs pass \a heuristicScale = 0 for Dijkstra), with
            lazy validation: the edges of the found path that are not yet Valid are checked with \a check; invalid
            ones are deleted and the search repeats, until a path of valid edges is found or none remains.
            \a shouldStop is polled between searches and inside long searches (may be empty). */
        std::optional<RoadMapPath> findPath(std::size_t start, std::size_t goal, const SegmentChecker &check,
                                            const std::function<bool()> &shouldStop = {},
                                            double heuristicScale = 1.0);

        /** \brief Dijkstra on the current edges without any validation (reference for tests). */
        std::optional<RoadMapPath> dijkstra(std::size_t start, std::size_t goal) const;

        /** \brief Mark every Valid edge Unchecked (after the map changed, e.g. when loading on another map). */
        void invalidateChecks();

        /** \brief Write the road map as text (YAML-free, line based; vertices then edges).
            \throw FileError when it cannot be written. */
        void save(const std::string &path) const;
        /** \brief Read a road map written by save(). \throw FileError naming the file, line and value. */
        static RoadMap load(const std::string &path);

        void clear();

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Segment check on an occupancy grid for a disc robot: every cell the segment crosses
        (traverseSegment) must be at least \a robotRadius from the nearest Occupied cell by \a distances
        (a DistanceField of the grid's Occupied cells); Unknown cells count as free. Segments leaving the grid are
        invalid. */
    SegmentChecker makeGridSegmentChecker(const OccupancyGrid &grid, const DistanceField &distances,
                                          double robotRadius);
}  // namespace srm

#endif
