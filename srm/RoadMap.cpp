/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/RoadMap.h"

#include <algorithm>
#include <tuple>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <locale>
#include <sstream>
#include <string_view>
#include <system_error>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/Image.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"

namespace srm
{
    namespace magic
    {
        /** \brief findPath() polls shouldStop every this many expansions of one search. */
        constexpr std::size_t STOP_POLL_EXPANSIONS = 256;
        /** \brief Relative tolerance of a stored edge length against the vertex distance in load(). */
        constexpr double LOAD_LENGTH_TOLERANCE = 1e-9;
        /** \brief Version of the text format written by save(). */
        constexpr int FILE_VERSION = 1;
        /** \brief First token of the file format's header line. */
        constexpr const char *FILE_MAGIC = "srm-roadmap";
    }  // namespace magic

    namespace
    {
        namespace bg = boost::geometry;
        namespace bgi = boost::geometry::index;

        using Point = bg::model::point<double, 2, bg::cs::cartesian>;
        using Box = bg::model::box<Point>;
        using RTreeValue = std::pair<Point, std::size_t>;
        using RTree = bgi::rtree<RTreeValue, bgi::rstar<16>>;

        using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, RoadMapVertex, RoadMapEdge>;
        using EdgeDescriptor = boost::graph_traits<Graph>::edge_descriptor;

        Point toPoint(const Position &p)
        {
            return Point(p.x(), p.y());
        }

        std::string numberString(double v)
        {
            std::ostringstream s;
            s.imbue(std::locale::classic());
            s << std::setprecision(17) << v;
            return s.str();
        }

        bool isFinite(const Position &p)
        {
            return std::isfinite(p.x()) && std::isfinite(p.y());
        }

        std::string positionString(const Position &p)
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

        const char *labelName(PlaceType t)
        {
            return t == PlaceType::Connection ? "connection" : "room";
        }

        const char *validityName(EdgeValidity v)
        {
            switch (v)
            {
                case EdgeValidity::Valid:
                    return "valid";
                case EdgeValidity::Invalid:
                    return "invalid";
                case EdgeValidity::Unchecked:
                    break;
            }
            return "unchecked";
        }

        /** \brief Reader of the line-based road-map file: lines with their numbers, comments and blank lines
            skipped, and the number parsers that report errors as FileError. */
        class LineReader
        {
        public:
            LineReader(const std::string &file, std::string content) : file_(file), content_(std::move(content))
            {
            }

            /** \brief Next non-blank, non-comment line split into tokens; false at the end of the file. */
            bool next(std::vector<std::string_view> &tokens)
            {
                while (pos_ < content_.size())
                {
                    std::size_t end = content_.find('\n', pos_);
                    if (end == std::string::npos)
                        end = content_.size();
                    std::string_view line(content_.data() + pos_, end - pos_);
                    pos_ = end + 1;
                    ++lineNumber_;
                    tokens.clear();
                    std::size_t i = 0;
                    while (i < line.size())
                    {
                        while (i < line.size() && isSpace(line[i]))
                            ++i;
                        std::size_t j = i;
                        while (j < line.size() && !isSpace(line[j]))
                            ++j;
                        if (j > i)
                            tokens.push_back(line.substr(i, j - i));
                        i = j;
                    }
                    if (tokens.empty() || tokens.front().front() == '#')
                        continue;
                    return true;
                }
                return false;
            }

            std::size_t lineNumber() const
            {
                return lineNumber_;
            }

            [[noreturn]] void fail(const std::string &field, const std::string &what) const
            {
                throw FileError(file_, field, "line " + std::to_string(lineNumber_) + ": " + what);
            }

            [[noreturn]] void failAtEnd(const std::string &field, const std::string &what) const
            {
                throw FileError(file_, field, "line " + std::to_string(lineNumber_) + " (end of file): " + what);
            }

            std::size_t parseSize(std::string_view token, const std::string &field) const
            {
                unsigned long long v = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size() ||
                    v > std::numeric_limits<std::size_t>::max())
                    fail(field, "expected a non-negative integer, got '" + std::string(token) + "'");
                return static_cast<std::size_t>(v);
            }

            int parseInt(std::string_view token, const std::string &field) const
            {
                int v = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size())
                    fail(field, "expected an integer, got '" + std::string(token) + "'");
                return v;
            }

            double parseFinite(std::string_view token, const std::string &field) const
            {
                double v = 0.0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec != std::errc() || r.ptr != token.data() + token.size() || !std::isfinite(v))
                    fail(field, "expected a finite number, got '" + std::string(token) + "'");
                return v;
            }

            /** \brief Check the token count of a line. */
            void expectTokens(const std::vector<std::string_view> &tokens, std::size_t n,
                              const std::string &field) const
            {
                if (tokens.size() != n)
                {
                    std::string line;
                    for (const auto &t : tokens)
                        line += (line.empty() ? "" : " ") + std::string(t);
                    fail(field, "expected " + std::to_string(n) + " values, got " + std::to_string(tokens.size()) +
                                    ": '" + line + "'");
                }
            }

        private:
            static bool isSpace(char c)
            {
                return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
            }

            std::string file_;
            std::string content_;
            std::size_t pos_{0};
            std::size_t lineNumber_{0};
        };
    }  // namespace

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

    struct RoadMap::Impl
    {
        Graph graph;
        RTree rtree;

        /** \brief Union-find over vertices by the non-Invalid edges; rebuilt lazily after an edge deletion. */
        mutable std::vector<std::size_t> component;
        mutable bool componentsDirty{true};
        /** \brief Reconnection after lazy deletions (setReconnection()); 0 = off. */
        double reconnectRadius{0.0};
        std::size_t reconnectAttempts{20};
        /** \brief Default cost of new edges (setEdgeCost()); empty = the length. */
        RoadMap::EdgeCostFunction edgeCost;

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
            if (!componentsDirty)
                component.push_back(id);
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
            }
            else
                boost::add_edge(u, v, attributes, graph);
            if (!componentsDirty && validity != EdgeValidity::Invalid)
                unite(u, v);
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
                    EdgeValidity newEdgeValidity)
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

        /** \brief Connect new vertex \a v to up to params.maxNeighbours more vertices within params.neighbourRadius,
            nearest first (at most 2 maxNeighbours checks). */
        void connectNeighbours(std::size_t v, const SegmentChecker &check, const RoadMapParams &params,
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

        /** \brief After the deletion of edge u-v: when u and v are no longer connected, join their two components by the
            shortest free segment between a vertex near u or v of one and a vertex of the other, both within
            reconnectRadius, trying pairs shortest first (at most reconnectAttempts checks). Returns the edges made. */
        std::size_t reconnect(std::size_t u, std::size_t v, const SegmentChecker &check, std::size_t &checks)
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

        /** \brief Alg. 1's rule for one candidate; params already validated. */
        std::optional<std::size_t> addCandidate(const Position &p, const SegmentChecker &check,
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
            const Point q = toPoint(p);
            for (auto it = rtree.qbegin(bgi::nearest(q, static_cast<unsigned>(attempts))); it != rtree.qend(); ++it)
            {
                const std::size_t id = it->second;
                const double d = (position(id) - p).norm();
                if (d > params.maxEdgeLength)
                    break;  // nearest first: every later vertex is farther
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

        /** \brief One A* search on the usable edges; on Found, \a path holds the vertices from start to goal.

            Stale heap entries are skipped by their cost-to-come; a vertex reached again more cheaply is pushed
            again, so the search stays exact with an admissible but inconsistent heuristic. */
        SearchResult astar(std::size_t start, std::size_t goal, double heuristicScale,
                           const std::function<bool()> &shouldStop, std::vector<std::size_t> &path,
                           std::size_t &expansions)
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

        double pathCost(const std::vector<std::size_t> &path) const
        {
            double cost = 0.0;
            for (std::size_t i = 1; i < path.size(); ++i)
                cost += findEdge(path[i - 1], path[i])->cost;
            return cost;
        }
    };

    RoadMap::RoadMap() : impl_(std::make_unique<Impl>())
    {
    }

    RoadMap::~RoadMap() = default;

    RoadMap::RoadMap(const RoadMap &other) : impl_(std::make_unique<Impl>(other.impl()))
    {
    }

    RoadMap &RoadMap::operator=(const RoadMap &other)
    {
        if (this != &other)
            impl_ = std::make_unique<Impl>(other.impl());
        return *this;
    }

    RoadMap::RoadMap(RoadMap &&) noexcept = default;
    RoadMap &RoadMap::operator=(RoadMap &&) noexcept = default;

    RoadMap::Impl &RoadMap::impl()
    {
        if (!impl_)  // moved from
            impl_ = std::make_unique<Impl>();
        return *impl_;
    }

    const RoadMap::Impl &RoadMap::impl() const
    {
        static const Impl empty;
        return impl_ ? *impl_ : empty;
    }

    std::size_t RoadMap::vertexCount() const
    {
        return impl().size();
    }

    std::size_t RoadMap::edgeCount() const
    {
        return boost::num_edges(impl().graph);
    }

    std::size_t RoadMap::addVertex(const Position &p)
    {
        return impl().addVertex(p);
    }

    void RoadMap::addEdge(std::size_t u, std::size_t v, EdgeValidity validity, std::optional<double> cost)
    {
        impl().addEdge(u, v, validity, cost);
    }

    void RoadMap::removeEdge(std::size_t u, std::size_t v)
    {
        Impl &m = impl();
        m.checkVertex(u);
        m.checkVertex(v);
        boost::remove_edge(u, v, m.graph);
        m.componentsDirty = true;
    }

    bool RoadMap::hasEdge(std::size_t u, std::size_t v) const
    {
        return edge(u, v) != nullptr;
    }

    const RoadMapVertex &RoadMap::vertex(std::size_t v) const
    {
        const Impl &m = impl();
        m.checkVertex(v);
        return m.graph[v];
    }

    RoadMapVertex &RoadMap::vertex(std::size_t v)
    {
        Impl &m = impl();
        m.checkVertex(v);
        return m.graph[v];
    }

    const RoadMapEdge *RoadMap::edge(std::size_t u, std::size_t v) const
    {
        const Impl &m = impl();
        m.checkVertex(u);
        m.checkVertex(v);
        return m.findEdge(u, v);
    }

    RoadMapEdge *RoadMap::edge(std::size_t u, std::size_t v)
    {
        Impl &m = impl();
        m.checkVertex(u);
        m.checkVertex(v);
        return m.findEdge(u, v);
    }

    std::vector<std::size_t> RoadMap::neighbors(std::size_t v) const
    {
        const Impl &m = impl();
        m.checkVertex(v);
        std::vector<std::size_t> result;
        for (const auto w : boost::make_iterator_range(boost::adjacent_vertices(v, m.graph)))
            result.push_back(w);
        return result;
    }

    std::vector<std::pair<std::size_t, std::size_t>> RoadMap::edges() const
    {
        const Impl &m = impl();
        std::vector<std::pair<std::size_t, std::size_t>> result;
        result.reserve(boost::num_edges(m.graph));
        for (const auto &e : boost::make_iterator_range(boost::edges(m.graph)))
        {
            const std::size_t s = boost::source(e, m.graph), t = boost::target(e, m.graph);
            result.emplace_back(std::min(s, t), std::max(s, t));
        }
        std::sort(result.begin(), result.end());
        return result;
    }

    std::optional<std::size_t> RoadMap::nearest(const Position &p) const
    {
        const Impl &m = impl();
        if (m.rtree.empty())
            return std::nullopt;
        const auto it = m.rtree.qbegin(bgi::nearest(toPoint(p), 1u));
        if (it == m.rtree.qend())
            return std::nullopt;
        return it->second;
    }

    std::vector<std::size_t> RoadMap::nearestK(const Position &p, std::size_t k) const
    {
        const Impl &m = impl();
        std::vector<std::size_t> result;
        k = std::min(k, m.rtree.size());
        if (k == 0)
            return result;
        result.reserve(k);
        for (auto it = m.rtree.qbegin(bgi::nearest(toPoint(p), static_cast<unsigned>(k))); it != m.rtree.qend(); ++it)
            result.push_back(it->second);
        return result;
    }

    std::vector<std::size_t> RoadMap::withinRadius(const Position &p, double radius) const
    {
        const Impl &m = impl();
        std::vector<std::size_t> result;
        if (!(radius >= 0.0) || m.rtree.empty())
            return result;
        const Box box(Point(p.x() - radius, p.y() - radius), Point(p.x() + radius, p.y() + radius));
        std::vector<std::pair<double, std::size_t>> found;
        for (auto it = m.rtree.qbegin(bgi::intersects(box)); it != m.rtree.qend(); ++it)
        {
            const double d = (m.position(it->second) - p).norm();
            if (d <= radius)
                found.emplace_back(d, it->second);
        }
        std::sort(found.begin(), found.end());
        result.reserve(found.size());
        for (const auto &f : found)
            result.push_back(f.second);
        return result;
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
                        e->validity = EdgeValidity::Valid;
                    else
                    {
                        boost::remove_edge(u, v, m.graph);
                        m.componentsDirty = true;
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

    void RoadMap::setEdgeCost(EdgeCostFunction cost)
    {
        Impl &m = impl();
        m.edgeCost = std::move(cost);
        for (const auto e : boost::make_iterator_range(boost::edges(m.graph)))
        {
            const std::size_t u = boost::source(e, m.graph), v = boost::target(e, m.graph);
            m.graph[e].cost = m.defaultCost(u, v, m.graph[e].length);
        }
    }

    bool RoadMap::hasEdgeCost() const
    {
        return static_cast<bool>(impl().edgeCost);
    }

    void RoadMap::setReconnection(double radius, std::size_t attempts)
    {
        if (!(radius >= 0.0) || !std::isfinite(radius))
            throw InvalidArgument("RoadMap::setReconnection: radius must be finite and >= 0 [m], got " +
                                  numberString(radius));
        impl().reconnectRadius = radius;
        impl().reconnectAttempts = attempts;
    }

    double RoadMap::reconnectionRadius() const
    {
        return impl().reconnectRadius;
    }

    std::size_t RoadMap::component(std::size_t v) const
    {
        impl().checkVertex(v);
        return impl().findComponent(v);
    }

    std::size_t RoadMap::componentCount() const
    {
        const Impl &m = impl();
        std::size_t n = 0;
        for (std::size_t v = 0; v < m.size(); ++v)
            n += m.findComponent(v) == v;
        return n;
    }

    void RoadMap::invalidateChecks()
    {
        Impl &m = impl();
        for (const auto &e : boost::make_iterator_range(boost::edges(m.graph)))
            m.graph[e].validity = EdgeValidity::Unchecked;
    }

    void RoadMap::save(const std::string &path) const
    {
        const Impl &m = impl();
        std::ostringstream out;
        out.imbue(std::locale::classic());
        out << std::setprecision(17);
        out << magic::FILE_MAGIC << ' ' << magic::FILE_VERSION << '\n';
        out << "# id x y label roomId informationGain open\n";
        out << "vertices " << m.size() << '\n';
        for (std::size_t v = 0; v < m.size(); ++v)
        {
            const RoadMapVertex &a = m.graph[v];
            out << v << ' ' << a.position.x() << ' ' << a.position.y() << ' ' << labelName(a.label) << ' ' << a.roomId
                << ' ' << a.informationGain << ' ' << (a.open ? 1 : 0) << '\n';
        }
        const auto all = edges();
        out << "# u v length cost validity\n";
        out << "edges " << all.size() << '\n';
        for (const auto &[u, v] : all)
        {
            const RoadMapEdge &a = *m.findEdge(u, v);
            out << u << ' ' << v << ' ' << a.length << ' ' << a.cost << ' ' << validityName(a.validity) << '\n';
        }
        writeFileAtomically(path, out.str());
    }

    RoadMap RoadMap::load(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw FileError(path, "", std::string("cannot open for reading: ") + std::strerror(errno));
        std::ostringstream buffer;
        buffer << in.rdbuf();
        if (in.bad())
            throw FileError(path, "", "read error");
        LineReader reader(path, buffer.str());
        std::vector<std::string_view> t;

        if (!reader.next(t))
            reader.failAtEnd("header", std::string("empty file, expected '") + magic::FILE_MAGIC + " " +
                                           std::to_string(magic::FILE_VERSION) + "'");
        if (t.size() != 2 || t[0] != magic::FILE_MAGIC)
            reader.fail("header", std::string("expected '") + magic::FILE_MAGIC + " " +
                                      std::to_string(magic::FILE_VERSION) + "', got '" + std::string(t[0]) +
                                      (t.size() > 1 ? " ..." : "") + "'");
        const int version = reader.parseInt(t[1], "version");
        if (version != magic::FILE_VERSION)
            reader.fail("version", "unsupported version '" + std::string(t[1]) + "' (this reader knows " +
                                       std::to_string(magic::FILE_VERSION) + ")");

        if (!reader.next(t))
            reader.failAtEnd("vertices", "expected 'vertices <count>'");
        if (t[0] != "vertices")
            reader.fail("vertices", "expected 'vertices <count>', got '" + std::string(t[0]) + "'");
        reader.expectTokens(t, 2, "vertices");
        const std::size_t n = reader.parseSize(t[1], "vertices");

        RoadMap map;
        Impl &m = map.impl();
        for (std::size_t i = 0; i < n; ++i)
        {
            if (!reader.next(t))
                reader.failAtEnd("vertex",
                                 "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " vertices");
            reader.expectTokens(t, 7, "vertex");
            const std::size_t id = reader.parseSize(t[0], "id");
            if (id != i)
                reader.fail("id", "expected vertex id " + std::to_string(i) + ", got '" + std::string(t[0]) + "'");
            const Position p(reader.parseFinite(t[1], "x"), reader.parseFinite(t[2], "y"));
            PlaceType label = PlaceType::Room;
            if (t[3] == "connection")
                label = PlaceType::Connection;
            else if (t[3] != "room")
                reader.fail("label", "expected 'room' or 'connection', got '" + std::string(t[3]) + "'");
            const int roomId = reader.parseInt(t[4], "roomId");
            const double gain = reader.parseFinite(t[5], "informationGain");
            if (t[6] != "0" && t[6] != "1")
                reader.fail("open", "expected 0 or 1, got '" + std::string(t[6]) + "'");
            const std::size_t v = m.addVertex(p);
            RoadMapVertex &a = m.graph[v];
            a.label = label;
            a.roomId = roomId;
            a.informationGain = gain;
            a.open = t[6] == "1";
        }

        if (!reader.next(t))
            reader.failAtEnd("edges", "expected 'edges <count>'");
        if (t[0] != "edges")
            reader.fail("edges", "expected 'edges <count>', got '" + std::string(t[0]) + "'");
        reader.expectTokens(t, 2, "edges");
        const std::size_t edgeCount = reader.parseSize(t[1], "edges");
        for (std::size_t i = 0; i < edgeCount; ++i)
        {
            if (!reader.next(t))
                reader.failAtEnd(
                    "edge", "file ends after " + std::to_string(i) + " of " + std::to_string(edgeCount) + " edges");
            reader.expectTokens(t, 5, "edge");
            const std::size_t u = reader.parseSize(t[0], "u");
            const std::size_t v = reader.parseSize(t[1], "v");
            if (u >= n)
                reader.fail("u",
                            "vertex '" + std::string(t[0]) + "' does not exist (" + std::to_string(n) + " vertices)");
            if (v >= n)
                reader.fail("v",
                            "vertex '" + std::string(t[1]) + "' does not exist (" + std::to_string(n) + " vertices)");
            if (u == v)
                reader.fail("v", "self-loop at vertex '" + std::string(t[0]) + "'");
            if (m.findEdge(u, v))
                reader.fail("edge", "duplicate edge " + std::to_string(u) + "-" + std::to_string(v));
            const double length = reader.parseFinite(t[2], "length");
            const double expected = (m.position(u) - m.position(v)).norm();
            if (std::abs(length - expected) > magic::LOAD_LENGTH_TOLERANCE * std::max(1.0, expected))
                reader.fail("length", "'" + std::string(t[2]) + "' is not the distance of its vertices (" +
                                          numberString(expected) + ")");
            const double cost = reader.parseFinite(t[3], "cost");
            if (cost < 0.0)
                reader.fail("cost", "must be >= 0, got '" + std::string(t[3]) + "'");
            EdgeValidity validity = EdgeValidity::Unchecked;
            if (t[4] == "valid")
                validity = EdgeValidity::Valid;
            else if (t[4] == "invalid")
                validity = EdgeValidity::Invalid;
            else if (t[4] != "unchecked")
                reader.fail("validity", "expected 'unchecked', 'valid' or 'invalid', got '" + std::string(t[4]) + "'");
            m.addEdge(u, v, validity, cost);
        }
        if (reader.next(t))
            reader.fail("edges", "unexpected content after the last edge: '" + std::string(t[0]) + " ...'");
        return map;
    }

    void RoadMap::clear()
    {
        Impl &m = impl();
        m.graph.clear();
        m.rtree.clear();
        m.component.clear();
        m.componentsDirty = true;
        m.g.clear();
        m.parent.clear();
        m.stamp.clear();
        m.heap.clear();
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
        return [geometry, field, robotRadius](const Position &a, const Position &b)
        {
            // The grid is a rectangle: with both end points inside, so is the whole segment.
            if (!geometry->worldToCell(a) || !geometry->worldToCell(b))
                return false;
            return traverseSegment(*geometry, a, b,
                                   [&](const Index &cell, double, double)
                                   {
                                       const double d = field->distance(cell);
                                       return d > 0.0 && d >= robotRadius;
                                   });
        };
    }
}  // namespace srm
