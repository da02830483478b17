/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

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
    given road map; everything after them was added since the last clear(), and every change to the given part is
    logged, so that clear() undoes exactly what the queries did. */
struct srm::planners::SRM::Impl
{
    struct Vertex
    {
        ob::State *state{nullptr};
        Position position{0.0, 0.0};
    };
    struct Edge
    {
        std::uint32_t u{0}, v{0};
        ob::Cost cost{0.0};
        bool costKnown{false};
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

    // The given road map and the undo log.
    std::unique_ptr<RoadMap> given;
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
        if (!e.costKnown)
        {
            e.cost = objective->motionCost(vertices[e.u].state, vertices[e.v].state);
            e.costKnown = true;
        }
        return e.cost;
    }

    /** Up to \a k vertices nearest to \a p, nearest first, with their distances. */
    void nearestK(const Position &p, std::size_t k, std::vector<std::pair<double, std::uint32_t>> &out) const
    {
        out.clear();
        if (k == 0)
            return;
        const Point q(p.x(), p.y());
        for (const RTree *tree : {&baseTree, &addedTree})
        {
            if (tree->empty())
                continue;
            nearScratch.clear();
            tree->query(bgi::nearest(q, static_cast<unsigned>(k)), std::back_inserter(nearScratch));
            for (const Entry &e : nearScratch)
                out.emplace_back((vertices[e.second].position - p).norm(), e.second);
        }
        std::sort(out.begin(), out.end());
        if (out.size() > k)
            out.resize(k);
    }

    // ---- given road map and undo -----------------------------------------------------------------------------

    void releaseAll()
    {
        invalidateHeuristic();
        for (auto &v : vertices)
            statePool.push_back(v.state);
        vertices.clear();
        edges.clear();
        for (auto &a : adjacency)
            a.clear();
        baseTree.clear();
        addedTree.clear();
        liveEdges = 0;
        baseVertices = baseEdges = 0;
        baseDegree.clear();
        edgeLog.clear();
        touchedVertices.clear();
        edgeLogEpoch.clear();
        vertexTouchEpoch.clear();
        isGoal.clear();
        side.clear();
        ufValid = false;
    }

    /** Build the base part from the given road map (after setRoadMap(), once the space is known). */
    void buildBase()
    {
        releaseAll();
        baseDirty = false;
        if (!given)
            return;
        const std::size_t n = given->vertexCount();
        std::vector<Entry> entries;
        entries.reserve(n);
        vertices.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            const Position p = given->vertex(i).position;
            addVertex(p, nullptr);
            entries.emplace_back(Point(p.x(), p.y()), static_cast<std::uint32_t>(i));
        }
        addedTree.clear();
        baseTree = RTree(entries.begin(), entries.end());  // packed bulk load
        for (const auto &[u, v] : given->edges())
        {
            const RoadMapEdge *e = given->edge(u, v);
            if (e->validity == EdgeValidity::Invalid)
                continue;
            addEdge(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v), e->validity);
        }
        baseVertices = vertices.size();
        baseEdges = edges.size();
        baseDegree.resize(baseVertices);
        for (std::size_t v = 0; v < baseVertices; ++v)
            baseDegree[v] = static_cast<std::uint32_t>(adjacency[v].size());
        edgeLogEpoch.assign(baseEdges, 0);
        vertexTouchEpoch.assign(baseVertices, 0);
        touchedVertices.clear();
        edgeLog.clear();
        costObjective = nullptr;
    }


    /** Undo everything since the last clear(): O(changes). */
    void undo()
    {
        invalidateHeuristic();
        for (std::size_t v = baseVertices; v < vertices.size(); ++v)
        {
            statePool.push_back(vertices[v].state);
            adjacency[v].clear();
        }
        vertices.resize(baseVertices);
        for (std::size_t id = baseEdges; id < edges.size(); ++id)
            if (edges[id].validity != EdgeValidity::Invalid)
                --liveEdges;
        edges.resize(baseEdges);
        for (const auto &[id, old] : edgeLog)
        {
            const EdgeValidity now = edges[id].validity;
            if (now == EdgeValidity::Invalid && old != EdgeValidity::Invalid)
                ++liveEdges;
            edges[id].validity = old;
        }
        edgeLog.clear();
        for (const std::uint32_t v : touchedVertices)
            adjacency[v].resize(baseDegree[v]);
        touchedVertices.clear();
        addedTree.clear();
        // Goal and tree vertices are all added ones: the given road map's entries are clean already.
        isGoal.resize(vertices.size());
        side.resize(vertices.size());
        ++epoch;
        if (epoch == 0)  // wrapped: reset the stamps
        {
            std::fill(edgeLogEpoch.begin(), edgeLogEpoch.end(), 0);
            std::fill(vertexTouchEpoch.begin(), vertexTouchEpoch.end(), 0);
            epoch = 1;
        }
        ufValid = false;
    }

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

    void ensureComponents()
    {
        if (ufValid)
            return;
        ufParent.resize(vertices.size());
        for (std::uint32_t v = 0; v < vertices.size(); ++v)
            ufParent[v] = v;
        ufValid = true;
        for (const Edge &e : edges)
            if (e.validity != EdgeValidity::Invalid)
                unite(e.u, e.v);
    }

    bool queryConnected()
    {
        ensureComponents();
        for (const std::uint32_t s : starts)
            for (const std::uint32_t t : goals)
                if (find(s) == find(t))
                    return true;
        return false;
    }

    // ---- search --------------------------------------------------------------------------------------------------

    void prepareScratch()
    {
        const std::size_t n = vertices.size();
        if (g.size() < n)
        {
            g.resize(n);
            h.resize(n);
            parent.resize(n);
            seen.resize(n, 0);
            hSeen.resize(n, 0);
            closed.resize(n, 0);
        }
        if (++stamp == 0)
        {
            std::fill(seen.begin(), seen.end(), 0);
            std::fill(closed.begin(), closed.end(), 0);
            stamp = 1;
        }
        heap.clear();
    }

    /** Search with \a obj; cached edge costs and heuristic values of another objective are forgotten. */
    void useObjective(const ob::OptimizationObjectivePtr &obj)
    {
        objective = obj;
        if (objective.get() == costObjective)
            return;
        for (auto &e : edges)
            e.costKnown = false;
        costObjective = objective.get();
        additive = isPlainPathLength();
        invalidateHeuristic();
    }

    /** True when the objective is exactly OMPL's path length objective (not a subclass, which could override how
        costs combine) and its costs behave as its base class defines them: addition, less is better, identity 0. */
    bool isPlainPathLength() const
    {
        const ob::OptimizationObjective &o = *objective;
        if (typeid(o) != typeid(ob::PathLengthOptimizationObjective))
            return false;
        return o.combineCosts(ob::Cost(1.5), ob::Cost(2.25)).value() == 3.75 &&
               o.isCostBetterThan(ob::Cost(1.0), ob::Cost(2.0)) && !o.isCostBetterThan(ob::Cost(2.0), ob::Cost(1.0)) &&
               !o.isCostBetterThan(ob::Cost(1.0), ob::Cost(1.0)) && o.identityCost().value() == 0.0;
    }

    /** Forget the cached heuristic values (the goal vertices, the objective or the vertices changed). */
    void invalidateHeuristic()
    {
        if (++heuristicVersion == 0)
        {
            std::fill(hSeen.begin(), hSeen.end(), 0);
            heuristicVersion = 1;
        }
    }

    ob::Cost heuristic(std::uint32_t v)
    {
        if (!useHeuristic)
            return objective->identityCost();
        if (hSeen[v] == heuristicVersion)
            return h[v];
        hSeen[v] = heuristicVersion;
        ob::Cost best = objective->infiniteCost();
        if (additive && !se2 && goals.size() <= magic::MAX_HEURISTIC_GOALS)
        {
            // Path length on a real vector space: motionCostHeuristic() is the distance, computed here from the
            // positions without the virtual calls (a lower bound of it when the space has more than two dimensions).
            double d = std::numeric_limits<double>::infinity();
            for (const std::uint32_t t : goals)
                d = std::min(d, (vertices[v].position - vertices[t].position).norm());
            h[v] = ob::Cost(d);
            return h[v];
        }
        if (goals.size() > magic::MAX_HEURISTIC_GOALS)
            best = objective->costToGo(vertices[v].state, planner.pdef_->getGoal().get());
        else
            for (const std::uint32_t t : goals)
                best =
                    objective->betterCost(best, objective->motionCostHeuristic(vertices[v].state, vertices[t].state));
        h[v] = best;
        return best;
    }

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
    SearchResult search(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path, ob::Cost &cost)
    {
        return additive ? searchWith<true>(ptc, path, cost) : searchWith<false>(ptc, path, cost);
    }

    template <bool Additive>
    SearchResult searchWith(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path,
                            ob::Cost &cost)
    {
        prepareScratch();
        ++planner.searches_;
        for (const std::uint32_t s : starts)
        {
            g[s] = objective->identityCost();
            parent[s] = NONE;
            seen[s] = stamp;
            push<Additive>(combine<Additive>(g[s], heuristic(s)), g[s], s);
        }
        unsigned int polls = 0;
        while (!heap.empty())
        {
            if (++polls == magic::POLL_EXPANSIONS)
            {
                polls = 0;
                if (ptc())
                    return SearchResult::Stopped;
            }
            const HeapItem top = pop<Additive>();
            const std::uint32_t v = top.v;
            if (better<Additive>(g[v], top.g))
                continue;  // a stale entry
            if (isGoal[v] != 0)
            {
                path.clear();
                for (std::uint32_t w = v; w != NONE; w = parent[w])
                    path.push_back(w);
                std::reverse(path.begin(), path.end());
                cost = g[v];
                return SearchResult::Found;
            }
            closed[v] = stamp;
            for (const std::uint32_t id : adjacency[v])
            {
                const Edge &e = edges[id];
                if (e.validity == EdgeValidity::Invalid)
                    continue;
                const std::uint32_t w = other(e, v);
                const ob::Cost ng = combine<Additive>(g[v], edgeCost(id));
                if (seen[w] != stamp || better<Additive>(ng, g[w]))
                {
                    seen[w] = stamp;
                    g[w] = ng;
                    parent[w] = v;
                    push<Additive>(combine<Additive>(ng, heuristic(w)), ng, w);
                }
            }
        }
        return SearchResult::Unreachable;
    }

    /** Edge id of each step of \a path: the edge the search relaxed (the cheapest live one between the two). */
    std::uint32_t pathEdge(std::uint32_t u, std::uint32_t v)
    {
        std::uint32_t bestId = NONE;
        for (const std::uint32_t id : adjacency[u])
        {
            const Edge &e = edges[id];
            if (e.validity == EdgeValidity::Invalid || other(e, u) != v)
                continue;
            if (bestId == NONE || objective->isCostBetterThan(edgeCost(id), edgeCost(bestId)))
                bestId = id;
        }
        return bestId;
    }

    /** Check the path's edges that are not known valid; returns false when one was invalid (and deleted). */
    bool validatePath(const std::vector<std::uint32_t> &path, const ob::PlannerTerminationCondition &ptc, bool &stopped)
    {
        stopped = false;
        bool ok = true;
        for (std::size_t i = 1; i < path.size(); ++i)
        {
            const std::uint32_t id = pathEdge(path[i - 1], path[i]);
            if (id == NONE)
            {
                ok = false;
                continue;
            }
            if (edges[id].validity == EdgeValidity::Valid)
                continue;
            if (ptc())
            {
                stopped = true;
                return false;
            }
            const Edge &e = edges[id];
            if (si->checkMotion(vertices[e.u].state, vertices[e.v].state))
                setValidity(id, EdgeValidity::Valid);
            else
            {
                const std::uint32_t a = e.u, b = e.v;
                setValidity(id, EdgeValidity::Invalid);
                ++planner.repairs_;
                ok = false;
                if (reconnectRadius > 0.0)
                    reconnect(a, b, ptc);
            }
        }
        return ok;
    }

    /** Breadth-first searches from a and from b over live edges, inside the balls of radius \a r around a and b:
        true when they meet. Otherwise, seen marks the vertices reached from a and closed those reached from b (until
        the next search). */
    bool locallyConnected(std::uint32_t a, std::uint32_t b, double r)
    {
        prepareScratch();
        const Position pa = vertices[a].position, pb = vertices[b].position;
        const double r2 = r * r;
        auto inside = [&](std::uint32_t x)
        {
            const Position &p = vertices[x].position;
            return (p - pa).squaredNorm() <= r2 || (p - pb).squaredNorm() <= r2;
        };
        bfs[0].assign(1, a);
        bfs[1].assign(1, b);
        seen[a] = stamp;
        closed[b] = stamp;
        std::size_t next[2] = {0, 0};
        while (next[0] < bfs[0].size() || next[1] < bfs[1].size())
            for (int sideIndex = 0; sideIndex < 2; ++sideIndex)
            {
                auto &q = bfs[sideIndex];
                if (next[sideIndex] >= q.size())
                    continue;
                auto &mine = sideIndex == 0 ? seen : closed;
                const auto &theirs = sideIndex == 0 ? closed : seen;
                const std::uint32_t x = q[next[sideIndex]++];
                for (const std::uint32_t id : adjacency[x])
                {
                    const Edge &e = edges[id];
                    if (e.validity == EdgeValidity::Invalid)
                        continue;
                    const std::uint32_t w = other(e, x);
                    if (theirs[w] == stamp)
                        return true;
                    if (mine[w] != stamp && inside(w))
                    {
                        mine[w] = stamp;
                        q.push_back(w);
                    }
                }
            }
        return false;
    }

    /** After the deletion of a-b: when no path of live edges joins a and b inside the balls of radius
        reconnectRadius around them, join the part reached from a to the part reached from b by the shortest free
        motion between them (at most RECONNECT_ATTEMPTS checks, shortest first). Whether the deletion split the road
        map or only made a detour, the cost stays local: O(vertices in the two balls). */
    void reconnect(std::uint32_t a, std::uint32_t b, const ob::PlannerTerminationCondition &ptc)
    {
        if (locallyConnected(a, b, reconnectRadius))
            return;
        // bfs[0]: reached from a, bfs[1]: reached from b (each vertex on one side only).
        const auto &fromA = bfs[0];
        const auto &fromB = bfs[1];
        auto &pairs = reconnectPairs;
        pairs.clear();
        for (const std::uint32_t x : fromA)
            for (const std::uint32_t y : fromB)
                if (!(x == a && y == b))
                    pairs.emplace_back((vertices[x].position - vertices[y].position).squaredNorm(), x, y);
        // Shortest first, by a linear scan per attempt: the first pair is usually free, so sorting would cost more.
        for (std::size_t i = 0; i < magic::RECONNECT_ATTEMPTS && !pairs.empty(); ++i)
        {
            const auto best = std::min_element(pairs.begin(), pairs.end(), [](const auto &p, const auto &q)
                                               { return std::get<0>(p) < std::get<0>(q); });
            const auto [d, x, y] = *best;
            *best = pairs.back();
            pairs.pop_back();
            if (ptc())
                break;
            if (si->checkMotion(vertices[x].state, vertices[y].state))
            {
                addEdge(x, y, EdgeValidity::Valid);
                return;
            }
        }
    }

    // ---- query vertices ----------------------------------------------------------------------------------------

    /** Connect vertex \a w (a start or goal) by checked motions to up to queryConnections of its nearest vertices (of
        the 2 queryConnections nearest) that it has no edge to; returns false when \a ptc cut this short. */
    bool connectQueryVertex(std::uint32_t w, const ob::PlannerTerminationCondition &ptc)
    {
        std::vector<std::pair<double, std::uint32_t>> near;
        nearestK(vertices[w].position, 2 * static_cast<std::size_t>(queryConnections) + 1, near);
        unsigned int made = 0;
        for (const auto &[d, u] : near)
        {
            if (made >= queryConnections)
                break;
            if (u == w || hasEdge(u, w))
                continue;
            if (ptc())
                return false;
            if (si->checkMotion(vertices[w].state, vertices[u].state))
            {
                addEdge(u, w, EdgeValidity::Valid);
                ++made;
            }
        }
        return true;
    }

    /** Add \a state as a vertex joined to its nearest vertices (of the 2 queryConnections nearest): to the nearest one
        with a checked free motion, and to the next queryConnections - 1 by unchecked edges that the searches validate
        lazily, as the road map's own edges (most are never on a path: checking them all would double a query's
        motion checks). With \a mustConnect, nothing is added (NONE) when no motion is valid. \a complete is false
        when the termination condition cut the connection short. */
    std::uint32_t addQueryVertex(const ob::State *state, const ob::PlannerTerminationCondition &ptc, bool mustConnect,
                                 bool &complete)
    {
        const Position p = positionOf(state);
        auto &near = queryNear;
        // The queryConnections nearest first (the nearest is usually free); more only when they do not suffice.
        const std::size_t k = queryConnections;
        nearestK(p, k, near);
        std::uint32_t checked = NONE;
        std::size_t checkedAt = 0;
        complete = true;
        for (std::size_t i = 0; i < 2 * k; ++i)
        {
            if (i == near.size())
            {
                if (near.size() < k)
                    break;  // the road map has no more vertices
                nearestK(p, 2 * k, near);  // none of the k nearest is free: look further
                if (i == near.size())
                    break;
            }
            if (ptc())
            {
                complete = false;
                break;
            }
            if (si->checkMotion(state, vertices[near[i].second].state))
            {
                checked = near[i].second;
                checkedAt = i;
                break;
            }
        }
        if (checked == NONE && mustConnect)
            return NONE;
        if (checked != NONE && checkedAt + k > near.size() && near.size() >= k)
            nearestK(p, std::min(2 * k, checkedAt + k), near);  // room for the lazy ones after the checked one
        const std::uint32_t w = addVertex(p, state);
        if (checked != NONE)
        {
            addEdge(checked, w, EdgeValidity::Valid);
            for (std::size_t i = checkedAt + 1; i < near.size() && i < checkedAt + k; ++i)
                addEdge(near[i].second, w, EdgeValidity::Unchecked);
        }
        return w;
    }

    /** The straight motion from each start to the new goal vertex \a t, when it is free, as a checked edge: a query
        whose ends see each other is answered by one motion check and a two-vertex search (only while there are at
        most MAX_HEURISTIC_GOALS starts). */
    void connectDirectly(std::uint32_t t, const ob::PlannerTerminationCondition &ptc)
    {
        if (starts.size() > magic::MAX_HEURISTIC_GOALS)
            return;
        for (const std::uint32_t s : starts)
        {
            if (s == t || hasEdge(s, t) || ptc())
                continue;
            if (si->checkMotion(vertices[s].state, vertices[t].state))
                addEdge(s, t, EdgeValidity::Valid);
        }
    }

    void resetQueryRecord()
    {
        queryGoal.reset();
        haveQueryGoal = false;
        goalStatesTaken = 0;
        incomplete.clear();
        for (auto *st : pendingGoalStates)
            si->freeState(st);
        pendingGoalStates.clear();
    }

    // ---- growth ------------------------------------------------------------------------------------------------

    /** Forget both trees (their vertices stay in the road map): O(tree vertices). */
    void resetGrowth()
    {
        for (int s = 0; s < 2; ++s)
        {
            for (const std::uint32_t v : sideVertices[s])
                if (v < side.size())
                    side[v] = 2;
            sideVertices[s].clear();
            scanQueue[s].clear();
            minDistanceScale[s] = 1.0;
            rayScale[s] = 1;
        }
    }

    void addToSide(std::uint32_t v, int s)
    {
        side[v] = static_cast<std::uint8_t>(s);
        sideVertices[s].push_back(v);
        pushScan(v, s);
    }

    /** Queue \a v for a virtual scan of tree \a s: greedy best-first growth, the vertex nearest the other tree's
        root first. */
    void pushScan(std::uint32_t v, int s)
    {
        const auto &target = s == 0 ? goals : starts;
        const double key = target.empty() ? 0.0 : (vertices[v].position - vertices[target.front()].position).norm();
        scanQueue[s].emplace_back(key, v);
        std::push_heap(scanQueue[s].begin(), scanQueue[s].end(), std::greater<>());
    }

    /** One virtual scan of Alg. 1 from a vertex of the tree \a s (start 0, goal 1). */
    void growOnce(int s, const ob::PlannerTerminationCondition &ptc)
    {
        if (sideVertices[s].empty())
            return;
        if (scanQueue[s].empty())
        {
            // Every vertex of the tree was scanned and the tree still does not reach the other: a narrow passage that
            // the rays miss, or whose candidates all fall near existing vertices. Scan the tree again with twice the
            // rays (finer angles find narrow openings), up to MAX_RAY_SCALE times the rays; beyond that, halve Alg.
            // 1's minimum distance. It tends to 0, so the growth cannot stall for good.
            if (rayScale[s] < magic::MAX_RAY_SCALE)
                rayScale[s] *= 2;
            else
                minDistanceScale[s] *= 0.5;
            for (const std::uint32_t v : sideVertices[s])
                pushScan(v, s);
        }
        std::pop_heap(scanQueue[s].begin(), scanQueue[s].end(), std::greater<>());
        const std::uint32_t from = scanQueue[s].back().second;
        scanQueue[s].pop_back();
        ++planner.virtualScans_;
        const Position origin = vertices[from].position;
        ob::State *originState = vertices[from].state;
        // Scans aimed at the other tree: the first scan of each vertex covers the half plane towards the other
        // tree's root (a forward-looking sensor); once the tree stalled, scans cover the full circle.
        const auto &target = s == 0 ? goals : starts;
        double heading = 0.0, width = 2.0 * M_PI;
        if (!target.empty() && minDistanceScale[s] >= 1.0 && rayScale[s] == 1)
        {
            const Position d = vertices[target.front()].position - origin;
            heading = std::atan2(d.y(), d.x());
            width = magic::AIMED_FIELD_OF_VIEW;
        }
        const unsigned int rays = raysPerScan * rayScale[s];
        const double step = width / rays;
        const double offset = heading - 0.5 * width + rng.uniform01() * step;
        std::vector<std::pair<double, std::uint32_t>> near;
        for (unsigned int r = 0; r < rays; ++r)
        {
            if (ptc())
                return;
            originState = vertices[from].state;  // vertices may have been reallocated
            const double angle = offset + step * r;
            setPosition(scratchA, origin + effectiveRange * Position(std::cos(angle), std::sin(angle)));
            si->enforceBounds(scratchA);
            const Position end = positionOf(scratchA);
            // Alg. 1's candidate: uniform on the ray's free part [0, f] (f: where the problem's motion validator first
            // finds the ray blocked). Drawn without computing f when possible: a point uniform on the whole ray whose
            // motion from the vertex is free is uniform on [0, f]; otherwise f is computed and the point drawn on it.
            // Same distribution, about half the checks on open rays.
            Position candidate = origin + rng.uniform01() * (end - origin);
            setPosition(scratchB, candidate);
            if (!si->checkMotion(originState, scratchB))
            {
                std::pair<ob::State *, double> lastValid(nullptr, 0.0);
                double fraction = 1.0;
                if (!si->checkMotion(originState, scratchA, lastValid))
                    fraction = std::max(0.0, lastValid.second);
                candidate = origin + rng.uniform01() * fraction * (end - origin);
                setPosition(scratchB, candidate);
                if (!si->isValid(scratchB))
                    continue;
            }
            // Alg. 1: connect to the nearest vertex with a free motion; the scan's origin is known to be reachable.
            std::uint32_t to = NONE;
            double distance = 0.0;
            for (const std::size_t k : {std::size_t{1}, static_cast<std::size_t>(maxConnectionAttempts)})
            {
                nearestK(candidate, k, near);
                for (std::size_t i = k == 1 ? 0 : 1; i < near.size() && to == NONE; ++i)
                {
                    const std::uint32_t u = near[i].second;
                    if (u == from || si->checkMotion(scratchB, vertices[u].state))
                    {
                        to = u;
                        distance = near[i].first;
                    }
                }
                if (to != NONE || k >= maxConnectionAttempts)
                    break;
            }
            if (to == NONE)
            {
                to = from;
                distance = (candidate - origin).norm();
            }
            ensureComponents();
            if (to != from && find(to) != find(from))
            {
                // The candidate sees a vertex of another tree (typically through the narrow passage between them):
                // not too close to keep, but a bridge. It joins both trees, whatever Alg. 1's minimum distance says
                // (the origin reaches it along the ray, and it reaches that vertex by a checked motion).
                const std::uint32_t w = addVertex(candidate, nullptr);
                addEdge(from, w, EdgeValidity::Valid);
                addEdge(to, w, EdgeValidity::Valid);
                addToSide(w, s);
                if (queryConnected())
                    return;
                continue;
            }
            if (distance < minDistanceScale[s] * effectiveMinDistance)
                continue;
            const std::uint32_t w = addVertex(candidate, nullptr);
            addEdge(to, w, EdgeValidity::Valid);
            const int ws = side[to] < 2 ? side[to] : s;
            addToSide(w, ws);
            bridge(w, ptc);
            if (queryConnected())
                return;
        }
    }

    /** Beyond Alg. 1: a new vertex tries motions to the nearest vertices of up to MAX_BRIDGES other components
        within the bridge radius (this is how the start and goal trees meet). */
    void bridge(std::uint32_t w, const ob::PlannerTerminationCondition &ptc)
    {
        ensureComponents();
        const Position p = vertices[w].position;
        const Point q(p.x(), p.y());
        std::vector<std::uint32_t> tried;
        unsigned int made = 0;
        for (const RTree *tree : {&addedTree, &baseTree})
        {
            auto pred = [this, w, &tried](const Entry &e)
            {
                const std::uint32_t c = find(e.second);
                if (c == find(w))
                    return false;
                return std::find(tried.begin(), tried.end(), c) == tried.end();
            };
            for (unsigned int k = 0; k < magic::MAX_BRIDGES && made < magic::MAX_BRIDGES; ++k)
            {
                auto it = tree->qbegin(bgi::nearest(q, 1) && bgi::satisfies(pred));
                if (it == tree->qend())
                    break;
                const std::uint32_t u = it->second;
                if ((vertices[u].position - p).norm() > effectiveBridge || ptc())
                    break;
                tried.push_back(find(u));
                if (si->checkMotion(vertices[w].state, vertices[u].state))
                {
                    addEdge(u, w, EdgeValidity::Valid);
                    ++made;
                }
            }
        }
    }

    // ---- approximate solution ------------------------------------------------------------------------------------

    /** The vertex connected to a start that is nearest the goal, and the path to it (Dijkstra on the live edges,
        lazily validated). */
    bool approximate(std::vector<std::uint32_t> &path, double &bestDistance)
    {
        const ob::Goal *goal = planner.pdef_->getGoal().get();
        const ob::PlannerTerminationCondition never = ob::plannerNonTerminatingCondition();
        // Every attempt deletes at least one invalid edge; the number of attempts is bounded, since this runs after
        // the termination condition ended the search.
        for (std::size_t attempt = 0; attempt < magic::APPROXIMATE_ATTEMPTS; ++attempt)
        {
            prepareScratch();
            std::uint32_t best = NONE;
            bestDistance = std::numeric_limits<double>::infinity();
            for (const std::uint32_t s : starts)
            {
                g[s] = objective->identityCost();
                parent[s] = NONE;
                seen[s] = stamp;
                push(g[s], g[s], s);
            }
            while (!heap.empty())
            {
                const HeapItem top = pop();
                const std::uint32_t v = top.v;
                if (closed[v] == stamp || objective->isCostBetterThan(g[v], top.g))
                    continue;
                closed[v] = stamp;
                double d = std::numeric_limits<double>::infinity();
                goal->isSatisfied(vertices[v].state, &d);
                if (d < bestDistance)
                {
                    bestDistance = d;
                    best = v;
                }
                for (const std::uint32_t id : adjacency[v])
                {
                    const Edge &e = edges[id];
                    if (e.validity == EdgeValidity::Invalid)
                        continue;
                    const std::uint32_t w = other(e, v);
                    const ob::Cost ng = objective->combineCosts(g[v], edgeCost(id));
                    if (seen[w] != stamp || objective->isCostBetterThan(ng, g[w]))
                    {
                        seen[w] = stamp;
                        g[w] = ng;
                        parent[w] = v;
                        push(ng, ng, w);
                    }
                }
            }
            if (best == NONE)
                return false;
            path.clear();
            for (std::uint32_t w = best; w != NONE; w = parent[w])
                path.push_back(w);
            std::reverse(path.begin(), path.end());
            bool stopped = false;
            if (validatePath(path, never, stopped))
                return path.size() > 1;
        }
        return false;
    }
};

// ---- the planner ---------------------------------------------------------------------------------------------------

srm::planners::SRM::SRM(const ob::SpaceInformationPtr &si)
  : ob::Planner(si, "SRM"), impl_(std::make_unique<Impl>(*this))
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = true;
    specs_.optimizingPaths = false;
    specs_.multithreaded = false;
    specs_.directed = false;
    specs_.provingSolutionNonExistence = false;
    specs_.canReportIntermediateSolutions = false;

    Planner::declareParam<double>("range", this, &SRM::setRange, &SRM::getRange, "0.:0.5:100.");
    Planner::declareParam<unsigned int>("rays_per_scan", this, &SRM::setRaysPerScan, &SRM::getRaysPerScan, "4:4:720");
    Planner::declareParam<double>("min_vertex_distance", this, &SRM::setMinVertexDistance, &SRM::getMinVertexDistance,
                                  "0.:0.05:5.");
    Planner::declareParam<unsigned int>("max_connection_attempts", this, &SRM::setMaxConnectionAttempts,
                                        &SRM::getMaxConnectionAttempts, "1:1:100");
    Planner::declareParam<unsigned int>("query_connections", this, &SRM::setQueryConnections, &SRM::getQueryConnections,
                                        "1:1:50");
    Planner::declareParam<double>("bridge_radius", this, &SRM::setBridgeRadius, &SRM::getBridgeRadius, "0.:0.5:20.");
    Planner::declareParam<double>("reconnect_radius", this, &SRM::setReconnectRadius, &SRM::getReconnectRadius,
                                  "0.:0.5:20.");
    Planner::declareParam<bool>("grow_given_roadmap", this, &SRM::setGrowGivenRoadMap, &SRM::getGrowGivenRoadMap,
                                "0,1");
    Planner::declareParam<bool>("heuristic", this, &SRM::setHeuristic, &SRM::getHeuristic, "0,1");

    addPlannerProgressProperty("vertices INTEGER", [this] { return std::to_string(vertexCount_.load()); });
    addPlannerProgressProperty("edges INTEGER", [this] { return std::to_string(edgeCount_.load()); });
    addPlannerProgressProperty("lazy repairs INTEGER", [this] { return std::to_string(repairs_.load()); });
    addPlannerProgressProperty("virtual scans INTEGER", [this] { return std::to_string(virtualScans_.load()); });
    addPlannerProgressProperty("searches INTEGER", [this] { return std::to_string(searches_.load()); });
}

srm::planners::SRM::~SRM() = default;

void srm::planners::SRM::setRoadMap(const RoadMap &roadMap)
{
    impl_->given = roadMap.vertexCount() > 0 ? std::make_unique<RoadMap>(roadMap) : nullptr;
    impl_->baseDirty = true;
    clear();
}

void srm::planners::SRM::clearGivenRoadMap()
{
    impl_->given.reset();
    impl_->baseDirty = true;
    clear();
}

bool srm::planners::SRM::hasGivenRoadMap() const
{
    return impl_->given != nullptr;
}

namespace
{
    /** \brief \a value as a finite, non-negative parameter \a name of \a planner, or an ompl::Exception naming both. */
    double nonNegative(const std::string &planner, const char *name, double value)
    {
        if (!(value >= 0.0) || !std::isfinite(value))
            throw ompl::Exception(planner,
                                  std::string(name) + " must be finite and >= 0, got " + std::to_string(value));
        return value;
    }

    /** \brief \a value as a positive count parameter \a name of \a planner, or an ompl::Exception. */
    unsigned int positive(const std::string &planner, const char *name, unsigned int value)
    {
        if (value == 0)
            throw ompl::Exception(planner, std::string(name) + " must be at least 1");
        return value;
    }
}  // namespace

void srm::planners::SRM::setRange(double range)
{
    impl_->range = nonNegative(getName(), "range", range);
    setup_ = false;
}
double srm::planners::SRM::getRange() const
{
    return impl_->range;
}
void srm::planners::SRM::setRaysPerScan(unsigned int rays)
{
    impl_->raysPerScan = positive(getName(), "rays_per_scan", rays);
}
unsigned int srm::planners::SRM::getRaysPerScan() const
{
    return impl_->raysPerScan;
}
void srm::planners::SRM::setMinVertexDistance(double d)
{
    impl_->minVertexDistance = nonNegative(getName(), "min_vertex_distance", d);
    setup_ = false;
}
double srm::planners::SRM::getMinVertexDistance() const
{
    return impl_->minVertexDistance;
}
void srm::planners::SRM::setMaxConnectionAttempts(unsigned int n)
{
    impl_->maxConnectionAttempts = positive(getName(), "max_connection_attempts", n);
}
unsigned int srm::planners::SRM::getMaxConnectionAttempts() const
{
    return impl_->maxConnectionAttempts;
}
void srm::planners::SRM::setQueryConnections(unsigned int k)
{
    impl_->queryConnections = positive(getName(), "query_connections", k);
}
unsigned int srm::planners::SRM::getQueryConnections() const
{
    return impl_->queryConnections;
}
void srm::planners::SRM::setBridgeRadius(double r)
{
    impl_->bridgeRadius = nonNegative(getName(), "bridge_radius", r);
    setup_ = false;
}
double srm::planners::SRM::getBridgeRadius() const
{
    return impl_->bridgeRadius;
}
void srm::planners::SRM::setReconnectRadius(double r)
{
    impl_->reconnectRadius = nonNegative(getName(), "reconnect_radius", r);
}
double srm::planners::SRM::getReconnectRadius() const
{
    return impl_->reconnectRadius;
}
void srm::planners::SRM::setGrowGivenRoadMap(bool grow)
{
    impl_->growGiven = grow;
}
bool srm::planners::SRM::getGrowGivenRoadMap() const
{
    return impl_->growGiven;
}
void srm::planners::SRM::setHeuristic(bool use)
{
    impl_->useHeuristic = use;
}
bool srm::planners::SRM::getHeuristic() const
{
    return impl_->useHeuristic;
}
std::size_t srm::planners::SRM::getRepairCount() const
{
    return repairs_.load();
}
std::size_t srm::planners::SRM::getVirtualScanCount() const
{
    return virtualScans_.load();
}
std::size_t srm::planners::SRM::getSearchCount() const
{
    return searches_.load();
}
std::size_t srm::planners::SRM::getVertexCount() const
{
    return impl_->vertexCount();
}
std::size_t srm::planners::SRM::getEdgeCount() const
{
    return impl_->liveEdges;
}
std::size_t srm::planners::SRM::getChangeCount() const
{
    return impl_->changeCount();
}

void srm::planners::SRM::setup()
{
    Planner::setup();
    Impl &m = *impl_;
    const auto &space = si_->getStateSpace();
    m.se2 = space->getType() == ob::STATE_SPACE_SE2;
    m.supported = m.se2 || (space->getType() == ob::STATE_SPACE_REAL_VECTOR && space->getDimension() >= 2);
    if (!m.supported)
    {
        OMPL_ERROR("%s: needs a RealVectorStateSpace of dimension >= 2 or an SE2StateSpace, not '%s'",
                   getName().c_str(), space->getName().c_str());
        setup_ = false;
        return;
    }
    m.effectiveRange = m.range > 0.0 ? m.range : magic::RANGE_FRACTION * space->getMaximumExtent();
    m.effectiveMinDistance =
        m.minVertexDistance > 0.0 ? m.minVertexDistance : magic::MIN_DISTANCE_FRACTION * m.effectiveRange;
    m.effectiveBridge = m.bridgeRadius > 0.0 ? m.bridgeRadius : std::numeric_limits<double>::infinity();
    for (ob::State **st : {&m.scratchA, &m.scratchB})
        if (*st == nullptr)
            *st = si_->allocState();
    if (m.baseDirty)
        m.buildBase();
}

void srm::planners::SRM::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Planner::setProblemDefinition(pdef);
    clearQuery();
}

void srm::planners::SRM::clear()
{
    Planner::clear();  // pis_.clear(), setup_ stays
    Impl &m = *impl_;
    m.starts.clear();
    m.goals.clear();
    m.resetQueryRecord();
    if (m.baseDirty)
    {
        if (m.supported)
            m.buildBase();
        else
            m.releaseAll();
    }
    else
        m.undo();
    m.resetGrowth();
    repairs_ = 0;
    virtualScans_ = 0;
    searches_ = 0;
    vertexCount_ = m.vertexCount();
    edgeCount_ = m.liveEdges;
}

void srm::planners::SRM::clearQuery()
{
    // Keep the road map, including the vertices the last query added (as PRM keeps its milestones), but forget which
    // of them were the start and the goal. (Planner::clearQuery() would call clear().)
    Impl &m = *impl_;
    for (const std::uint32_t t : m.goals)
        m.isGoal[t] = 0;
    m.invalidateHeuristic();
    m.starts.clear();
    m.goals.clear();
    m.resetQueryRecord();
    m.resetGrowth();
    pis_.restart();
}

ob::PlannerStatus srm::planners::SRM::solve(const ob::PlannerTerminationCondition &ptc)
{
    Impl &m = *impl_;
    if (!isSetup())
        setup();
    if (!isSetup())
    {
        OMPL_ERROR("%s: not set up (unsupported state space)", getName().c_str());
        return ob::PlannerStatus::ABORT;
    }
    checkValidity();
    if (m.baseDirty)
        m.buildBase();
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
    {
        OMPL_ERROR("%s: Unknown type of goal", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }

    // The query must be the problem definition's current one: a goal or start states replaced in the same problem
    // definition (without setProblemDefinition() or clearQuery()) start a new query.
    bool stale = m.haveQueryGoal && (m.queryGoal.expired() || m.queryGoal.lock() != pdef_->getGoal());
    for (std::size_t i = 0; !stale && i < m.starts.size(); ++i)
        stale = i >= pdef_->getStartStateCount() ||
                !si_->equalStates(pdef_->getStartState(static_cast<unsigned int>(i)), m.vertices[m.starts[i]].state);
    if (stale)
        clearQuery();
    m.queryGoal = pdef_->getGoal();
    m.haveQueryGoal = true;

    m.useObjective(pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : m.defaultObjective);

    const bool mayGrow = !m.given || m.growGiven;
    // Start states become vertices, connected to their nearest vertices by checked motions (the roots of the start
    // tree when the road map grows).
    // First finish what an earlier, interrupted solve() left: connections of query vertices, goal states not joined.
    for (auto it = m.incomplete.begin(); it != m.incomplete.end();)
        it = m.connectQueryVertex(*it, ptc) ? m.incomplete.erase(it) : it + 1;
    while (const ob::State *st = pis_.nextStart())
    {
        bool complete = true;
        const std::uint32_t v = m.addQueryVertex(st, ptc, false, complete);
        m.starts.push_back(v);
        if (!complete)
            m.incomplete.push_back(v);
        if (mayGrow)
            m.addToSide(v, 0);
    }
    if (m.starts.empty())
    {
        OMPL_ERROR("%s: There are no valid initial states!", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }
    if (!goal->couldSample())
    {
        OMPL_ERROR("%s: Insufficient states in sampleable goal region", getName().c_str());
        return ob::PlannerStatus::INVALID_GOAL;
    }
    // A goal state that no motion joins to a road map that will not grow is not added (it could never be reached).
    auto addGoal = [&](const ob::State *st, bool taken)
    {
        if (taken)
            ++m.goalStatesTaken;
        bool complete = true;
        const std::uint32_t v = m.addQueryVertex(st, ptc, !mayGrow, complete);
        if (v == NONE)
        {
            if (!complete)
                m.pendingGoalStates.push_back(si_->cloneState(st));
            return;
        }
        if (!complete)
            m.incomplete.push_back(v);
        m.goals.push_back(v);
        m.invalidateHeuristic();
        m.isGoal[v] = 1;
        m.connectDirectly(v, ptc);
        if (mayGrow && m.side[v] == 2)
            m.addToSide(v, 1);
    };
    {
        std::vector<ob::State *> pending;
        pending.swap(m.pendingGoalStates);
        for (ob::State *st : pending)
        {
            addGoal(st, false);
            si_->freeState(st);
        }
    }
    if (m.goalStatesTaken == 0)
    {
        const ob::State *st = pis_.nextGoal(ptc);
        if (st == nullptr)
        {
            OMPL_ERROR("%s: Unable to find any valid goal states", getName().c_str());
            return ob::PlannerStatus::INVALID_GOAL;
        }
        addGoal(st, true);
    }
    while (pis_.haveMoreGoalStates() && m.goalStatesTaken < goal->maxSampleCount() && !ptc())
    {
        const ob::State *st = pis_.nextGoal();
        if (st == nullptr)
            break;
        addGoal(st, true);
    }
    OMPL_DEBUG("%s: Starting with %zu vertices", getName().c_str(), m.vertexCount());

    std::vector<std::uint32_t> path;
    ob::Cost cost;
    bool found = false;
    while (!ptc())
    {
        if (!mayGrow || m.queryConnected())
        {
            const auto r = m.search(ptc, path, cost);
            if (r == Impl::SearchResult::Found)
            {
                bool stopped = false;
                if (m.validatePath(path, ptc, stopped))
                {
                    found = true;
                    break;
                }
                if (stopped)
                    break;
                continue;  // repaired: search again
            }
            if (r == Impl::SearchResult::Stopped || !mayGrow)
                break;
        }
        // Grow the smaller tree by one virtual scan.
        const int s = m.sideVertices[0].size() <= m.sideVertices[1].size() ? 0 : 1;
        m.growOnce(s, ptc);
        vertexCount_ = m.vertexCount();
        edgeCount_ = m.liveEdges;
        // Sample more goal states while the goal region offers them.
        if (pis_.haveMoreGoalStates() && m.goalStatesTaken < goal->maxSampleCount())
            if (const ob::State *st = pis_.nextGoal())
                addGoal(st, true);
    }
    vertexCount_ = m.vertexCount();
    edgeCount_ = m.liveEdges;

    if (found)
    {
        auto pathOut = std::make_shared<og::PathGeometric>(si_);
        for (const std::uint32_t v : path)
            pathOut->append(m.vertices[v].state);
        // Exact only when it ends in the current goal (the goal vertices are its states).
        double d = 0.0;
        const bool exact = goal->isSatisfied(m.vertices[path.back()].state, &d);
        ob::PlannerSolution psol(pathOut);
        psol.setPlannerName(getName());
        if (!exact)
            psol.setApproximate(d);
        pdef_->addSolutionPath(psol);
        OMPL_DEBUG("%s: Solution with %zu states, cost %.3f; road map has %zu vertices", getName().c_str(), path.size(),
                   cost.value(), m.vertexCount());
        return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }

    double distance = 0.0;
    if (m.approximate(path, distance))
    {
        auto pathOut = std::make_shared<og::PathGeometric>(si_);
        for (const std::uint32_t v : path)
            pathOut->append(m.vertices[v].state);
        pdef_->addSolutionPath(pathOut, true, distance, getName());
        vertexCount_ = m.vertexCount();
        edgeCount_ = m.liveEdges;
        OMPL_INFORM("%s: Approximate solution, %.3f from the goal", getName().c_str(), distance);
        return ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }
    OMPL_INFORM("%s: No solution; road map has %zu vertices", getName().c_str(), m.vertexCount());
    return ob::PlannerStatus::TIMEOUT;
}

void srm::planners::SRM::getPlannerData(ob::PlannerData &data) const
{
    Planner::getPlannerData(data);
    Impl &m = *impl_;
    // The vertices' states are the planner's own: they stay valid until clear(). Edges by index (no look-up of the
    // states), both directions of every undirected edge with its cost.
    std::vector<unsigned int> index(m.vertexCount());
    std::vector<std::uint8_t> tagged(m.vertexCount(), 0);
    for (const std::uint32_t v : m.starts)
        if (tagged[v] == 0)
        {
            index[v] = data.addStartVertex(ob::PlannerDataVertex(m.vertices[v].state));
            tagged[v] = 1;
        }
    for (const std::uint32_t v : m.goals)
        if (tagged[v] == 0)
        {
            index[v] = data.addGoalVertex(ob::PlannerDataVertex(m.vertices[v].state));
            tagged[v] = 1;
        }
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (tagged[v] == 0)
            index[v] = data.addVertex(ob::PlannerDataVertex(m.vertices[v].state));
    if (m.objective == nullptr)
        m.useObjective(pdef_ && pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective()
                                                                  : m.defaultObjective);
    for (std::uint32_t id = 0; id < m.edges.size(); ++id)
    {
        const Impl::Edge &e = m.edges[id];
        if (e.validity == EdgeValidity::Invalid)
            continue;
        const ob::Cost w = m.edgeCost(id);
        data.addEdge(index[e.u], index[e.v], ob::PlannerDataEdge(), w);
        data.addEdge(index[e.v], index[e.u], ob::PlannerDataEdge(), w);
    }
    data.properties["lazy repairs INTEGER"] = std::to_string(repairs_.load());
    data.properties["virtual scans INTEGER"] = std::to_string(virtualScans_.load());
}

srm::RoadMap srm::planners::SRM::getRoadMap() const
{
    const Impl &m = *impl_;
    RoadMap out = m.given ? *m.given : RoadMap();
    if (m.baseDirty)
        return out;
    for (std::size_t v = m.baseVertices; v < m.vertexCount(); ++v)
        out.addVertex(m.vertices[v].position);
    for (const auto &[id, old] : m.edgeLog)
    {
        const Impl::Edge &e = m.edges[id];
        if (e.validity == EdgeValidity::Invalid)
            out.removeEdge(e.u, e.v);
        else if (RoadMapEdge *re = out.edge(e.u, e.v))
            re->validity = e.validity;
    }
    for (std::size_t id = m.baseEdges; id < m.edges.size(); ++id)
    {
        const Impl::Edge &e = m.edges[id];
        if (e.validity != EdgeValidity::Invalid && e.u != e.v)
            out.addEdge(e.u, e.v, e.validity);
    }
    return out;
}
