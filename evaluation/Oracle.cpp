/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Oracle.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/GridSearch.h"
#include "srm/RayTracing.h"

namespace srm::evaluation
{
    namespace
    {
        constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
        constexpr double kInf = std::numeric_limits<double>::infinity();


        std::string point(const Position &p)
        {
            return "(" + detail::formatNumber(p.x()) + ", " + detail::formatNumber(p.y()) + ")";
        }

        [[noreturn]] void invalidOption(const std::string &field, const std::string &value, const std::string &rule)
        {
            throw InvalidArgument("OracleOptions: " + field + " = " + value + " is invalid: " + rule);
        }

        void checkRadius(double robotRadius)
        {
            if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
                throw InvalidArgument("oracle: robotRadius = " + detail::formatNumber(robotRadius) +
                                      " is invalid: must be non-negative and finite [m]");
        }

        /** The start's cell; throws when the start is outside the grid or the robot does not fit there. */
        Index checkStart(const World &world, const Position &start, double robotRadius)
        {
            checkRadius(robotRadius);
            const GridGeometry &g = world.geometry();
            const auto cell = g.worldToCell(start);
            if (!cell)
                throw InvalidArgument("oracle: start " + point(start) + " is outside the grid " + point(g.origin) +
                                      " - " + point(g.maxCorner()));
            if (!world.discFits(start, robotRadius))
                throw InvalidArgument("oracle: the robot (robotRadius = " + detail::formatNumber(robotRadius) +
                                      " m) does not fit at start " + point(start) +
                                      " (clearance = " + detail::formatNumber(world.clearance(start)) + " m)");
            return *cell;
        }

        /** GridSearch over the cells with \a passable set. */
        std::size_t searchGrid(GridSearch &search, const std::vector<std::uint8_t> &passable, std::size_t source,
                               const std::vector<std::size_t> &targets = {})
        {
            const GridGeometry &g = search.geometry();
            return search.run({source}, [&](const Index &c) { return passable[g.linear(c)] != 0; }, targets);
        }

        int effectiveBeams(const OracleOptions &options, double resolution)
        {
            if (options.beams > 0)
                return options.beams;
            return std::max(8, static_cast<int>(std::ceil(kTwoPi * options.sensorRange / resolution)));
        }

        /** Reachable free cells seen by the rays from \a origin, appended to \a out without duplicates, using
            \a stamp (one entry per cell) with the value \a mark. */
        void castView(const World &world, const std::vector<std::uint8_t> &reachable, const Position &origin,
                      const OracleOptions &options, std::vector<std::uint32_t> &stamp, std::uint32_t mark,
                      std::vector<std::uint32_t> &out)
        {
            const GridGeometry &g = world.geometry();
            const int beams = effectiveBeams(options, g.resolution);
            const double step = kTwoPi / static_cast<double>(beams);
            for (int b = 0; b < beams; ++b)
            {
                const double a = step * static_cast<double>(b);
                const Position end = origin + options.sensorRange * Position(std::cos(a), std::sin(a));
                traverseSegment(g, origin, end,
                                [&](const Index &cell, double, double)
                                {
                                    const std::size_t i = g.linear(cell);
                                    if (world.isObstacle(cell))
                                        return false;
                                    if (reachable[i] != 0 && stamp[i] != mark)
                                    {
                                        stamp[i] = mark;
                                        out.push_back(static_cast<std::uint32_t>(i));
                                    }
                                    return true;
                                });
            }
        }
    }  // namespace

    namespace
    {
        std::vector<std::uint8_t> placementsFrom(const World &world, const Index &startCell, double robotRadius)
        {
            const GridGeometry &g = world.geometry();
            const std::size_t n = g.cellCount();
            std::vector<std::uint8_t> fits(n, 0);
            for (std::size_t i = 0; i < n; ++i)
            {
                const Index c = g.fromLinear(i);
                if (world.isFree(c) && world.discFits(g.cellCenter(c), robotRadius))
                    fits[i] = 1;
            }
            const std::size_t s = g.linear(startCell);
            fits[s] = 1;  // the robot stands there (it fits at the start itself)

            std::vector<std::uint8_t> result(n, 0);
            std::vector<std::size_t> stack{s};
            result[s] = 1;
            while (!stack.empty())
            {
                const Index c = g.fromLinear(stack.back());
                stack.pop_back();
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const Index nb(c.x() + dx, c.y() + dy);
                        if ((dx == 0 && dy == 0) || !g.contains(nb))
                            continue;
                        const std::size_t j = g.linear(nb);
                        if (fits[j] != 0 && result[j] == 0)
                        {
                            result[j] = 1;
                            stack.push_back(j);
                        }
                    }
            }
            return result;
        }

        std::vector<std::uint8_t> freeFrom(const World &world, std::vector<std::uint8_t> result)
        {
            const GridGeometry &g = world.geometry();
            std::vector<std::size_t> stack;
            for (std::size_t i = 0; i < result.size(); ++i)
                if (result[i] != 0)
                    stack.push_back(i);
            static constexpr int dx[4] = {1, -1, 0, 0};
            static constexpr int dy[4] = {0, 0, 1, -1};
            while (!stack.empty())
            {
                const Index c = g.fromLinear(stack.back());
                stack.pop_back();
                for (int k = 0; k < 4; ++k)
                {
                    const Index nb(c.x() + dx[k], c.y() + dy[k]);
                    if (!world.isFree(nb))  // false outside the grid too
                        continue;
                    const std::size_t j = g.linear(nb);
                    if (result[j] == 0)
                    {
                        result[j] = 1;
                        stack.push_back(j);
                    }
                }
            }
            return result;
        }
    }  // namespace

    std::vector<std::uint8_t> reachablePlacementCells(const World &world, const Position &start, double robotRadius)
    {
        return placementsFrom(world, checkStart(world, start, robotRadius), robotRadius);
    }

    std::vector<std::uint8_t> reachableFreeCells(const World &world, const Position &start, double robotRadius)
    {
        return freeFrom(world, reachablePlacementCells(world, start, robotRadius));
    }

    double reachableFreeArea(const World &world, const Position &start, double robotRadius)
    {
        const auto cells = reachableFreeCells(world, start, robotRadius);
        const auto count = static_cast<std::size_t>(std::count(cells.begin(), cells.end(), std::uint8_t{1}));
        return static_cast<double>(count) * world.geometry().cellArea();
    }

    std::vector<double> gridPathDistances(const GridGeometry &geometry, const std::vector<std::uint8_t> &passable,
                                          const Index &source)
    {
        if (passable.size() != geometry.cellCount())
            throw InvalidArgument("gridPathDistances: passable has " + std::to_string(passable.size()) +
                                  " cells, the grid " + std::to_string(geometry.cellCount()));
        const std::string cell = "(" + std::to_string(source.x()) + ", " + std::to_string(source.y()) + ")";
        if (!geometry.contains(source))
            throw InvalidArgument("gridPathDistances: source cell " + cell + " is outside the grid of " +
                                  std::to_string(geometry.width) + " x " + std::to_string(geometry.height) + " cells");
        if (passable[geometry.linear(source)] == 0)
            throw InvalidArgument("gridPathDistances: source cell " + cell + " is not passable");
        GridSearch search(geometry);
        searchGrid(search, passable, geometry.linear(source));
        return search.distances();
    }

    double openTourLength(const DistanceMatrix &distances, const std::vector<std::size_t> &order)
    {
        double length = 0.0;
        for (std::size_t k = 1; k < order.size(); ++k)
            length += distances[order[k - 1]][order[k]];
        return length;
    }

    std::vector<std::size_t> nearestNeighbourTour(const DistanceMatrix &distances, std::size_t first)
    {
        const std::size_t n = distances.size();
        for (std::size_t i = 0; i < n; ++i)
            if (distances[i].size() != n)
                throw InvalidArgument("nearestNeighbourTour: row " + std::to_string(i) + " has " +
                                      std::to_string(distances[i].size()) + " entries, expected " + std::to_string(n));
        if (n == 0)
            return {};
        if (first >= n)
            throw InvalidArgument("nearestNeighbourTour: first = " + std::to_string(first) + " is out of range for " +
                                  std::to_string(n) + " nodes");
        std::vector<std::size_t> order{first};
        std::vector<bool> visited(n, false);
        visited[first] = true;
        for (std::size_t k = 1; k < n; ++k)
        {
            const std::size_t cur = order.back();
            std::size_t best = n;
            for (std::size_t j = 0; j < n; ++j)
                if (!visited[j] && (best == n || distances[cur][j] < distances[cur][best]))
                    best = j;
            visited[best] = true;
            order.push_back(best);
        }
        return order;
    }

    std::size_t improveTourTwoOpt(const DistanceMatrix &distances, std::vector<std::size_t> &order)
    {
        const std::size_t n = order.size();
        std::size_t moves = 0;
        if (n < 3)
            return moves;
        const auto d = [&](std::size_t a, std::size_t b) { return distances[order[a]][order[b]]; };
        bool improved = true;
        while (improved)
        {
            improved = false;
            for (std::size_t i = 1; i + 1 < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j)
                {
                    // Reverse order[i..j]: edges (i-1, i) and (j, j+1) become (i-1, j) and (i, j+1).
                    const double before = d(i - 1, i) + (j + 1 < n ? d(j, j + 1) : 0.0);
                    const double after = d(i - 1, j) + (j + 1 < n ? d(i, j + 1) : 0.0);
                    if (after < before - 1e-12 * std::max(1.0, before))
                    {
                        std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i),
                                     order.begin() + static_cast<std::ptrdiff_t>(j) + 1);
                        ++moves;
                        improved = true;
                    }
                }
        }
        return moves;
    }

    OracleOptions OracleOptions::fromLaser(const LaserConfig &laser, double robotRadius)
    {
        OracleOptions o;
        o.robotRadius = robotRadius;
        o.sensorRange = laser.maxRange;
        o.beams = laser.beams;
        return o;
    }

    void OracleOptions::validate() const
    {
        if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
            invalidOption("robotRadius", detail::formatNumber(robotRadius), "must be non-negative and finite [m]");
        if (!(sensorRange > 0.0) || !std::isfinite(sensorRange))
            invalidOption("sensorRange", detail::formatNumber(sensorRange), "must be positive and finite [m]");
        if (beams < 0)
            invalidOption("beams", std::to_string(beams), "must be at least 1, or 0 for automatic");
        if (!(viewpointSpacing > 0.0) || !std::isfinite(viewpointSpacing))
            invalidOption("viewpointSpacing", detail::formatNumber(viewpointSpacing), "must be positive and finite [m]");
        if (!(coverageTarget > 0.0) || !(coverageTarget <= 1.0))
            invalidOption("coverageTarget", detail::formatNumber(coverageTarget), "must be in (0, 1]");
    }

    OracleResult computeOracleTour(const World &world, const Position &start, const OracleOptions &options)
    {
        const auto t0 = std::chrono::steady_clock::now();
        options.validate();
        const Index startCell = checkStart(world, start, options.robotRadius);
        const GridGeometry &g = world.geometry();
        const std::size_t n = g.cellCount();

        const std::vector<std::uint8_t> placements = placementsFrom(world, startCell, options.robotRadius);
        const std::vector<std::uint8_t> reachable = freeFrom(world, placements);
        OracleResult result;
        result.reachableCells =
            static_cast<std::size_t>(std::count(reachable.begin(), reachable.end(), std::uint8_t{1}));
        result.reachableArea = static_cast<double>(result.reachableCells) * g.cellArea();

        // (a) Candidates: per block of k x k cells, the reachable placement nearest the block's centre.
        const int block = std::max(1, static_cast<int>(std::lround(options.viewpointSpacing / g.resolution)));
        const int bw = (g.width + block - 1) / block, bh = (g.height + block - 1) / block;
        std::vector<std::int64_t> blockBest(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh), -1);
        std::vector<double> blockDist(blockBest.size(), kInf);
        for (std::size_t i = 0; i < n; ++i)
        {
            if (placements[i] == 0)
                continue;
            const Index c = g.fromLinear(i);
            const int bx = c.x() / block, by = c.y() / block;
            const double ex = (c.x() + 0.5) - (bx * block + 0.5 * block),
                         ey = (c.y() + 0.5) - (by * block + 0.5 * block);
            const std::size_t b =
                static_cast<std::size_t>(by) * static_cast<std::size_t>(bw) + static_cast<std::size_t>(bx);
            if (ex * ex + ey * ey < blockDist[b])
            {
                blockDist[b] = ex * ex + ey * ey;
                blockBest[b] = static_cast<std::int64_t>(i);
            }
        }
        std::vector<std::size_t> candidates;
        for (const std::int64_t i : blockBest)
            if (i >= 0)
                candidates.push_back(static_cast<std::size_t>(i));
        result.candidates = candidates.size();

        // Visibility of every candidate (and of the start, which counts first).
        std::vector<std::uint32_t> stamp(n, 0);
        std::vector<std::uint32_t> cover(n, 0);  // how many of the start and the chosen viewpoints see a cell
        {
            std::vector<std::uint32_t> view;
            castView(world, reachable, start, options, stamp, 1, view);
            for (const std::uint32_t i : view)
                cover[i] = 1;
            result.seenCells = view.size();
        }
        std::vector<std::vector<std::uint32_t>> views(candidates.size());
        for (std::size_t c = 0; c < candidates.size(); ++c)
        {
            castView(world, reachable, g.cellCenter(g.fromLinear(candidates[c])), options, stamp,
                     static_cast<std::uint32_t>(c + 2), views[c]);
            views[c].shrink_to_fit();
        }

        // (b) Lazy greedy set cover; stored gains are upper bounds (gains only shrink), so a popped candidate whose
        // fresh gain still beats the best stored one is the plain greedy choice (ties: lower index).
        const auto needed = static_cast<std::size_t>(
            std::ceil(options.coverageTarget * static_cast<double>(result.reachableCells) - 1e-9));
        using Entry = std::pair<std::size_t, std::size_t>;  // (gain, candidate)
        const auto worse = [](const Entry &a, const Entry &b)
        { return a.first != b.first ? a.first < b.first : a.second > b.second; };
        std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
        const auto gainOf = [&](std::size_t c)
        {
            std::size_t gain = 0;
            for (const std::uint32_t i : views[c])
                gain += cover[i] == 0 ? 1 : 0;
            return gain;
        };
        for (std::size_t c = 0; c < candidates.size(); ++c)
            queue.emplace(gainOf(c), c);
        std::vector<std::size_t> chosen;
        while (result.seenCells < needed && !queue.empty())
        {
            const Entry top = queue.top();
            queue.pop();
            const Entry fresh{gainOf(top.second), top.second};
            if (fresh.first == 0)
                continue;
            if (!queue.empty() && worse(fresh, queue.top()))
            {
                queue.push(fresh);
                continue;
            }
            chosen.push_back(fresh.second);
            for (const std::uint32_t i : views[fresh.second])
                if (cover[i]++ == 0)
                    ++result.seenCells;
        }
        // Redundancy pruning, latest choice first: drop a viewpoint when the others still reach the target.
        for (std::size_t k = chosen.size(); k-- > 0;)
        {
            const auto &view = views[chosen[k]];
            const auto unique = static_cast<std::size_t>(
                std::count_if(view.begin(), view.end(), [&](std::uint32_t i) { return cover[i] == 1; }));
            if (result.seenCells - unique < needed)
                continue;
            for (const std::uint32_t i : view)
                --cover[i];
            result.seenCells -= unique;
            chosen.erase(chosen.begin() + static_cast<std::ptrdiff_t>(k));
            ++result.prunedViewpoints;
        }
        result.coverage = result.reachableCells == 0
                              ? 1.0
                              : static_cast<double>(result.seenCells) / static_cast<double>(result.reachableCells);
        views.clear();
        result.seen.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i)
            result.seen[i] = cover[i] > 0 ? 1 : 0;

        // (c) Distances between tour nodes (0 the start's cell), then nearest neighbour + 2-opt.
        std::vector<std::size_t> nodes{g.linear(startCell)};
        for (const std::size_t c : chosen)
            nodes.push_back(candidates[c]);
        const std::size_t m = nodes.size();
        DistanceMatrix distances(m, std::vector<double>(m, 0.0));
        GridSearch search(g);
        for (std::size_t a = 0; a + 1 < m; ++a)
        {
            std::vector<std::size_t> targets(nodes.begin() + static_cast<std::ptrdiff_t>(a) + 1, nodes.end());
            std::sort(targets.begin(), targets.end());
            targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
            searchGrid(search, placements, nodes[a], targets);  // ends once all of them are settled
            for (std::size_t b = a + 1; b < m; ++b)
                distances[a][b] = distances[b][a] = search.distance(nodes[b]);
        }
        std::vector<std::size_t> order = nearestNeighbourTour(distances, 0);
        result.twoOptMoves = improveTourTwoOpt(distances, order);
        result.tourLength = openTourLength(distances, order);
        for (const std::size_t o : order)
        {
            const Index c = g.fromLinear(nodes[o]);
            result.viewpointCells.push_back(c);
            result.viewpoints.push_back(o == 0 ? start : g.cellCenter(c));
        }

        if (options.computePath)
        {
            result.path.push_back(g.cellCenter(startCell));
            for (std::size_t s = 1; s < m; ++s)
            {
                const std::size_t from = nodes[order[s - 1]], to = nodes[order[s]];
                searchGrid(search, placements, from, {to});
                const std::vector<std::size_t> leg = search.pathTo(to);
                for (std::size_t k = 1; k < leg.size(); ++k)  // leg[0] is from, already on the path
                    result.path.push_back(g.cellCenter(g.fromLinear(leg[k])));
            }
        }
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return result;
    }
}  // namespace srm::evaluation
