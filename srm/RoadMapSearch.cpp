/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: searches (A* with lazy validation and reconnection, Dijkstra).

#include "srm/RoadMap.h"

#include <functional>
#include <queue>
#include <tuple>

#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "RoadMapGraph.h"

namespace srm
{
    namespace magic
    {
        /** \brief findPath() polls shouldStop every this many expansions of one search. */
        constexpr std::size_t STOP_POLL_EXPANSIONS = 256;
    }  // namespace magic

    std::size_t RoadMap::Impl::reconnect(std::size_t u, std::size_t v, const SegmentChecker &check, std::size_t &checks)
    {
        const std::size_t cu = findComponent(u), cv = findComponent(v);
        if (cu == cv)
            return 0;
        std::vector<std::size_t> near;
        for (const std::size_t end : {u, v})
        {
            const Position c = position(end);
            const double r = reconnectRadius;
            const Box box(Point(c.x() - r, c.y() - r), Point(c.x() + r, c.y() + r));
            for (auto it = rtree.qbegin(bgi::intersects(box)); it != rtree.qend(); ++it)
                if ((position(it->second) - c).norm() <= r)
                    near.push_back(it->second);
        }
        std::sort(near.begin(), near.end());
        near.erase(std::unique(near.begin(), near.end()), near.end());
        std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
        for (const std::size_t a : near)
            if (findComponent(a) == cu)
                for (const std::size_t b : near)
                    if (findComponent(b) == cv)
                        pairs.emplace_back((position(a) - position(b)).norm(), a, b);
        std::sort(pairs.begin(), pairs.end());
        std::size_t tried = 0;
        for (const auto &[d, a, b] : pairs)
        {
            if (tried++ >= reconnectAttempts)
                break;
            ++checks;
            if (checkEdge(check, a, b))
            {
                addEdge(a, b, EdgeValidity::Valid, std::nullopt);
                return 1;
            }
        }
        return 0;
    }

    RoadMap::Impl::SearchResult RoadMap::Impl::astar(std::size_t start, std::size_t goal, double heuristicScale,
                                                     const std::function<bool()> &shouldStop,
                                                     std::vector<std::size_t> &path, std::size_t &expansions)
    {
        const std::size_t n = size();
        if (stamp.size() < n)
        {
            stamp.resize(n, 0);
            g.resize(n);
            parent.resize(n);
        }
        if (++stampValue == 0)
        {
            std::fill(stamp.begin(), stamp.end(), 0u);
            stampValue = 1;
        }
        const Position goalPosition = position(goal);
        auto heuristic = [&](std::size_t v)
        { return heuristicScale == 0.0 ? 0.0 : heuristicScale * (position(v) - goalPosition).norm(); };
        // Min-heap on f; among equal f the deeper entry (larger g) first.
        auto later = [](const HeapEntry &a, const HeapEntry &b) { return a.f > b.f || (a.f == b.f && a.g < b.g); };

        heap.clear();
        stamp[start] = stampValue;
        g[start] = 0.0;
        parent[start] = start;
        heap.push_back({heuristic(start), 0.0, start});
        std::size_t local = 0;
        while (!heap.empty())
        {
            std::pop_heap(heap.begin(), heap.end(), later);
            const HeapEntry top = heap.back();
            heap.pop_back();
            if (top.g > g[top.v])
                continue;  // stale
            if (top.v == goal)
            {
                path.clear();
                for (std::size_t v = goal; v != start; v = parent[v])
                    path.push_back(v);
                path.push_back(start);
                std::reverse(path.begin(), path.end());
                return SearchResult::Found;
            }
            ++expansions;
            if (++local % magic::STOP_POLL_EXPANSIONS == 0 && shouldStop && shouldStop())
                return SearchResult::Stopped;
            for (const auto &e : boost::make_iterator_range(boost::out_edges(top.v, graph)))
            {
                const RoadMapEdge &attributes = graph[e];
                if (attributes.validity == EdgeValidity::Invalid)
                    continue;
                const std::size_t w = boost::target(e, graph);
                const double ng = top.g + attributes.cost;
                if (stamp[w] != stampValue || ng < g[w])
                {
                    stamp[w] = stampValue;
                    g[w] = ng;
                    parent[w] = top.v;
                    heap.push_back({ng + heuristic(w), ng, w});
                    std::push_heap(heap.begin(), heap.end(), later);
                }
            }
        }
        return SearchResult::Unreachable;
    }

    double RoadMap::Impl::pathCost(const std::vector<std::size_t> &path) const
    {
        double cost = 0.0;
        for (std::size_t i = 1; i < path.size(); ++i)
            cost += findEdge(path[i - 1], path[i])->cost;
        return cost;
    }

    std::optional<RoadMapPath> RoadMap::findPath(std::size_t start, std::size_t goal, const SegmentChecker &check,
                                                 const std::function<bool()> &shouldStop, double heuristicScale)
    {
        Impl &m = impl();
        m.checkVertex(start);
        m.checkVertex(goal);
        if (!(heuristicScale >= 0.0) || !std::isfinite(heuristicScale))
            throw InvalidArgument("RoadMap::findPath: heuristicScale must be finite and >= 0, got " +
                                  numberString(heuristicScale));
        RoadMapPath result;
        std::vector<std::size_t> path;
        while (true)
        {
            if (shouldStop && shouldStop())
                return std::nullopt;
            ++result.searches;
            if (m.astar(start, goal, heuristicScale, shouldStop, path, result.expansions) != Impl::SearchResult::Found)
                return std::nullopt;
            // Lazy validation (Sec. IV-B1): check the path's edges not known to be valid, delete the blocked ones.
            bool valid = true;
            if (check)
            {
                for (std::size_t i = 1; i < path.size(); ++i)
                {
                    const std::size_t u = path[i - 1], v = path[i];
                    RoadMapEdge *e = m.findEdge(u, v);
                    if (e->validity == EdgeValidity::Valid)
                        continue;
                    ++result.edgeChecks;
                    if (m.checkEdge(check, u, v))
                    {
                        e->validity = EdgeValidity::Valid;
                        m.record(RoadMapChange::Kind::EdgeChanged, u, v);
                    }
                    else
                    {
                        m.eraseEdge(u, v);
                        ++result.repairs;
                        valid = false;
                        if (m.reconnectRadius > 0.0)
                            result.reconnections += m.reconnect(u, v, check, result.edgeChecks);
                    }
                }
            }
            if (valid)
                break;
        }
        result.cost = m.pathCost(path);
        result.vertices = std::move(path);
        return result;
    }

    std::optional<RoadMapPath> RoadMap::dijkstra(std::size_t start, std::size_t goal) const
    {
        const Impl &m = impl();
        m.checkVertex(start);
        m.checkVertex(goal);
        const std::size_t n = m.size();
        std::vector<std::size_t> predecessor(n);
        std::vector<double> distance(n, std::numeric_limits<double>::infinity());
        const boost::filtered_graph<Graph, UsableEdge> usable(m.graph, UsableEdge{&m.graph});
        boost::dijkstra_shortest_paths(usable, start,
                                       boost::predecessor_map(predecessor.data())
                                           .distance_map(distance.data())
                                           .weight_map(boost::get(&RoadMapEdge::cost, m.graph)));
        if (goal != start && predecessor[goal] == goal)
            return std::nullopt;
        RoadMapPath result;
        result.searches = 1;
        for (std::size_t v = goal; v != start; v = predecessor[v])
            result.vertices.push_back(v);
        result.vertices.push_back(start);
        std::reverse(result.vertices.begin(), result.vertices.end());
        result.cost = m.pathCost(result.vertices);
        return result;
    }

    std::vector<double> RoadMap::distancesFrom(std::size_t source, std::vector<std::size_t> *predecessors,
                                               double uncheckedFactor) const
    {
        const Impl &m = impl();
        m.checkVertex(source);
        if (!(uncheckedFactor >= 1.0))
            throw InvalidArgument("RoadMap::distancesFrom: uncheckedFactor must be >= 1 (or infinity), got " +
                                  numberString(uncheckedFactor));
        const std::size_t n = m.size();
        std::vector<std::size_t> predecessor(n);
        std::vector<double> distance(n, std::numeric_limits<double>::infinity());
        const bool validOnly = std::isinf(uncheckedFactor);
        const boost::filtered_graph<Graph, UsableEdge> usable(m.graph, UsableEdge{&m.graph, validOnly});
        const Graph &graph = m.graph;
        const auto weight = boost::make_function_property_map<EdgeDescriptor, double>(
            [&graph, uncheckedFactor](const EdgeDescriptor &e)
            {
                const RoadMapEdge &a = graph[e];
                return a.validity == EdgeValidity::Unchecked && std::isfinite(uncheckedFactor) ? a.cost * uncheckedFactor :
                                                                                                  a.cost;
            });
        boost::dijkstra_shortest_paths(usable, source,
                                       boost::predecessor_map(predecessor.data()).distance_map(distance.data()).weight_map(weight));
        // boost::dijkstra_shortest_paths leaves unreached vertices at numeric_limits<double>::max(), not infinity.
        for (std::size_t v = 0; v < n; ++v)
            if (v != source && predecessor[v] == v)
                distance[v] = std::numeric_limits<double>::infinity();
        if (predecessors != nullptr)
            *predecessors = std::move(predecessor);
        return distance;
    }

    std::vector<double> RoadMap::distancesFrom(const std::vector<std::pair<std::size_t, double>> &sources,
                                               double uncheckedFactor) const
    {
        const Impl &m = impl();
        for (const auto &[v, d] : sources)
        {
            m.checkVertex(v);
            if (!(d >= 0.0) || !std::isfinite(d))
                throw InvalidArgument("RoadMap::distancesFrom: the offset of source " + std::to_string(v) +
                                      " must be finite and >= 0, got " + numberString(d));
        }
        if (!(uncheckedFactor >= 1.0))
            throw InvalidArgument("RoadMap::distancesFrom: uncheckedFactor must be >= 1 (or infinity), got " +
                                  numberString(uncheckedFactor));
        const bool validOnly = std::isinf(uncheckedFactor);
        const Graph &graph = m.graph;
        std::vector<double> distance(m.size(), std::numeric_limits<double>::infinity());
        using Item = std::pair<double, std::size_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
        for (const auto &[v, d] : sources)
            if (d < distance[v])
            {
                distance[v] = d;
                open.emplace(d, v);
            }
        const UsableEdge usable{&graph, validOnly};
        while (!open.empty())
        {
            const auto [d, u] = open.top();
            open.pop();
            if (d > distance[u])
                continue;
            for (const auto &e : boost::make_iterator_range(boost::out_edges(u, graph)))
            {
                if (!usable(e))
                    continue;
                const RoadMapEdge &a = graph[e];
                const double w = a.validity == EdgeValidity::Unchecked && !validOnly ? a.cost * uncheckedFactor : a.cost;
                const std::size_t v = boost::target(e, graph);
                if (d + w < distance[v])
                {
                    distance[v] = d + w;
                    open.emplace(distance[v], v);
                }
            }
        }
        return distance;
    }
}  // namespace srm
