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
#include <utility>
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
        Valid = 1,      ///< checked and found collision-free
        Invalid = 2     ///< checked and found blocked: never traversed by searches
    };

    /** \brief Vertex attributes of the semantic road map G (paper Sec. III, IV-B). */
    struct RoadMapVertex
    {
        /** \brief World position [m]. Indexed by the road map's R-tree: do not change it in place. */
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
        /** \brief Euclidean length between the end vertices [m]. */
        double length{0.0};
        /** \brief Edge cost used by searches, finite and >= 0 (the length unless set otherwise, e.g. from an OMPL
            objective). */
        double cost{0.0};
        /** \brief Result of the last collision check of the edge. */
        EdgeValidity validity{EdgeValidity::Unchecked};
    };

    /** \brief Checks the straight segment between two positions [m]. Returns true when it is collision-free.
        An empty checker accepts every segment. */
    using SegmentChecker = std::function<bool(const Position &, const Position &)>;

    /** \brief A source of uniform random numbers on [0, 1) (the planners pass ompl::RNG through this, so that a
        seed makes a run reproducible; the core does not depend on OMPL). */
    using UniformSource = std::function<double()>;

    /** \brief Parameters of the road-map growth of Alg. 1. */
    struct RoadMapParams
    {
        /** \brief A candidate whose nearest connectable vertex is nearer than this is dropped [m], >= 0 and finite
            (the paper's threshold on l = ||v_hat - v_r||). */
        double minVertexDistance{0.5};
        /** \brief Candidates connect only to vertices within this distance [m], > 0
            (default: unlimited, as in Alg. 1; the sensor range is the natural bound). */
        double maxEdgeLength{std::numeric_limits<double>::infinity()};
        /** \brief At most this many nearest vertices are tried (segment checks) for one candidate before it is
            given up, >= 1 (Alg. 1 tries every vertex; this bounds the cost of a candidate in a closed pocket). */
        int maxConnectionAttempts{10};
        /** \brief Use every k-th beam of a scan for a candidate, >= 1 (1 = every beam, as in Alg. 1). */
        int beamStride{1};
        /** \brief Beyond Alg. 1 (0 = off, Alg. 1 exactly): a new vertex also connects to the nearest vertex of every
            *other* connected component within this distance whose segment is free [m].

            Alg. 1 gives each candidate one edge, so G is a tree; when lazy validation deletes an edge that turned out
            blocked, the tree splits for good and its parts never join again. With bridging, parts that meet again
            are reconnected (and a road map with several roots merges). */
        double bridgeRadius{0.0};
        /** \brief At most this many bridging edges per new vertex, >= 1. */
        int maxBridges{2};
        /** \brief Beyond Alg. 1 (0 = off): a new vertex also connects to up to maxNeighbours more vertices within this
            distance, nearest first, whose segments are free [m] (PRM's k-nearest connection). A tree's paths detour
            through its branches; these short cuts make paths on G close to the shortest, at a few more edges per
            vertex. */
        double neighbourRadius{0.0};
        /** \brief At most this many extra edges per new vertex (neighbourRadius), >= 1. */
        int maxNeighbours{4};

        /** \brief Check the ranges above. \throw InvalidArgument naming the field and value. */
        void validate() const;
    };

    /** \brief Counters of one growth step (grow() or addCandidate()). Every candidate is counted in exactly one of
        added, droppedTooClose and droppedNoConnection. */
    struct GrowthStats
    {
        /** \brief Candidate points processed. */
        std::size_t candidates{0};
        /** \brief Candidates added as vertices, each with one edge. */
        std::size_t added{0};
        /** \brief Candidates whose nearest connectable vertex was nearer than minVertexDistance. */
        std::size_t droppedTooClose{0};
        /** \brief Candidates with no connectable vertex among the ones tried (or an empty road map). */
        std::size_t droppedNoConnection{0};
        /** \brief Calls of the segment checker. */
        std::size_t segmentChecks{0};
        /** \brief Bridging edges made (RoadMapParams::bridgeRadius). */
        std::size_t bridges{0};
        /** \brief Extra edges made to neighbours (RoadMapParams::neighbourRadius). */
        std::size_t neighbourEdges{0};
        /** \brief True when grow() added the scan origin as the root of an empty road map (not counted in added). */
        bool rootAdded{false};
    };

    /** \brief Result of a road-map query. */
    struct RoadMapPath
    {
        /** \brief Vertex ids from start to goal (both included; one vertex when start == goal). */
        std::vector<std::size_t> vertices;
        /** \brief Sum of edge costs. */
        double cost{0.0};
        /** \brief Edges found invalid and deleted while answering this query. */
        std::size_t repairs{0};
        /** \brief Edges made to rejoin the road map after deletions (setReconnection()). */
        std::size_t reconnections{0};
        /** \brief Searches run (1 + re-searches after repairs). */
        std::size_t searches{0};
        /** \brief Vertices expanded, summed over all searches. */
        std::size_t expansions{0};
        /** \brief Calls of the segment checker (lazy edge checks). */
        std::size_t edgeChecks{0};
    };

    /** \brief One entry of a road map's change journal (RoadMap::changesSince()): what changed, and where. A consumer
        that mirrors the road map reads the current state of the named vertex or edge (it may have changed again
        since: a later entry names it too). */
    struct RoadMapChange
    {
        enum class Kind : std::uint8_t
        {
            VertexAdded,  ///< vertex u (= v) was added (vertices are never removed: ids only grow)
            EdgeAdded,    ///< edge u-v was added
            EdgeRemoved,  ///< edge u-v was removed
            EdgeChanged   ///< edge u-v got new attributes (validity, cost) from addEdge(), setEdgeValidity(),
                          ///< findPath() or a write through edge()
        };
        Kind kind{Kind::VertexAdded};
        std::size_t u{0};
        std::size_t v{0};
    };

    /** \brief A point in a road map's change history (RoadMap::revision()). */
    struct RoadMapRevision
    {
        /** \brief Identity of the history; a new one (unique in the process) whenever the road map is replaced as a
            whole: construction, copy, assignment, clear(), load(), setEdgeCost(), invalidateChecks(). 0 is never
            used (a default-constructed revision is behind every road map). */
        std::uint64_t history{0};
        /** \brief Changes recorded in this history so far. */
        std::uint64_t changes{0};
    };

    inline bool operator==(const RoadMapRevision &a, const RoadMapRevision &b)
    {
        return a.history == b.history && a.changes == b.changes;
    }

    inline bool operator!=(const RoadMapRevision &a, const RoadMapRevision &b)
    {
        return !(a == b);
    }

    /** \brief The semantic road map G = {V, E} of the paper (Sec. IV-B1, Alg. 1).

        An undirected Boost.Graph adjacency list with vertex and edge attributes, and a Boost.Geometry
        R-tree (R*-tree) over vertex positions for nearest-vertex queries. Vertices are never removed (their ids
        0 .. vertexCount() - 1 are stable); edges are deleted when found invalid. There is at most one edge
        between two vertices and no self-loop.

        Copies are deep. A moved-from road map is empty and usable. Not thread-safe (findPath() uses scratch
        memory of the map, and even the const revision() and changesSince() update the change journal).

        Change journal: every structural change (vertex added, edge added, removed or given new attributes) is
        recorded, so that a consumer that mirrors the road map (srm::planners::SRM::useRoadMap()) can apply only the
        changes since it last looked (revision(), changesSince()), in time proportional to them. Writes through the
        pointer of the non-const edge() are found by comparing the edge with its state when the pointer was handed
        out; they are journaled at the next revision() or changesSince() (or after more than edgeCount() further
        calls of edge()): do not keep such a pointer across them, and prefer setEdgeValidity(). Vertex attributes
        other than the position (label, room, gain, open) are not journaled.

        @par External documentation
        X. Wang, Z. Zhu, Y. Li, M. Q.-H. Meng, C. W. de Silva: SRM: An Efficient Framework for Autonomous
        Robotic Exploration in Indoor Environments, Sec. IV-B1 and Alg. 1. */
    class RoadMap
    {
    public:
        RoadMap();
        ~RoadMap();
        RoadMap(const RoadMap &other);
        RoadMap &operator=(const RoadMap &other);
        RoadMap(RoadMap &&) noexcept;
        RoadMap &operator=(RoadMap &&) noexcept;

        /** \brief Number of vertices |V|. */
        std::size_t vertexCount() const;
        /** \brief Number of edges |E|. */
        std::size_t edgeCount() const;
        /** \brief Add a vertex at \a p [m] with default attributes; returns its id (= the previous vertexCount()).
            \throw InvalidArgument when \a p is not finite. */
        std::size_t addVertex(const Position &p);
        /** \brief Add (or update) the undirected edge u-v; its length is the distance of the vertices, its cost
            defaults to that length (or to the edge cost function's value, setEdgeCost()).
            \throw InvalidArgument when u or v is not a vertex, u == v, or \a cost is negative or not finite. */
        void addEdge(std::size_t u, std::size_t v, EdgeValidity validity = EdgeValidity::Unchecked,
                     std::optional<double> cost = std::nullopt);
        /** \brief Remove the edge u-v; nothing happens when there is none. \throw InvalidArgument when u or v is
            not a vertex. */
        void removeEdge(std::size_t u, std::size_t v);
        /** \brief True when the edge u-v exists (whatever its validity). \throw InvalidArgument when u or v is not
            a vertex. */
        bool hasEdge(std::size_t u, std::size_t v) const;
        /** \brief Attributes of vertex \a v; the reference is valid until the next addVertex(), clear() or
            assignment. \throw InvalidArgument when \a v is not a vertex. */
        const RoadMapVertex &vertex(std::size_t v) const;
        /** \brief Attributes of vertex \a v, for setting label, room id, gain and the open flag. The position must
            not be changed through this reference (the R-tree and the edge lengths would go stale). Valid until the
            next addVertex(), clear() or assignment.
            \throw InvalidArgument when \a v is not a vertex. */
        RoadMapVertex &vertex(std::size_t v);
        /** \brief Attributes of the edge u-v, or nullptr when there is none. The pointer is valid until the edge is
            removed or the map is cleared, assigned or loaded. \throw InvalidArgument when u or v is not a
            vertex. */
        const RoadMapEdge *edge(std::size_t u, std::size_t v) const;
        /** \brief Mutable attributes of the edge u-v (cost must stay finite and >= 0), or nullptr. Writes through the
            pointer are journaled later (see the class documentation; setEdgeValidity() journals at once).
            \throw InvalidArgument when u or v is not a vertex. */
        RoadMapEdge *edge(std::size_t u, std::size_t v);
        /** \brief Vertices adjacent to \a v (through edges of any validity). \throw InvalidArgument when \a v is
            not a vertex. */
        std::vector<std::size_t> neighbors(std::size_t v) const;
        /** \brief All edges as (u, v) pairs with u < v, sorted. */
        std::vector<std::pair<std::size_t, std::size_t>> edges() const;

        /** \brief Vertex nearest to \a p, or nothing for an empty map. R-tree query, O(log n). */
        std::optional<std::size_t> nearest(const Position &p) const;
        /** \brief Up to \a k vertices nearest to \a p, nearest first (ties in any order). */
        std::vector<std::size_t> nearestK(const Position &p, std::size_t k) const;
        /** \brief Vertices within \a radius of \a p [m] (distance <= radius), nearest first. Nothing for a negative
            or NaN radius. */
        std::vector<std::size_t> withinRadius(const Position &p, double radius) const;

        /** \brief Alg. 1 for one scan.

            First, for each used beam i (i = 0, beamStride, 2 beamStride, ...) a candidate at distance
            uniform() * scan.freeLength(i) along the beam from the scan origin (one uniform() call per used beam,
            in beam order). Then each candidate, in beam order, goes through addCandidate(). An empty road map
            first gets the scan's origin as its root (unchecked: the robot stands there).

            \param scan the laser scan; its pose is the origin of the beams
            \param check segment checker on the current map (empty: every segment is free)
            \param uniform source of uniform numbers on [0, 1)
            \param params growth parameters
            \param newEdgeValidity validity given to the new edges: Valid when \a check is exact on known space
                   and treats no unknown space as free, Unchecked (default) when it treated unknown space as free
                   (such edges are validated lazily by findPath())
            \return the counters of this step
            \throw InvalidArgument when params are invalid, \a uniform is empty or returns a value outside [0, 1],
                   or the scan origin is not finite. */
        GrowthStats grow(const LaserScan &scan, const SegmentChecker &check, const UniformSource &uniform,
                         const RoadMapParams &params = RoadMapParams(),
                         EdgeValidity newEdgeValidity = EdgeValidity::Unchecked);

        /** \brief Add one candidate point \a p [m] by the rule of Alg. 1 (as grow() does for each beam).

            The vertices are visited nearest first (incremental R-tree nearest query), at most
            params.maxConnectionAttempts of them and only those within params.maxEdgeLength; the first one whose
            segment to \a p passes \a check is v_hat. When ||v_hat - p|| < params.minVertexDistance, \a p is dropped;
            otherwise \a p becomes a vertex with the edge p-v_hat (validity \a newEdgeValidity). On an empty road
            map nothing is added (add the root with addVertex()).

            \param stats counters to add to (may be null)
            \return the new vertex id, or nothing when the candidate was dropped
            \throw InvalidArgument when params are invalid or \a p is not finite. */
        std::optional<std::size_t> addCandidate(const Position &p, const SegmentChecker &check,
                                                const RoadMapParams &params, GrowthStats *stats = nullptr,
                                                EdgeValidity newEdgeValidity = EdgeValidity::Unchecked);

        /** \brief A* from \a start to \a goal with lazy edge validation (paper Sec. IV-B1).

            The search uses the edge costs, skips Invalid edges and assumes Unchecked ones free; its heuristic is
            heuristicScale * ||p - p_goal||, admissible when every edge cost is at least its length and
            heuristicScale <= 1 (the result is then a minimum-cost path of the graph searched; pass 0 for Dijkstra
            when costs can be shorter than lengths, > 1 for a faster, weighted A*). When a path is found, its
            edges that are not Valid are checked with \a check: those that pass become Valid, those that fail are
            deleted (counted in repairs), and if any failed the search repeats on the repaired graph, until a path
            of Valid edges is found or none remains. With an empty \a check no edge is checked or marked.

            \param shouldStop polled before every search and every 256 expansions inside one (may be empty);
                   when it returns true the query ends with nothing (the repairs made so far are kept)
            \return the path, or nothing when the goal is unreachable or the query was stopped
            \throw InvalidArgument when start or goal is not a vertex, or heuristicScale is negative or not
                   finite. */
        std::optional<RoadMapPath> findPath(std::size_t start, std::size_t goal, const SegmentChecker &check,
                                            const std::function<bool()> &shouldStop = {}, double heuristicScale = 1.0);

        /** \brief Dijkstra (boost::dijkstra_shortest_paths) on the edge costs, skipping Invalid edges, without any
            validation (reference for tests). \throw InvalidArgument when start or goal is not a vertex. */
        std::optional<RoadMapPath> dijkstra(std::size_t start, std::size_t goal) const;
        /** \brief Single-source Dijkstra on the edge costs, skipping Invalid edges: the cost from \a source to every
            vertex (infinity when unreachable), and optionally each vertex's predecessor (itself when unreached or
            the source). Unchecked edges count \a uncheckedFactor times their cost (>= 1; infinity: only Valid
            edges are used), so that ways not yet known to be free can be made to look longer.
            \throw InvalidArgument when \a source is not a vertex or \a uncheckedFactor is below 1. */
        std::vector<double> distancesFrom(std::size_t source, std::vector<std::size_t> *predecessors = nullptr,
                                          double uncheckedFactor = 1.0) const;
        /** \brief Multi-source Dijkstra, as distancesFrom(source): every vertex's least (offset of a source + cost from
            it), \a sources given as (vertex, offset >= 0). \throw InvalidArgument for a source that is no vertex, an
            offset that is negative or not finite, or \a uncheckedFactor below 1. */
        std::vector<double> distancesFrom(const std::vector<std::pair<std::size_t, double>> &sources,
                                          double uncheckedFactor = 1.0) const;

        /** \brief Beyond the paper: when lazy validation in findPath() deletes an edge whose two ends are then no longer
            connected (G is a tree under Alg. 1, so every deletion splits it), join the two parts again by the
            shortest free segment between vertices within \a radius of the deleted edge's ends (at most \a attempts
            checks, made with findPath()'s checker; the new edge is Valid). 0 turns it off (the paper's rule).
            The setting is part of the road map (copied with it, not saved). \throw InvalidArgument for a bad radius. */
        void setReconnection(double radius, std::size_t attempts = 20);

        /** \brief Cost of the edge between two vertex positions (finite, >= 0). */
        using EdgeCostFunction = std::function<double(const Position &, const Position &)>;
        /** \brief Set the cost of every edge to \a cost of its end positions, and use \a cost for every edge added
            later without an explicit cost (by addEdge(), grow(), addCandidate() and reconnection); an empty function
            returns to lengths. This is how a planner makes the road map's searches follow an OMPL optimization
            objective. The function is copied with the road map (a copy shares what it captures), not saved.
            \throw InvalidArgument when \a cost gives a negative or non-finite value (the edges already updated keep
            their new cost). */
        void setEdgeCost(EdgeCostFunction cost);
        /** \brief True when an edge cost function is set. */
        bool hasEdgeCost() const;
        /** \brief The reconnection radius [m] (0 = off). */
        double reconnectionRadius() const;

        /** \brief Representative vertex of \a v's connected component, by the edges that are not Invalid (vertices
            with equal representatives are connected). \throw InvalidArgument for an unknown id. */
        std::size_t component(std::size_t v) const;
        /** \brief Number of connected components. */
        std::size_t componentCount() const;

        /** \brief Mark every checked edge (Valid or Invalid) Unchecked, after the map changed (e.g. when loading the
            road map on another map). */
        void invalidateChecks();

        /** \brief Write the road map as text, atomically (writeFileAtomically()).

            Line based, '#' starts a comment line:
            \code
            srm-roadmap 1
            vertices <N>
            <id> <x> <y> <label room|connection> <roomId> <informationGain> <open 0|1>   (N lines, id = 0 .. N-1)
            edges <M>
            <u> <v> <length> <cost> <validity unchecked|valid|invalid>                    (M lines)
            \endcode
            Numbers are written with 17 significant digits, so load() gives back the same values.
            \throw FileError when it cannot be written. */
        void save(const std::string &path) const;
        /** \brief Read a road map written by save(). Edge lengths are recomputed from the vertex positions and must
            agree with the stored ones.
            \throw FileError naming the file, the field, the line number and the bad value. */
        static RoadMap load(const std::string &path);

        /** \brief Remove all vertices and edges. */
        void clear();

        /** \brief Set the validity of the existing edge u-v (journaled; the components follow an edge that becomes
            Invalid or stops being Invalid). \throw InvalidArgument when u or v is not a vertex or there is no edge
            u-v. */
        void setEdgeValidity(std::size_t u, std::size_t v, EdgeValidity validity);

        /** \brief The current point of the change history. O(1) (plus the writes through edge() pointers, see
            above). */
        RoadMapRevision revision() const;
        /** \brief The changes since \a since (a revision() of this road map), oldest first: O(changes). Nothing when
            \a since is of another history (the map was replaced as a whole since), is ahead of revision(), or is
            older than the retained part of the journal (at least the last max(2048, 2 (|V| + |E|)) changes are
            kept): the consumer must then read the whole road map again. */
        std::optional<std::vector<RoadMapChange>> changesSince(const RoadMapRevision &since) const;

    private:
        struct Impl;
        std::unique_ptr<Impl> impl_;
        Impl &impl();
        const Impl &impl() const;
    };

    /** \brief Segment check on an occupancy grid for a disc robot of radius \a robotRadius [m].

        A segment passes when both end points lie inside the grid and every cell it crosses (traverseSegment(),
        which visits every cell whose interior the segment touches) is no obstacle of \a distances and has
        distances.distance(cell) >= robotRadius. \a distances is a DistanceField of the grid's Occupied cells, so
        Unknown cells count as free (lazy validation handles them).

        Discretisation: distances are between cell centres. Every point q of an accepted segment lies in a crossed
        cell c, within half a cell diagonal (resolution * sqrt(2) / 2) of c's centre, so q is at least
        robotRadius - resolution * sqrt(2) / 2 from every Occupied cell centre, and at least
        robotRadius - resolution * sqrt(2) from every Occupied cell's area. Conversely a wall cell within
        robotRadius of a crossed cell's centre is always seen; a segment may be rejected although its true
        clearance exceeds robotRadius by up to the same half diagonal. Inflate robotRadius by resolution *
        sqrt(2) / 2 for a conservative check against cell centres.

        The checker keeps references to \a grid and \a distances: both must outlive it; it sees their later
        updates. Cost: O(segment length / resolution).
        \throw InvalidArgument when robotRadius is negative or not finite, the field's geometry is not the grid's,
               or distances.maxDistance() < robotRadius (the field could not tell the clearance). */
    SegmentChecker makeGridSegmentChecker(const OccupancyGrid &grid, const DistanceField &distances,
                                          double robotRadius);
}  // namespace srm

#endif
