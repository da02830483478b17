/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_GRID_SEARCH_H
#define SRM_GRID_SEARCH_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>
#include <utility>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Types.h"

namespace srm
{
    /** \brief The project's one shortest-path search on grid cells: Dijkstra, or A* towards target cells.

        @par Moves
        From a cell to each of its 8 neighbours that is passable, in the order dy = -1, 0, 1 (outer), dx = -1, 0, 1
        (inner). A diagonal move is allowed only when both cells beside it (the two 4-neighbours it passes between)
        are passable too: no corner cutting, so a disc that fits in every cell of a path also fits along it at the
        corners. A straight move costs resolution [m], a diagonal one resolution * sqrt(2) [m].

        @par Search
        Dijkstra from one or more source cells (whose own passability is not asked), or A* with the octile distance
        to the nearest target cell as heuristic (admissible and consistent for these moves) when there are at most
        MAX_HEURISTIC_TARGETS targets. Ties in the queue go to
        the smaller cost so far, then the smaller linear index. With targets, the search stops when the
        stopAfterTargets-th target cell is settled (all of them by default); without, it settles every reachable
        cell. Distances and parents of the last search stay readable until the next one; the buffers are reused,
        so repeated searches on one grid do not allocate.

        The exploration loop (grid distances and paths), the reference tour, the scripted tours and the planning
        problems' reference lengths all use it. */
    class GridSearch
    {
    public:
        /** \brief "No cell": parent of a source or of an unreached cell. */
        static constexpr std::size_t NONE = std::numeric_limits<std::size_t>::max();
        /** \brief With more targets than this, the search is Dijkstra rather than A*. */
        static constexpr std::size_t MAX_HEURISTIC_TARGETS = 8;

        explicit GridSearch(const GridGeometry &geometry) : g_(geometry)
        {
        }

        const GridGeometry &geometry() const
        {
            return g_;
        }

        /** \brief Search from \a sources; \a passable(const Index &) tells the cells a path may enter (called for
            cells inside the grid only). \a targets (linear indices) make it A* and end it (see the class); the
            targets need not be passable, a path reaches them only if they are. Returns the first target settled
            (NONE when none is reached or there are no targets). */
        template <class Passable>
        std::size_t run(const std::vector<std::size_t> &sources, Passable &&passable,
                        const std::vector<std::size_t> &targets = {},
                        std::size_t stopAfterTargets = std::numeric_limits<std::size_t>::max())
        {
            return runWithCost(sources, std::forward<Passable>(passable), [](const Index &) { return 1.0; }, targets,
                               stopAfterTargets);
        }

        /** \brief As run(), a step into cell m costing its length times \a cost(m) (>= 1, so that the heuristic
            stays admissible): distance() is then that cost, not metres. */
        template <class Passable, class Cost>
        std::size_t runWithCost(const std::vector<std::size_t> &sources, Passable &&passable, Cost &&cost,
                                const std::vector<std::size_t> &targets = {},
                                std::size_t stopAfterTargets = std::numeric_limits<std::size_t>::max())
        {
            const std::size_t n = g_.cellCount();
            distance_.assign(n, std::numeric_limits<double>::infinity());
            parent_.assign(n, NONE);
            isTarget_.assign(targets.empty() ? 0 : n, 0);
            for (const std::size_t t : targets)
                isTarget_[t] = 1;
            // The heuristic is a minimum over the targets, computed at every push: with many targets it costs more
            // than it saves, and the search is Dijkstra (the same distances).
            targetCells_.clear();
            if (targets.size() <= MAX_HEURISTIC_TARGETS)
                for (const std::size_t t : targets)
                    targetCells_.push_back(g_.fromLinear(t));
            const double res = g_.resolution, diag = std::sqrt(2.0) * g_.resolution;
            auto heuristic = [&](const Index &c)
            {
                double h = targetCells_.empty() ? 0.0 : std::numeric_limits<double>::infinity();
                for (const Index &t : targetCells_)
                {
                    const int dx = std::abs(c.x() - t.x()), dy = std::abs(c.y() - t.y());
                    h = std::min(h, static_cast<double>(std::max(dx, dy) - std::min(dx, dy)) * res +
                                        static_cast<double>(std::min(dx, dy)) * diag);
                }
                return h;
            };
            using Item = std::tuple<double, double, std::size_t>;  // (f, cost so far, cell)
            std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
            for (const std::size_t s : sources)
            {
                distance_[s] = 0.0;
                open.emplace(heuristic(g_.fromLinear(s)), 0.0, s);
            }
            std::size_t settledTargets = 0, first = NONE;
            while (!open.empty())
            {
                const auto [f, d, c] = open.top();
                open.pop();
                (void)f;
                if (d > distance_[c])
                    continue;
                if (!isTarget_.empty() && isTarget_[c] != 0)
                {
                    isTarget_[c] = 0;  // settled once
                    if (first == NONE)
                        first = c;
                    if (++settledTargets >= std::min(stopAfterTargets, targets.size()))
                        return first;
                }
                const Index ci = g_.fromLinear(c);
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        if (dx == 0 && dy == 0)
                            continue;
                        const Index m(ci.x() + dx, ci.y() + dy);
                        if (!g_.contains(m) || !passable(m))
                            continue;
                        // (The cells beside a diagonal move lie inside the grid when both of its ends do.)
                        if (dx != 0 && dy != 0 &&
                            (!passable(Index(ci.x() + dx, ci.y())) || !passable(Index(ci.x(), ci.y() + dy))))
                            continue;  // no corner cutting
                        const double nd = d + res * (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * cost(m);
                        const std::size_t l = g_.linear(m);
                        if (nd < distance_[l])
                        {
                            distance_[l] = nd;
                            parent_[l] = c;
                            open.emplace(nd + heuristic(m), nd, l);
                        }
                    }
            }
            return first;
        }

        /** \brief Cost [m] of the best path found to \a cell (infinity when not reached). */
        double distance(std::size_t cell) const
        {
            return distance_[cell];
        }

        /** \brief All distances of the last search, by linear index. */
        const std::vector<double> &distances() const
        {
            return distance_;
        }

        /** \brief Predecessor of \a cell on its best path (NONE for a source or an unreached cell). */
        std::size_t parent(std::size_t cell) const
        {
            return parent_[cell];
        }

        /** \brief The cells from a source to \a cell (empty when \a cell was not reached). */
        std::vector<std::size_t> pathTo(std::size_t cell) const
        {
            std::vector<std::size_t> cells;
            if (std::isinf(distance_[cell]))
                return cells;
            for (std::size_t c = cell; c != NONE; c = parent_[c])
                cells.push_back(c);
            std::reverse(cells.begin(), cells.end());
            return cells;
        }

    private:
        GridGeometry g_;
        std::vector<double> distance_;
        std::vector<std::size_t> parent_;
        std::vector<std::uint8_t> isTarget_;
        std::vector<Index> targetCells_;
    };
}  // namespace srm

#endif
