/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/


// Private header of srm::RoadMap (not installed): the graph, the R-tree and the scratch of RoadMap::Impl, shared by
// RoadMap.cpp (graph and index), RoadMapGrowth.cpp (Alg. 1), RoadMapSearch.cpp (A*, Dijkstra, lazy validation) and
// RoadMapIO.cpp (save, load).

#ifndef SRM_ROAD_MAP_GRAPH_H
#define SRM_ROAD_MAP_GRAPH_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <locale>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/graph/adjacency_list.hpp>

#include "srm/Exceptions.h"
#include "srm/RoadMap.h"

namespace srm
{
    namespace detail
    {
        namespace roadmap
        {
            namespace bg = boost::geometry;
            namespace bgi = boost::geometry::index;

            using Point = bg::model::point<double, 2, bg::cs::cartesian>;
            using Box = bg::model::box<Point>;
            using RTreeValue = std::pair<Point, std::size_t>;
            using RTree = bgi::rtree<RTreeValue, bgi::rstar<16>>;

            using Graph =
                boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, RoadMapVertex, RoadMapEdge>;
            using EdgeDescriptor = boost::graph_traits<Graph>::edge_descriptor;

            inline Point toPoint(const Position &p)
            {
                return Point(p.x(), p.y());
            }

            inline std::string numberString(double v)
            {
                std::ostringstream s;
                s.imbue(std::locale::classic());
                s << std::setprecision(17) << v;
                return s.str();
            }

            inline bool isFinite(const Position &p)
            {
                return std::isfinite(p.x()) && std::isfinite(p.y());
            }

            inline std::string positionString(const Position &p)
            {
                return "(" + numberString(p.x()) + ", " + numberString(p.y()) + ")";
            }

            /** \brief Edges the searches may use: all but the ones known to be blocked. */
            struct UsableEdge
            {
                const Graph *graph{nullptr};
                bool validOnly{false};
                bool operator()(const EdgeDescriptor &e) const
                {
                    const EdgeValidity v = (*graph)[e].validity;
                    return validOnly ? v == EdgeValidity::Valid : v != EdgeValidity::Invalid;
                }
            };

            /** \brief A new, process-wide unique history id (RoadMapRevision::history). */
            std::uint64_t newHistory();

            /** \brief The change journal of a road map: the recent changes of its current history, and the edges handed
                out by the non-const edge() with their attributes at that time (compared when the journal is read).
                A copy starts a new, empty history. */
            struct Journal
            {
                struct Watched
                {
                    std::size_t u, v;
                    RoadMapEdge before;
                };

                std::uint64_t history{newHistory()};
                /** \brief Revision (change count) of entries.front(). */
                std::uint64_t first{0};
                std::vector<RoadMapChange> entries;
                std::vector<Watched> watched;

                Journal() = default;
                Journal(const Journal &) : Journal()
                {
                }
                Journal &operator=(const Journal &)
                {
                    reset();
                    return *this;
                }
                Journal(Journal &&) = default;
                Journal &operator=(Journal &&) = default;
                ~Journal() = default;

                /** \brief Start a new history (the road map was replaced as a whole). */
                void reset()
                {
                    history = newHistory();
                    first = 0;
                    entries.clear();
                    watched.clear();
                }

                std::uint64_t end() const
                {
                    return first + entries.size();
                }

                /** \brief Record a change; the older half of the journal is dropped when it holds more than
                    max(4096, 4 \a size) entries (\a size: |V| + |E|), so that it stays O(|V| + |E|). */
                void record(RoadMapChange::Kind kind, std::size_t u, std::size_t v, std::size_t size)
                {
                    entries.push_back(RoadMapChange{kind, u, v});
                    if (entries.size() > std::max<std::size_t>(4096, 4 * size))
                    {
                        const std::size_t drop = entries.size() / 2;
                        entries.erase(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(drop));
                        first += drop;
                    }
                }
            };
        }  // namespace roadmap
    }      // namespace detail

    using namespace detail::roadmap;

    struct RoadMap::Impl
    {
        Graph graph;
        RTree rtree;

        /** \brief The vertices by square bucket of side `side` (0: not built yet), for addCandidate()'s test of the
            nearest vertex within minVertexDistance (the common case of Alg. 1: a candidate where the map is already
            dense), which an R-tree's incremental nearest query answers at several times the cost. */
        struct Buckets
        {
            double side{0.0};
            std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;

            /** The bucket key of \a p, or nothing when its bucket coordinates would not fit 31 bits. */
            std::optional<std::int64_t> key(const Position &p, int dx = 0, int dy = 0) const
            {
                const double bx = std::floor(p.x() / side) + dx, by = std::floor(p.y() / side) + dy;
                if (!(std::abs(bx) < 1e9 && std::abs(by) < 1e9))
                    return std::nullopt;
                return static_cast<std::int64_t>(bx) * 4294967296LL + static_cast<std::int64_t>(by);
            }
        };
        Buckets buckets;

        /** \brief (Re)build the buckets with side \a side. */
        void bucketVertices(double side)
        {
            buckets.side = side;
            buckets.cells.clear();
            for (std::size_t v = 0; v < size(); ++v)
                if (const auto k = buckets.key(position(v)))
                    buckets.cells[*k].push_back(v);
        }

        /** \brief The vertex nearest to \a p when one lies nearer than \a radius, which must not exceed the buckets'
            side (the 3 x 3 buckets around p hold every such vertex); nothing otherwise, or when p is too far out. */
        std::optional<std::pair<std::size_t, double>> nearestWithin(const Position &p, double radius) const
        {
            std::optional<std::pair<std::size_t, double>> best;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                {
                    const auto k = buckets.key(p, dx, dy);
                    if (!k)
                        return std::nullopt;
                    const auto it = buckets.cells.find(*k);
                    if (it == buckets.cells.end())
                        continue;
                    for (const std::size_t v : it->second)
                    {
                        const double d = (position(v) - p).norm();
                        if (d < radius && (!best || d < best->second || (d == best->second && v < best->first)))
                            best = std::make_pair(v, d);
                    }
                }
            return best;
        }

        /** \brief Union-find over vertices by the non-Invalid edges; rebuilt lazily after an edge deletion. */
        mutable std::vector<std::size_t> component;
        mutable bool componentsDirty{true};
        /** \brief Reconnection after lazy deletions (setReconnection()); 0 = off. */
        double reconnectRadius{0.0};
        std::size_t reconnectAttempts{20};
        /** \brief Default cost of new edges (setEdgeCost()); empty = the length. */
        RoadMap::EdgeCostFunction edgeCost;
        /** \brief The change journal (mutable: revision() and changesSince() compare the watched edges). */
        mutable Journal journal;

        std::size_t findComponent(std::size_t v) const
        {
            if (componentsDirty)
                rebuildComponents();
            while (component[v] != v)
            {
                component[v] = component[component[v]];
                v = component[v];
            }
            return v;
        }

        void unite(std::size_t a, std::size_t b) const
        {
            a = findComponent(a);
            b = findComponent(b);
            if (a != b)
                component[std::max(a, b)] = std::min(a, b);
        }

        void rebuildComponents() const
        {
            componentsDirty = false;
            component.resize(size());
            for (std::size_t v = 0; v < component.size(); ++v)
                component[v] = v;
            for (const auto e : boost::make_iterator_range(boost::edges(graph)))
                if (graph[e].validity != EdgeValidity::Invalid)
                    unite(boost::source(e, graph), boost::target(e, graph));
        }

        /** \brief A* scratch: cost-to-come and parent of the vertices stamped with the current search. */
        std::vector<double> g;
        std::vector<std::size_t> parent;
        std::vector<std::uint32_t> stamp;
        std::uint32_t stampValue{0};

        struct HeapEntry
        {
            double f;
            double g;
            std::size_t v;
        };
        std::vector<HeapEntry> heap;

        enum class SearchResult
        {
            Found,
            Unreachable,
            Stopped
        };

        std::size_t size() const
        {
            return boost::num_vertices(graph);
        }

        void checkVertex(std::size_t v) const
        {
            if (v >= size())
                throw InvalidArgument("RoadMap: vertex id " + std::to_string(v) + " out of range (vertexCount " +
                                      std::to_string(size()) + ")");
        }

        const Position &position(std::size_t v) const
        {
            return graph[v].position;
        }

        std::size_t addVertex(const Position &p)
        {
            if (!isFinite(p))
                throw InvalidArgument("RoadMap::addVertex: position " + positionString(p) + " is not finite");
            RoadMapVertex attributes;
            attributes.position = p;
            const std::size_t id = boost::add_vertex(attributes, graph);
            rtree.insert(RTreeValue(toPoint(p), id));
            if (buckets.side > 0.0)
                if (const auto k = buckets.key(p))
                    buckets.cells[*k].push_back(id);
            if (!componentsDirty)
                component.push_back(id);
            record(RoadMapChange::Kind::VertexAdded, id, id);
            return id;
        }

        RoadMapEdge *findEdge(std::size_t u, std::size_t v)
        {
            const auto found = boost::edge(u, v, graph);
            return found.second ? &graph[found.first] : nullptr;
        }

        const RoadMapEdge *findEdge(std::size_t u, std::size_t v) const
        {
            const auto found = boost::edge(u, v, graph);
            return found.second ? &graph[found.first] : nullptr;
        }

        double defaultCost(std::size_t u, std::size_t v, double length) const
        {
            if (!edgeCost)
                return length;
            const double c = edgeCost(position(u), position(v));
            if (!(c >= 0.0) || !std::isfinite(c))
                throw InvalidArgument("RoadMap: the edge cost function gave " + numberString(c) + " for edge " +
                                      std::to_string(u) + "-" + std::to_string(v) + " (must be finite and >= 0)");
            return c;
        }

        void addEdge(std::size_t u, std::size_t v, EdgeValidity validity, std::optional<double> cost)
        {
            checkVertex(u);
            checkVertex(v);
            if (u == v)
                throw InvalidArgument("RoadMap::addEdge: self-loop at vertex " + std::to_string(u));
            if (cost && (!(*cost >= 0.0) || !std::isfinite(*cost)))
                throw InvalidArgument("RoadMap::addEdge: cost of edge " + std::to_string(u) + "-" + std::to_string(v) +
                                      " must be finite and >= 0, got " + numberString(*cost));
            RoadMapEdge attributes;
            attributes.length = (position(u) - position(v)).norm();
            attributes.cost = cost ? *cost : defaultCost(u, v, attributes.length);
            attributes.validity = validity;
            if (RoadMapEdge *existing = findEdge(u, v))
            {
                *existing = attributes;
                componentsDirty = true;  // the edge may have been Invalid before
                record(RoadMapChange::Kind::EdgeChanged, u, v);
            }
            else
            {
                boost::add_edge(u, v, attributes, graph);
                record(RoadMapChange::Kind::EdgeAdded, u, v);
            }
            if (!componentsDirty && validity != EdgeValidity::Invalid)
                unite(u, v);
        }

        void record(RoadMapChange::Kind kind, std::size_t u, std::size_t v)
        {
            journal.record(kind, u, v, size() + boost::num_edges(graph));
        }

        /** \brief Remove the edge u-v (there is one), journaled. */
        void eraseEdge(std::size_t u, std::size_t v)
        {
            boost::remove_edge(u, v, graph);
            componentsDirty = true;
            record(RoadMapChange::Kind::EdgeRemoved, u, v);
        }

        /** \brief Journal the watched edges (all but the \a keep newest) whose attributes changed since edge() handed
            them out, and stop watching them. */
        void flushWatched(std::size_t keep = 0) const
        {
            auto &watched = journal.watched;
            const std::size_t n = watched.size() > keep ? watched.size() - keep : 0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const Journal::Watched &w = watched[i];
                const RoadMapEdge *e = findEdge(w.u, w.v);
                if (e != nullptr && (e->validity != w.before.validity || e->cost != w.before.cost ||
                                     e->length != w.before.length))
                    journal.record(RoadMapChange::Kind::EdgeChanged, w.u, w.v, size() + boost::num_edges(graph));
            }
            watched.erase(watched.begin(), watched.begin() + static_cast<std::ptrdiff_t>(n));
        }

        /** \brief The segment of edge u-v, always checked from the lower id to the higher, so that an edge gets the
            same answer whichever way it is traversed. */
        bool checkEdge(const SegmentChecker &check, std::size_t u, std::size_t v) const
        {
            if (u > v)
                std::swap(u, v);
            return check(position(u), position(v));
        }

        /** \brief Connect new vertex \a v to the nearest vertex of each other component within params.bridgeRadius
            (at most params.maxBridges edges and params.maxConnectionAttempts checks). */
        void bridge(std::size_t v, const SegmentChecker &check, const RoadMapParams &params, GrowthStats &stats,
                    EdgeValidity newEdgeValidity);

        /** \brief Connect new vertex \a v to up to params.maxNeighbours more vertices within params.neighbourRadius,
            nearest first (at most 2 maxNeighbours checks). */
        void connectNeighbours(std::size_t v, const SegmentChecker &check, const RoadMapParams &params,
                               GrowthStats &stats, EdgeValidity newEdgeValidity);

        /** \brief After the deletion of edge u-v: when u and v are no longer connected, join their two components by the
            shortest free segment between a vertex near u or v of one and a vertex of the other, both within
            reconnectRadius, trying pairs shortest first (at most reconnectAttempts checks). Returns the edges made. */
        std::size_t reconnect(std::size_t u, std::size_t v, const SegmentChecker &check, std::size_t &checks);

        /** \brief Alg. 1's rule for one candidate; params already validated. */
        std::optional<std::size_t> addCandidate(const Position &p, const SegmentChecker &check,
                                                const RoadMapParams &params, GrowthStats &stats,
                                                EdgeValidity newEdgeValidity);

        /** \brief One A* search on the usable edges; on Found, \a path holds the vertices from start to goal.

            Stale heap entries are skipped by their cost-to-come; a vertex reached again more cheaply is pushed
            again, so the search stays exact with an admissible but inconsistent heuristic. */
        SearchResult astar(std::size_t start, std::size_t goal, double heuristicScale,
                           const std::function<bool()> &shouldStop, std::vector<std::size_t> &path,
                           std::size_t &expansions);

        double pathCost(const std::vector<std::size_t> &path) const;
    };
}  // namespace srm

#endif
