/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::planners::SRM: growth of the road map by virtual scans from the start and goal trees (Alg. 1 of the paper,
// standalone mode and setGrowGivenRoadMap()).

#include "SRMGraph.h"

void srm::planners::SRM::Impl::ensureComponents()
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

bool srm::planners::SRM::Impl::queryConnected()
{
    ensureComponents();
    for (const std::uint32_t s : starts)
        for (const std::uint32_t t : goals)
            if (find(s) == find(t))
                return true;
    return false;
}

void srm::planners::SRM::Impl::resetGrowth()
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

void srm::planners::SRM::Impl::addToSide(std::uint32_t v, int s)
{
    side[v] = static_cast<std::uint8_t>(s);
    sideVertices[s].push_back(v);
    pushScan(v, s);
}

void srm::planners::SRM::Impl::pushScan(std::uint32_t v, int s)
{
    const auto &target = s == 0 ? goals : starts;
    const double key = target.empty() ? 0.0 : (vertices[v].position - vertices[target.front()].position).norm();
    scanQueue[s].emplace_back(key, v);
    std::push_heap(scanQueue[s].begin(), scanQueue[s].end(), std::greater<>());
}

void srm::planners::SRM::Impl::growOnce(int s, const ob::PlannerTerminationCondition &ptc)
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

void srm::planners::SRM::Impl::bridge(std::uint32_t w, const ob::PlannerTerminationCondition &ptc)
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
