/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::RoadMap: the graph, its R-tree index and the connected components.

#include "srm/RoadMap.h"

#include <atomic>

#include "RoadMapGraph.h"

namespace srm
{
    std::uint64_t detail::roadmap::newHistory()
    {
        static std::atomic<std::uint64_t> last{0};
        return ++last;
    }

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
        if (m.findEdge(u, v) != nullptr)
            m.eraseEdge(u, v);
        else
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
        RoadMapEdge *e = m.findEdge(u, v);
        if (e != nullptr)
        {
            // Writes through the pointer are found by comparison when the journal is read. Bounded memory: with more
            // than 64 + 2 |E| pointers out, the older half is compared now (each pointer has had |E| calls since).
            const std::size_t bound = 64 + 2 * boost::num_edges(m.graph);
            if (m.journal.watched.size() >= bound)
                m.flushWatched(bound / 2);
            m.journal.watched.push_back(Journal::Watched{u, v, *e});
        }
        return e;
    }

    void RoadMap::setEdgeValidity(std::size_t u, std::size_t v, EdgeValidity validity)
    {
        Impl &m = impl();
        m.checkVertex(u);
        m.checkVertex(v);
        RoadMapEdge *e = m.findEdge(u, v);
        if (e == nullptr)
            throw InvalidArgument("RoadMap::setEdgeValidity: no edge " + std::to_string(u) + "-" + std::to_string(v));
        if (e->validity == validity)
            return;
        if (e->validity == EdgeValidity::Invalid || validity == EdgeValidity::Invalid)
            m.componentsDirty = true;
        e->validity = validity;
        m.record(RoadMapChange::Kind::EdgeChanged, u, v);
    }

    RoadMapRevision RoadMap::revision() const
    {
        const Impl &m = impl();
        m.flushWatched();
        return RoadMapRevision{m.journal.history, m.journal.end()};
    }

    std::optional<std::vector<RoadMapChange>> RoadMap::changesSince(const RoadMapRevision &since) const
    {
        const Impl &m = impl();
        m.flushWatched();
        const Journal &j = m.journal;
        if (since.history != j.history || since.changes < j.first || since.changes > j.end())
            return std::nullopt;
        return std::vector<RoadMapChange>(j.entries.begin() + static_cast<std::ptrdiff_t>(since.changes - j.first),
                                          j.entries.end());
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

    void RoadMap::setEdgeCost(EdgeCostFunction cost)
    {
        Impl &m = impl();
        m.journal.reset();  // every cost changes: consumers read the whole map again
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
        m.journal.reset();  // every validity changes: consumers read the whole map again
        for (const auto &e : boost::make_iterator_range(boost::edges(m.graph)))
            m.graph[e].validity = EdgeValidity::Unchecked;
    }

    void RoadMap::clear()
    {
        Impl &m = impl();
        m.graph.clear();
        m.rtree.clear();
        m.buckets = Impl::Buckets();
        m.component.clear();
        m.componentsDirty = true;
        m.g.clear();
        m.parent.clear();
        m.stamp.clear();
        m.heap.clear();
        m.journal.reset();
    }
}  // namespace srm
