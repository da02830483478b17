/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Private header of srm::planners::SRM (not installed): the planner's road map, query and growth state (SRM::Impl),
// shared by SRM.cpp (the OMPL planner), SRMSearch.cpp (A*, lazy validation, local reconnection, approximate solutions),
// SRMGrowth.cpp (virtual scans, standalone growth) and SRMQuery.cpp (query vertices, given road map and undo log).

#ifndef SRM_PLANNERS_SRM_GRAPH_H
#define SRM_PLANNERS_SRM_GRAPH_H

#include "srm/planners/SRM.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <tuple>
#include <typeinfo>
#include <utility>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

namespace srm
{
    namespace planners
    {
        namespace magic
        {
            /** \brief Rays of one virtual scan. */
            static const unsigned int RAYS_PER_SCAN = 8;
            /** \brief Fraction of the space's maximum extent used as ray length when no range is set. */
            static const double RANGE_FRACTION = 0.2;
            /** \brief Fraction of the range used as Alg. 1's minimum vertex distance when none is set. */
            static const double MIN_DISTANCE_FRACTION = 0.2;
            /** \brief Nearest vertices tried per candidate. */
            static const unsigned int MAX_CONNECTION_ATTEMPTS = 10;
            /** \brief Nearest vertices a start or goal state connects to. */
            static const unsigned int QUERY_CONNECTIONS = 5;
            /** \brief Bridges (motions to other components) tried per new vertex. */
            static const unsigned int MAX_BRIDGES = 2;
            /** \brief Checks of the reconnection after one lazy deletion. */
            static const std::size_t RECONNECT_ATTEMPTS = 20;
            /** \brief Expansions between two polls of the termination condition in a search. */
            static const unsigned int POLL_EXPANSIONS = 256;
            /** \brief A stalled tree scans with up to this many times the rays before its minimum distance is halved.
             */
            static const unsigned int MAX_RAY_SCALE = 16;
            /** \brief Field of view of a tree's first scans, centred on the other tree's root [rad]. */
            static const double AIMED_FIELD_OF_VIEW = M_PI;
            /** \brief Lazily validated searches for an approximate solution (each deletes an invalid edge). */
            static const std::size_t APPROXIMATE_ATTEMPTS = 16;
            /** \brief Above this many goal vertices, the heuristic is the objective's costToGo() to the goal. */
            static const std::size_t MAX_HEURISTIC_GOALS = 8;
        }  // namespace magic
    }      // namespace planners
}  // namespace srm

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace
{
    using Point = bg::model::point<double, 2, bg::cs::cartesian>;
    using Entry = std::pair<Point, std::uint32_t>;
    using RTree = bgi::rtree<Entry, bgi::quadratic<16>>;
    constexpr std::uint32_t NONE = std::numeric_limits<std::uint32_t>::max();
}  // namespace

/** The planner's road map and its query and growth state. Vertices [0, baseVertices) and edges [0, baseEdges) are the
    given road map (a copy, setRoadMap(), or a mirror of a borrowed one, useRoadMap()); everything after them was added
    since the last clear(), and every change to the given part is logged, so that clear() undoes exactly what the
    queries did.

    The base is what buildBase() makes of the road map: its vertices by id, its live (not Invalid) edges with each
    vertex's edge list in ascending order of the neighbour's id, so that the searches do the same on a copy and on a
    mirror. A mirror follows the borrowed road map's change journal (synchronise()): new vertices are inserted in the
    base R-tree, new edges in the edge lists at their place; a removed (or Invalid) edge leaves the lists and its slot
    in edges stays, Invalid ("dead"), until a rebuild. */
struct srm::planners::SRM::Impl
{
    struct Vertex
    {
        ob::State *state{nullptr};
        Position position{0.0, 0.0};
        bool query{false};  // a start or goal vertex (commitToRoadMap() may leave it out)
    };
    struct Edge
    {
        std::uint32_t u{0}, v{0};
        ob::Cost cost{0.0};
        std::uint32_t costEpoch{0};  // cost is known when it equals Impl::costEpoch
        EdgeValidity validity{EdgeValidity::Unchecked};
    };
    struct HeapItem
    {
        ob::Cost f, g;
        std::uint32_t v;
    };

    SRM &planner;
    ob::SpaceInformationPtr si;

    // Parameters (one default each, in magic).
    double range{0.0};
    unsigned int raysPerScan{magic::RAYS_PER_SCAN};
    double minVertexDistance{0.0};
    unsigned int maxConnectionAttempts{magic::MAX_CONNECTION_ATTEMPTS};
    unsigned int queryConnections{magic::QUERY_CONNECTIONS};
    double bridgeRadius{0.0};
    double reconnectRadius{0.0};
    bool growGiven{false};
    bool useHeuristic{true};

    // Set up by setup().
    bool supported{false};
    bool se2{false};
    double effectiveRange{0.0};
    double effectiveMinDistance{0.0};
    double effectiveBridge{0.0};

    // The road map.
    std::vector<Vertex> vertices;
    std::vector<Edge> edges;
    std::vector<std::vector<std::uint32_t>> adjacency;  // edge ids; size >= vertices.size()
    std::size_t liveEdges{0};
    RTree baseTree, addedTree;

    // The given road map (a copy; or borrowed: the base mirrors *borrowed at revision synced) and the undo log.
    std::unique_ptr<RoadMap> given;
    RoadMap *borrowed{nullptr};
    RoadMapRevision synced;
    bool committed{false};  // the changes since the last clear() were written into *borrowed
    std::size_t deadBaseEdges{0};
    bool baseDirty{false};
    std::size_t baseVertices{0}, baseEdges{0};
    std::vector<std::uint32_t> baseDegree;
    std::vector<std::pair<std::uint32_t, EdgeValidity>> edgeLog;
    std::vector<std::uint32_t> edgeLogEpoch;
    std::vector<std::uint32_t> touchedVertices;
    std::vector<std::uint32_t> vertexTouchEpoch;
    std::uint32_t epoch{1};
    std::vector<ob::State *> statePool;

    // Costs: cached per edge for one objective.
    ob::OptimizationObjectivePtr defaultObjective;
    ob::OptimizationObjectivePtr objective;
    const ob::OptimizationObjective *costObjective{nullptr};
    std::uint32_t costEpoch{1};

    // The query.
    std::vector<std::uint32_t> starts, goals;
    std::vector<std::uint8_t> isGoal;
    // The goal of the query (weak: a replaced goal is expired even when a new one takes its address).
    std::weak_ptr<ob::Goal> queryGoal;
    bool haveQueryGoal{false};
    // Query vertices whose connection the termination condition cut short, and goal states it kept from joining.
    std::vector<std::uint32_t> incomplete;
    std::vector<ob::State *> pendingGoalStates;
    std::size_t goalStatesTaken{0};  // goal states taken from the input states (some may not have become vertices)

    // Growth: components (union-find over live edges), the scan queues of the start and goal trees.
    std::vector<std::uint32_t> ufParent;
    bool ufValid{false};
    std::vector<std::pair<double, std::uint32_t>> scanQueue[2];  // min-heaps by distance to the other tree's root
    std::vector<std::uint8_t> side;                              // 0 start tree, 1 goal tree, 2 neither
    double minDistanceScale[2]{1.0, 1.0};
    unsigned int rayScale[2]{1, 1};
    std::vector<std::uint32_t> sideVertices[2];
    ompl::RNG rng;

    // Search scratch, stamped so that no search clears O(|V|) memory.
    std::vector<ob::Cost> g, h;
    std::vector<std::uint32_t> parent, seen, hSeen, closed;
    std::uint32_t stamp{0};
    std::uint32_t heuristicVersion{1};  // h[v] is valid when hSeen[v] equals it (across the searches of a query)
    // The objective is exactly PathLengthOptimizationObjective: searches add and compare the costs inline (what its
    // combineCosts() and isCostBetterThan() do), without virtual calls.
    bool additive{false};
    std::vector<HeapItem> heap;
    mutable std::vector<Entry> nearScratch;
    mutable std::vector<std::pair<double, std::uint32_t>> nearSquared;
    std::vector<std::uint32_t> bfs[2];
    std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> reconnectPairs;
    std::vector<std::pair<double, std::uint32_t>> queryNear;

    // Scratch states.
    ob::State *scratchA{nullptr}, *scratchB{nullptr};

    explicit Impl(SRM &p) : planner(p), si(p.getSpaceInformation())
    {
        defaultObjective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    }

    ~Impl()
    {
        for (auto &v : vertices)
            si->freeState(v.state);
        for (auto *st : statePool)
            si->freeState(st);
        for (auto *st : pendingGoalStates)
            si->freeState(st);
        for (auto *st : {scratchA, scratchB})
            if (st != nullptr)
                si->freeState(st);
    }

    // ---- states ------------------------------------------------------------------------------------------------

    Position positionOf(const ob::State *state) const
    {
        if (se2)
        {
            const auto *s = state->as<ob::SE2StateSpace::StateType>();
            return Position(s->getX(), s->getY());
        }
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        return Position(s->values[0], s->values[1]);
    }

    void setPosition(ob::State *state, const Position &p) const
    {
        if (se2)
        {
            auto *s = state->as<ob::SE2StateSpace::StateType>();
            s->setXY(p.x(), p.y());
            s->setYaw(0.0);
            return;
        }
        auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        s->values[0] = p.x();
        s->values[1] = p.y();
        for (unsigned int i = 2; i < si->getStateDimension(); ++i)
            s->values[i] = 0.0;
    }

    ob::State *takeState()
    {
        if (statePool.empty())
            return si->allocState();
        ob::State *st = statePool.back();
        statePool.pop_back();
        return st;
    }

    // ---- graph -------------------------------------------------------------------------------------------------

    std::size_t vertexCount() const
    {
        return vertices.size();
    }

    /** A vertex at \a state's position; the state is copied (\a state null: a road-map state at \a p). */
    std::uint32_t addVertex(const Position &p, const ob::State *state)
    {
        const auto id = static_cast<std::uint32_t>(vertices.size());
        Vertex v;
        v.position = p;
        v.state = takeState();
        if (state != nullptr)
            si->copyState(v.state, state);
        else
            setPosition(v.state, p);
        vertices.push_back(v);
        if (adjacency.size() < vertices.size())
            adjacency.emplace_back();
        adjacency[id].clear();
        isGoal.resize(vertices.size(), 0);
        isGoal[id] = 0;
        side.resize(vertices.size(), 2);
        side[id] = 2;
        if (id >= baseVertices)
            addedTree.insert(Entry(Point(p.x(), p.y()), id));
        if (ufValid)
            ufParent.push_back(id);
        return id;
    }

    void touchVertex(std::uint32_t v)
    {
        if (v < baseVertices && vertexTouchEpoch[v] != epoch)
        {
            vertexTouchEpoch[v] = epoch;
            touchedVertices.push_back(v);
        }
    }

    std::uint32_t addEdge(std::uint32_t u, std::uint32_t v, EdgeValidity validity)
    {
        const auto id = static_cast<std::uint32_t>(edges.size());
        Edge e;
        e.u = u;
        e.v = v;
        e.validity = validity;
        edges.push_back(e);
        touchVertex(u);
        touchVertex(v);
        adjacency[u].push_back(id);
        adjacency[v].push_back(id);
        if (validity != EdgeValidity::Invalid)
        {
            ++liveEdges;
            if (ufValid)
                unite(u, v);
        }
        return id;
    }

    void setValidity(std::uint32_t id, EdgeValidity validity)
    {
        Edge &e = edges[id];
        if (e.validity == validity)
            return;
        if (id < baseEdges && edgeLogEpoch[id] != epoch)
        {
            edgeLogEpoch[id] = epoch;
            edgeLog.emplace_back(id, e.validity);
        }
        if (validity == EdgeValidity::Invalid)
        {
            --liveEdges;
            ufValid = false;
        }
        else if (e.validity == EdgeValidity::Invalid)
            ++liveEdges;
        e.validity = validity;
    }

    bool hasEdge(std::uint32_t u, std::uint32_t v) const
    {
        const auto &a = adjacency[u].size() <= adjacency[v].size() ? adjacency[u] : adjacency[v];
        for (const std::uint32_t id : a)
        {
            const Edge &e = edges[id];
            if ((e.u == u && e.v == v) || (e.u == v && e.v == u))
                return e.validity != EdgeValidity::Invalid;
        }
        return false;
    }

    std::uint32_t other(const Edge &e, std::uint32_t v) const
    {
        return e.u == v ? e.v : e.u;
    }

    const ob::Cost &edgeCost(std::uint32_t id)
    {
        Edge &e = edges[id];
        if (e.costEpoch != costEpoch)
        {
            e.cost = objective->motionCost(vertices[e.u].state, vertices[e.v].state);
            e.costEpoch = costEpoch;
        }
        return e.cost;
    }

    /** Up to \a k vertices nearest to \a p, nearest first, with their distances; among equally distant vertices
        the lower ids (whatever the shape of the R-trees, so that a mirror answers as a copy does). */
    void nearestK(const Position &p, std::size_t k, std::vector<std::pair<double, std::uint32_t>> &out) const;

    // ---- given road map and undo (SRMQuery.cpp) ------------------------------------------------------------------

    /** The given road map: the copy or the borrowed one (null in standalone mode). */
    const RoadMap *source() const
    {
        return borrowed != nullptr ? borrowed : given.get();
    }

    /** True when the queries run on a given road map (a borrowed one only while it has vertices, as a copy). */
    bool hasBase() const
    {
        return given != nullptr || (borrowed != nullptr && baseVertices > 0);
    }

    void releaseAll();

    /** Build the base part from the given road map (after setRoadMap() or useRoadMap(), once the space is known). */
    void buildBase();

    /** Undo everything since the last clear(): O(changes). */
    void undo();

    /** True when the base is behind the borrowed road map (or the planner's changes were committed to it). */
    bool behindBorrowed() const
    {
        return borrowed != nullptr && (committed || borrowed->revision() != synced);
    }

    /** Bring the base (the planner holds no changes of its own: after undo()) up to the borrowed road map by its
        changes since the last synchronisation, O(changes); a rebuild when the journal does not reach back (or the
        road map was replaced). Edge costs are computed again when needed, as after setRoadMap(). */
    void synchronise();

    /** The base edge u-v as the borrowed road map now has it (a vertex of it added, removed, or its validity). */
    void mirrorEdge(std::uint32_t u, std::uint32_t v);

    /** Write the changes since the last clear() into \a out (the given road map, or a copy of it), as getRoadMap()
        does: the added vertices (without the query ones unless \a queryVertices) with new ids in order, then the
        changed base edges (deleted or found valid), then the added live edges between written vertices. Returns
        the number of changes written. */
    std::size_t applyChanges(RoadMap &out, bool queryVertices) const;

    std::size_t changeCount() const
    {
        return (vertices.size() - baseVertices) + (edges.size() - baseEdges) + edgeLog.size();
    }

    // ---- components ----------------------------------------------------------------------------------------------

    std::uint32_t find(std::uint32_t v)
    {
        while (ufParent[v] != v)
        {
            ufParent[v] = ufParent[ufParent[v]];
            v = ufParent[v];
        }
        return v;
    }

    void unite(std::uint32_t a, std::uint32_t b)
    {
        a = find(a);
        b = find(b);
        if (a != b)
            ufParent[std::max(a, b)] = std::min(a, b);
    }

    /** The union-find over the live edges, rebuilt when an edge was deleted (SRMGrowth.cpp). */
    void ensureComponents();

    /** True when a start and a goal vertex are connected by live edges (SRMGrowth.cpp). */
    bool queryConnected();

    // ---- search (SRMSearch.cpp) ------------------------------------------------------------------------------------

    void prepareScratch();

    /** Search with \a obj; cached edge costs and heuristic values of another objective are forgotten. */
    void useObjective(const ob::OptimizationObjectivePtr &obj);

    /** True when the objective is exactly OMPL's path length objective (not a subclass, which could override how
        costs combine) and its costs behave as its base class defines them: addition, less is better, identity 0. */
    bool isPlainPathLength() const;

    /** Forget the cached heuristic values (the goal vertices, the objective or the vertices changed). */
    void invalidateHeuristic()
    {
        if (++heuristicVersion == 0)
        {
            std::fill(hSeen.begin(), hSeen.end(), 0);
            heuristicVersion = 1;
        }
    }

    ob::Cost heuristic(std::uint32_t v);

    template <bool Additive>
    bool better(const ob::Cost &a, const ob::Cost &b) const
    {
        if constexpr (Additive)
            return a.value() < b.value();
        else
            return objective->isCostBetterThan(a, b);
    }

    template <bool Additive>
    ob::Cost combine(const ob::Cost &a, const ob::Cost &b) const
    {
        if constexpr (Additive)
            return ob::Cost(a.value() + b.value());
        else
            return objective->combineCosts(a, b);
    }

    template <bool Additive = false>
    void push(const ob::Cost &f, const ob::Cost &gc, std::uint32_t v)
    {
        heap.push_back(HeapItem{f, gc, v});
        std::push_heap(heap.begin(), heap.end(),
                       [this](const HeapItem &a, const HeapItem &b) { return better<Additive>(b.f, a.f); });
    }

    template <bool Additive = false>
    HeapItem pop()
    {
        std::pop_heap(heap.begin(), heap.end(),
                      [this](const HeapItem &a, const HeapItem &b) { return better<Additive>(b.f, a.f); });
        HeapItem top = heap.back();
        heap.pop_back();
        return top;
    }

    enum class SearchResult
    {
        Found,
        Unreachable,
        Stopped
    };

    /** A* (Dijkstra without heuristic) from all start vertices to the nearest goal vertex on the live edges, assuming
        unchecked edges free. Re-opens vertices whose cost improves, so an admissible heuristic that is not consistent
        still gives a best path. */
    SearchResult search(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path, ob::Cost &cost);

    template <bool Additive>
    SearchResult searchWith(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path,
                            ob::Cost &cost);

    /** Edge id of each step of \a path: the edge the search relaxed (the cheapest live one between the two). */
    std::uint32_t pathEdge(std::uint32_t u, std::uint32_t v);

    /** Check the path's edges that are not known valid; returns false when one was invalid (and deleted). */
    bool validatePath(const std::vector<std::uint32_t> &path, const ob::PlannerTerminationCondition &ptc,
                      bool &stopped);

    /** Breadth-first searches from a and from b over live edges, inside the balls of radius \a r around a and b:
        true when they meet. Otherwise, seen marks the vertices reached from a and closed those reached from b (until
        the next search). */
    bool locallyConnected(std::uint32_t a, std::uint32_t b, double r);

    /** After the deletion of a-b: when no path of live edges joins a and b inside the balls of radius
        reconnectRadius around them, join the part reached from a to the part reached from b by the shortest free
        motion between them (at most RECONNECT_ATTEMPTS checks, shortest first). Whether the deletion split the road
        map or only made a detour, the cost stays local: O(vertices in the two balls). */
    void reconnect(std::uint32_t a, std::uint32_t b, const ob::PlannerTerminationCondition &ptc);

    // ---- query vertices (SRMQuery.cpp) ------------------------------------------------------------------------

    /** Connect vertex \a w (a start or goal) by checked motions to up to queryConnections of its nearest vertices (of
        the 2 queryConnections nearest) that it has no edge to; returns false when \a ptc cut this short. */
    bool connectQueryVertex(std::uint32_t w, const ob::PlannerTerminationCondition &ptc);

    /** Add \a state as a vertex joined to its nearest vertices (of the 2 queryConnections nearest): to the nearest one
        with a checked free motion, and to the next queryConnections - 1 by unchecked edges that the searches validate
        lazily, as the road map's own edges (most are never on a path: checking them all would double a query's
        motion checks). With \a mustConnect, nothing is added (NONE) when no motion is valid. \a complete is false
        when the termination condition cut the connection short. */
    std::uint32_t addQueryVertex(const ob::State *state, const ob::PlannerTerminationCondition &ptc, bool mustConnect,
                                 bool &complete);

    /** The straight motion from each start to the new goal vertex \a t, when it is free, as a checked edge: a query
        whose ends see each other is answered by one motion check and a two-vertex search (only while there are at
        most MAX_HEURISTIC_GOALS starts). */
    void connectDirectly(std::uint32_t t, const ob::PlannerTerminationCondition &ptc);

    void resetQueryRecord();

    // ---- growth (SRMGrowth.cpp) --------------------------------------------------------------------------------

    /** Forget both trees (their vertices stay in the road map): O(tree vertices). */
    void resetGrowth();

    void addToSide(std::uint32_t v, int s);

    /** Queue \a v for a virtual scan of tree \a s: greedy best-first growth, the vertex nearest the other tree's
        root first. */
    void pushScan(std::uint32_t v, int s);

    /** One virtual scan of Alg. 1 from a vertex of the tree \a s (start 0, goal 1). */
    void growOnce(int s, const ob::PlannerTerminationCondition &ptc);

    /** Beyond Alg. 1: a new vertex tries motions to the nearest vertices of up to MAX_BRIDGES other components
        within the bridge radius (this is how the start and goal trees meet). */
    void bridge(std::uint32_t w, const ob::PlannerTerminationCondition &ptc);

    // ---- approximate solution (SRMSearch.cpp) ----------------------------------------------------------------------

    /** The vertex connected to a start that is nearest the goal, and the path to it (Dijkstra on the live edges,
        lazily validated). */
    bool approximate(std::vector<std::uint32_t> &path, double &bestDistance);
};

#endif  // SRM_PLANNERS_SRM_GRAPH_H
