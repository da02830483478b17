/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM: the query vertices (start and goal states joined to the road map), the given road map (a copy,
// or borrowed and mirrored by its change journal) and the undo log of clear().

#include "SRMGraph.h"

// ---- query vertices ----------------------------------------------------------------------------------------------

void srm::planners::SRM::Impl::nearestK(const Position &p, std::size_t k,
                                        std::vector<std::pair<double, std::uint32_t>> &out) const
{
    out.clear();
    if (k == 0)
        return;
    const Point q(p.x(), p.y());
    auto &near = nearSquared;
    for (const RTree *tree : {&baseTree, &addedTree})
    {
        if (tree->empty())
            continue;
        // The k nearest of the tree by squared distance (the R-tree's own measure), ties at the k-th broken by the
        // lower id: k + 1 are queried (more while the last is as near as the k-th), since the R-tree's choice among
        // equally distant entries depends on its shape, which differs between a copy and a mirror.
        std::size_t want = k + 1;
        while (true)
        {
            nearScratch.clear();
            tree->query(bgi::nearest(q, static_cast<unsigned>(want)), std::back_inserter(nearScratch));
            near.clear();
            for (const Entry &e : nearScratch)
                near.emplace_back((vertices[e.second].position - p).squaredNorm(), e.second);
            std::sort(near.begin(), near.end());
            if (near.size() < want || near[k - 1].first < near.back().first)
                break;
            want *= 2;
        }
        for (std::size_t i = 0; i < near.size() && i < k; ++i)
            out.emplace_back(std::sqrt(near[i].first), near[i].second);
    }
    std::sort(out.begin(), out.end());
    if (out.size() > k)
        out.resize(k);
}

bool srm::planners::SRM::Impl::connectQueryVertex(std::uint32_t w, const ob::PlannerTerminationCondition &ptc)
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

std::uint32_t srm::planners::SRM::Impl::addQueryVertex(const ob::State *state,
                                                       const ob::PlannerTerminationCondition &ptc, bool mustConnect,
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
    vertices[w].query = true;
    if (checked != NONE)
    {
        addEdge(checked, w, EdgeValidity::Valid);
        for (std::size_t i = checkedAt + 1; i < near.size() && i < checkedAt + k; ++i)
            addEdge(near[i].second, w, EdgeValidity::Unchecked);
    }
    return w;
}

void srm::planners::SRM::Impl::connectDirectly(std::uint32_t t, const ob::PlannerTerminationCondition &ptc)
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

void srm::planners::SRM::Impl::resetQueryRecord()
{
    queryGoal.reset();
    haveQueryGoal = false;
    goalStatesTaken = 0;
    incomplete.clear();
    for (auto *st : pendingGoalStates)
        si->freeState(st);
    pendingGoalStates.clear();
}

// ---- the given road map -------------------------------------------------------------------------------------------

void srm::planners::SRM::Impl::releaseAll()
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

void srm::planners::SRM::Impl::buildBase()
{
    releaseAll();
    baseDirty = false;
    committed = false;
    deadBaseEdges = 0;
    synced = borrowed != nullptr ? borrowed->revision() : RoadMapRevision();
    const RoadMap *src = source();
    if (src == nullptr)
        return;
    const std::size_t n = src->vertexCount();
    std::vector<Entry> entries;
    entries.reserve(n);
    vertices.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const Position p = src->vertex(i).position;
        addVertex(p, nullptr);
        entries.emplace_back(Point(p.x(), p.y()), static_cast<std::uint32_t>(i));
    }
    addedTree.clear();
    baseTree = RTree(entries.begin(), entries.end());  // packed bulk load
    for (const auto &[u, v] : src->edges())
    {
        const RoadMapEdge *e = src->edge(u, v);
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

void srm::planners::SRM::Impl::undo()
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

void srm::planners::SRM::Impl::synchronise()
{
    costObjective = nullptr;  // as after setRoadMap(): edge costs are computed again when a search needs them
    const RoadMap &road = *borrowed;
    const RoadMapRevision now = road.revision();
    if (now == synced)
        return;
    const std::optional<std::vector<RoadMapChange>> changes =
        now.history == synced.history ? road.changesSince(synced) : std::nullopt;
    if (!changes)
    {
        buildBase();
        return;
    }
    invalidateHeuristic();
    ufValid = false;
    // New vertices (ids only grow within a history), into the base R-tree.
    const std::size_t n = road.vertexCount();
    vertexTouchEpoch.resize(n, 0);
    baseDegree.resize(n, 0);
    for (std::size_t v = baseVertices; v < n; ++v)
    {
        const Position p = road.vertex(v).position;
        baseVertices = v + 1;  // before addVertex(): a base vertex, not an added one
        addVertex(p, nullptr);
        baseTree.insert(Entry(Point(p.x(), p.y()), static_cast<std::uint32_t>(v)));
    }
    for (const RoadMapChange &c : *changes)
        if (c.kind != RoadMapChange::Kind::VertexAdded)
            mirrorEdge(static_cast<std::uint32_t>(c.u), static_cast<std::uint32_t>(c.v));
    baseEdges = edges.size();
    edgeLogEpoch.resize(baseEdges, 0);
    synced = now;
    if (deadBaseEdges > 1024 && deadBaseEdges > liveEdges)
        buildBase();  // compact the dead slots: amortised O(1) per removal
}

void srm::planners::SRM::Impl::mirrorEdge(std::uint32_t u, std::uint32_t v)
{
    const RoadMap &road = *borrowed;  // const: the non-const edge() would watch the edge
    const RoadMapEdge *ge = road.edge(u, v);
    const bool live = ge != nullptr && ge->validity != EdgeValidity::Invalid;
    auto &au = adjacency[u];
    const auto found = std::find_if(au.begin(), au.end(), [&](std::uint32_t id) { return other(edges[id], u) == v; });
    if (found != au.end())
    {
        const std::uint32_t id = *found;
        if (live)
        {
            edges[id].validity = ge->validity;
            return;
        }
        au.erase(found);
        auto &av = adjacency[v];
        av.erase(std::find(av.begin(), av.end(), id));
        edges[id].validity = EdgeValidity::Invalid;  // a dead slot, in no edge list
        --liveEdges;
        ++deadBaseEdges;
        baseDegree[u] = static_cast<std::uint32_t>(au.size());
        baseDegree[v] = static_cast<std::uint32_t>(av.size());
        return;
    }
    if (!live)
        return;
    // A new base edge, from the lower id to the higher (as buildBase() adds them), at its place in both lists.
    const auto id = static_cast<std::uint32_t>(edges.size());
    Edge e;
    e.u = std::min(u, v);
    e.v = std::max(u, v);
    e.validity = ge->validity;
    edges.push_back(e);
    ++liveEdges;
    for (const std::uint32_t w : {u, v})
    {
        auto &a = adjacency[w];
        const std::uint32_t x = w == u ? v : u;
        a.insert(std::lower_bound(a.begin(), a.end(), x,
                                  [&](std::uint32_t edgeId, std::uint32_t n) { return other(edges[edgeId], w) < n; }),
                 id);
        baseDegree[w] = static_cast<std::uint32_t>(a.size());
    }
}

std::size_t srm::planners::SRM::Impl::applyChanges(RoadMap &out, bool queryVertices) const
{
    std::size_t written = 0;
    std::vector<std::size_t> id(vertices.size() - baseVertices, std::numeric_limits<std::size_t>::max());
    for (std::size_t v = baseVertices; v < vertices.size(); ++v)
        if (queryVertices || !vertices[v].query)
        {
            id[v - baseVertices] = out.addVertex(vertices[v].position);
            ++written;
        }
    auto outId = [&](std::uint32_t v) { return v < baseVertices ? v : id[v - baseVertices]; };
    for (const auto &[e, old] : edgeLog)
    {
        const Edge &edge = edges[e];
        if (!out.hasEdge(edge.u, edge.v))
            continue;
        if (edge.validity == EdgeValidity::Invalid)
            out.removeEdge(edge.u, edge.v);
        else
            out.setEdgeValidity(edge.u, edge.v, edge.validity);
        ++written;
    }
    for (std::size_t e = baseEdges; e < edges.size(); ++e)
    {
        const Edge &edge = edges[e];
        if (edge.validity == EdgeValidity::Invalid || edge.u == edge.v)
            continue;
        const std::size_t a = outId(edge.u), b = outId(edge.v);
        if (a == std::numeric_limits<std::size_t>::max() || b == std::numeric_limits<std::size_t>::max())
            continue;
        out.addEdge(a, b, edge.validity);
        ++written;
    }
    return written;
}

void srm::planners::SRM::setRoadMap(const RoadMap &roadMap)
{
    impl_->given = roadMap.vertexCount() > 0 ? std::make_unique<RoadMap>(roadMap) : nullptr;
    impl_->borrowed = nullptr;
    impl_->baseDirty = true;
    clear();
}

void srm::planners::SRM::useRoadMap(RoadMap &roadMap)
{
    Impl &m = *impl_;
    m.given.reset();
    if (m.borrowed != &roadMap)
    {
        m.borrowed = &roadMap;
        m.baseDirty = true;
    }
    clear();  // the same road map again: only its changes are applied
}

std::size_t srm::planners::SRM::commitToRoadMap(bool queryVertices)
{
    Impl &m = *impl_;
    if (m.borrowed == nullptr)
        throw ompl::Exception(getName(), "commitToRoadMap() needs a borrowed road map (useRoadMap())");
    if (m.baseDirty || m.committed)
        return 0;
    if (m.borrowed->revision().history != m.synced.history)
        throw ompl::Exception(getName(), "commitToRoadMap(): the borrowed road map was replaced since the query "
                                         "(assigned, cleared or loaded); clear() the planner first");
    m.committed = true;
    return m.applyChanges(*m.borrowed, queryVertices);
}

void srm::planners::SRM::clearGivenRoadMap()
{
    impl_->given.reset();
    impl_->borrowed = nullptr;
    impl_->baseDirty = true;
    clear();
}

bool srm::planners::SRM::hasGivenRoadMap() const
{
    return impl_->given != nullptr || impl_->borrowed != nullptr;
}

bool srm::planners::SRM::isRoadMapBorrowed() const
{
    return impl_->borrowed != nullptr;
}

srm::RoadMap srm::planners::SRM::getRoadMap() const
{
    const Impl &m = *impl_;
    const RoadMap *src = m.source();
    RoadMap out = src != nullptr ? *src : RoadMap();
    if (!m.baseDirty && !m.committed)
        m.applyChanges(out, true);
    return out;
}
