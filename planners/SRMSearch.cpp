/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM: searches on the road map (A*, Dijkstra), lazy validation of the found paths, local reconnection
// after a lazy deletion, approximate solutions.

#include "SRMGraph.h"

void srm::planners::SRM::Impl::prepareScratch()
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

void srm::planners::SRM::Impl::useObjective(const ob::OptimizationObjectivePtr &obj)
{
    objective = obj;
    if (objective.get() == costObjective)
        return;
    if (++costEpoch == 0)  // wrapped: forget every stamp
    {
        for (auto &e : edges)
            e.costEpoch = 0;
        costEpoch = 1;
    }
    costObjective = objective.get();
    additive = isPlainPathLength();
    invalidateHeuristic();
}

bool srm::planners::SRM::Impl::isPlainPathLength() const
{
    const ob::OptimizationObjective &o = *objective;
    if (typeid(o) != typeid(ob::PathLengthOptimizationObjective))
        return false;
    return o.combineCosts(ob::Cost(1.5), ob::Cost(2.25)).value() == 3.75 &&
           o.isCostBetterThan(ob::Cost(1.0), ob::Cost(2.0)) && !o.isCostBetterThan(ob::Cost(2.0), ob::Cost(1.0)) &&
           !o.isCostBetterThan(ob::Cost(1.0), ob::Cost(1.0)) && o.identityCost().value() == 0.0;
}

ob::Cost srm::planners::SRM::Impl::heuristic(std::uint32_t v)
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

auto srm::planners::SRM::Impl::search(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path,
                                      ob::Cost &cost) -> SearchResult
{
    return additive ? searchWith<true>(ptc, path, cost) : searchWith<false>(ptc, path, cost);
}

template <bool Additive>
auto srm::planners::SRM::Impl::searchWith(const ob::PlannerTerminationCondition &ptc, std::vector<std::uint32_t> &path,
                                          ob::Cost &cost) -> SearchResult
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

std::uint32_t srm::planners::SRM::Impl::pathEdge(std::uint32_t u, std::uint32_t v)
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

bool srm::planners::SRM::Impl::validatePath(const std::vector<std::uint32_t> &path,
                                            const ob::PlannerTerminationCondition &ptc, bool &stopped)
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

bool srm::planners::SRM::Impl::locallyConnected(std::uint32_t a, std::uint32_t b, double r)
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

void srm::planners::SRM::Impl::reconnect(std::uint32_t a, std::uint32_t b, const ob::PlannerTerminationCondition &ptc)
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

bool srm::planners::SRM::Impl::approximate(std::vector<std::uint32_t> &path, double &bestDistance)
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
