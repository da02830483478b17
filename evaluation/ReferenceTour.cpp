/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/ReferenceTour.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/GridSearch.h"
#include "srm/RayTracing.h"

namespace srm::evaluation
{
    namespace magic
    {
        /** \brief Views of path cells are cached as runs of consecutive cell indices (8 bytes a run); the whole
            cache is emptied when it holds more runs than this (64 MB), and views are cast again as needed. */
        constexpr std::size_t VIEW_CACHE_RUNS = std::size_t{8} << 20;
        /** \brief A local-search move must shorten the tour by more than this [m]. */
        constexpr double MIN_GAIN = 1e-9;
        /** \brief Longest run of consecutive viewpoints an or-opt move relocates. */
        constexpr std::size_t OR_OPT_SEGMENT = 3;
        /** \brief 2-opt and or-opt moves create a leg from a node to one of its this many nearest nodes. */
        constexpr std::size_t NEIGHBOURS = 8;
        /** \brief Fixed cost of a viewpoint in the construction's score, so that a candidate next to the path
            with a few unseen cells does not win over one with many a little farther away [m]. */
        constexpr double VIEWPOINT_COST = 2.0;
        /** \brief The construction's lazy queue is rebuilt after this many insertions. */
        constexpr std::size_t REBUILD_EVERY = 8;
    }  // namespace magic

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
            throw InvalidArgument("ReferenceTourOptions: " + field + " = " + value + " is invalid: " + rule);
        }

        void checkRadius(double robotRadius)
        {
            if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
                throw InvalidArgument("reference tour: robotRadius = " + detail::formatNumber(robotRadius) +
                                      " is invalid: must be non-negative and finite [m]");
        }

        /** The start's cell; throws when the start is outside the grid or the robot does not fit there. */
        Index checkStart(const World &world, const Position &start, double robotRadius)
        {
            checkRadius(robotRadius);
            const GridGeometry &g = world.geometry();
            const auto cell = g.worldToCell(start);
            if (!cell)
                throw InvalidArgument("reference tour: start " + point(start) + " is outside the grid " + point(g.origin) +
                                      " - " + point(g.maxCorner()));
            if (!world.discFits(start, robotRadius))
                throw InvalidArgument("reference tour: the robot (robotRadius = " + detail::formatNumber(robotRadius) +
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

        int effectiveBeams(const ReferenceTourOptions &options, double resolution)
        {
            if (options.beams > 0)
                return options.beams;
            return std::max(8, static_cast<int>(std::ceil(kTwoPi * options.sensorRange / resolution)));
        }

        /** Reachable free cells seen by the rays from \a origin, appended to \a out without duplicates, using
            \a stamp (one entry per cell) with the value \a mark. */
        void castView(const World &world, const std::vector<std::uint8_t> &reachable, const Position &origin,
                      const ReferenceTourOptions &options, std::vector<std::uint32_t> &stamp, std::uint32_t mark,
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
        /** The cells of \a passable (non-zero) reached from \a source by 8-neighbour steps; with \a cornerRule a
            diagonal step only when both cells beside it are passable too (GridSearch's moves). */
        std::vector<std::uint8_t> floodFill(const GridGeometry &g, const std::vector<std::uint8_t> &passable,
                                            std::size_t source, bool cornerRule)
        {
            std::vector<std::uint8_t> result(passable.size(), 0);
            const auto ok = [&](int x, int y)
            { return g.contains(Index(x, y)) && passable[g.linear(Index(x, y))] != 0; };
            std::vector<std::size_t> stack{source};
            result[source] = 1;
            while (!stack.empty())
            {
                const Index c = g.fromLinear(stack.back());
                stack.pop_back();
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                    {
                        const int x = c.x() + dx, y = c.y() + dy;
                        if ((dx == 0 && dy == 0) || !ok(x, y) ||
                            (cornerRule && dx != 0 && dy != 0 && (!ok(x, c.y()) || !ok(c.x(), y))))
                            continue;
                        const std::size_t j = g.linear(Index(x, y));
                        if (result[j] == 0)
                        {
                            result[j] = 1;
                            stack.push_back(j);
                        }
                    }
            }
            return result;
        }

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

            return floodFill(g, fits, s, false);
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

    ReferenceTourOptions ReferenceTourOptions::fromLaser(const LaserConfig &laser, double robotRadius)
    {
        ReferenceTourOptions o;
        o.robotRadius = robotRadius;
        o.sensorRange = laser.maxRange;
        o.beams = laser.beams;
        return o;
    }

    void ReferenceTourOptions::validate() const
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
        if (improvementRounds < 0)
            invalidOption("improvementRounds", std::to_string(improvementRounds), "must be non-negative");
    }

    namespace
    {
        /** A set of cells as sorted, disjoint, non-adjacent runs of consecutive linear indices. */
        struct Run
        {
            std::uint32_t first, count;
        };
        using Runs = std::vector<Run>;

        /** \a a united with \a b, into \a out (a linear merge). */
        void unite(const Runs &a, const Runs &b, Runs &out)
        {
            out.clear();
            std::size_t i = 0, j = 0;
            while (i < a.size() || j < b.size())
            {
                const Run r = (j == b.size() || (i < a.size() && a[i].first <= b[j].first)) ? a[i++] : b[j++];
                if (!out.empty() && out.back().first + out.back().count >= r.first)
                    out.back().count =
                        std::max(out.back().first + out.back().count, r.first + r.count) - out.back().first;
                else
                    out.push_back(r);
            }
        }

        /** Views of cells: the reachable free cells the rays from a cell's centre see (castView() from that
            centre), cached as runs.

            The rays from a cell centre visit the same cells relative to it whatever the cell (the grid is
            translation invariant; up to rounding far below the 1e-9 cell of traverseSegment()'s corner test), so
            they are traced once, with traverseSegment() on a grid of the same resolution, and merged into a prefix
            tree (neighbouring rays share their first cells). The tree is stored in preorder with, per node, its
            offset in a padded copy of the grid's cell states, its bit in a window around the origin, and the index
            just past its subtree: a cast walks the array and skips a subtree at an obstacle cell, which stops every
            ray through that cell where castView() stops it. */
        class ViewCache
        {
        public:
            ViewCache(const GridGeometry &g, const std::vector<std::uint8_t> &obstacles,
                      const std::vector<std::uint8_t> &reachable, double range, int beams)
              : g_(g), radius_(static_cast<int>(std::ceil(range / g.resolution)) + 2), slot_(g.cellCount(), -1)
            {
                const int k = radius_;
                side_ = static_cast<std::size_t>(2 * k + 1);
                words_ = (side_ + 63) / 64;
                window_.assign(side_ * words_, 0);
                // Cell states with a border of k obstacle cells: 0 obstacle (or outside), 1 free, 2 reachable.
                pitch_ = static_cast<std::size_t>(g.width + 2 * k);
                state_.assign(pitch_ * static_cast<std::size_t>(g.height + 2 * k), 0);
                for (int y = 0; y < g.height; ++y)
                    for (int x = 0; x < g.width; ++x)
                    {
                        const std::size_t i = g.linear(Index(x, y));
                        state_[padded(x, y)] = obstacles[i] != 0 ? 0 : (reachable[i] != 0 ? 2 : 1);
                    }

                GridGeometry ref;
                ref.resolution = g.resolution;
                ref.width = ref.height = 2 * k + 1;
                ref.origin = Position(-(k + 0.5) * g.resolution, -(k + 0.5) * g.resolution);  // cell (k, k) at 0
                struct Node
                {
                    int dx, dy;
                    std::int32_t child, sibling;
                };
                std::vector<Node> tree{{0, 0, -1, -1}};  // the root: the origin's own cell
                const double step = kTwoPi / static_cast<double>(beams);
                for (int b = 0; b < beams; ++b)
                {
                    const double a = step * static_cast<double>(b);
                    const Position end = Position(0.0, 0.0) + range * Position(std::cos(a), std::sin(a));
                    std::int32_t node = -1;
                    traverseSegment(ref, Position(0.0, 0.0), end,
                                    [&](const Index &c, double, double)
                                    {
                                        if (node < 0)
                                        {
                                            node = 0;
                                            return true;
                                        }
                                        const int dx = c.x() - k, dy = c.y() - k;
                                        std::int32_t child = tree[static_cast<std::size_t>(node)].child;
                                        while (child >= 0 && (tree[static_cast<std::size_t>(child)].dx != dx ||
                                                              tree[static_cast<std::size_t>(child)].dy != dy))
                                            child = tree[static_cast<std::size_t>(child)].sibling;
                                        if (child < 0)
                                        {
                                            child = static_cast<std::int32_t>(tree.size());
                                            tree.push_back({dx, dy, -1, tree[static_cast<std::size_t>(node)].child});
                                            tree[static_cast<std::size_t>(node)].child = child;
                                        }
                                        node = child;
                                        return true;
                                    });
                }
                // Preorder, children after their parent; a node's skip is set once its subtree is written.
                offset_.reserve(tree.size());
                bit_.reserve(tree.size());
                skip_.assign(tree.size(), 0);
                std::vector<std::uint32_t> position(tree.size(), 0);
                std::vector<std::pair<std::int32_t, bool>> stack{{0, false}};
                while (!stack.empty())
                {
                    const auto [node, done] = stack.back();
                    stack.pop_back();
                    const auto u = static_cast<std::size_t>(node);
                    if (done)
                    {
                        skip_[position[u]] = static_cast<std::uint32_t>(offset_.size());
                        continue;
                    }
                    position[u] = static_cast<std::uint32_t>(offset_.size());
                    offset_.push_back(static_cast<std::ptrdiff_t>(tree[u].dy) * static_cast<std::ptrdiff_t>(pitch_) +
                                      tree[u].dx);
                    bit_.push_back(static_cast<std::uint32_t>(static_cast<std::size_t>(tree[u].dy + k) * words_ * 64 +
                                                              static_cast<std::size_t>(tree[u].dx + k)));
                    stack.emplace_back(node, true);
                    for (std::int32_t c = tree[u].child; c >= 0; c = tree[static_cast<std::size_t>(c)].sibling)
                        stack.emplace_back(c, false);
                }
            }

            /** Number of views cast (cache misses). */
            std::size_t viewsCast() const
            {
                return viewsCast_;
            }

            /** The reachable free cells seen from the centre of \a cell; valid until the next call. */
            const Runs &view(std::size_t cell)
            {
                if (slot_[cell] >= 0)
                    return views_[static_cast<std::size_t>(slot_[cell])];
                if (storedRuns_ > magic::VIEW_CACHE_RUNS)
                {
                    for (const std::size_t c : cachedCells_)
                        slot_[c] = -1;
                    cachedCells_.clear();
                    views_.clear();
                    storedRuns_ = 0;
                }
                slot_[cell] = static_cast<std::int32_t>(views_.size());
                cachedCells_.push_back(cell);
                views_.emplace_back();
                cast(cell, views_.back());
                storedRuns_ += views_.back().size();
                return views_.back();
            }

            /** The union of the views of \a cells. */
            Runs unionOf(const std::vector<std::uint32_t> &cells)
            {
                Runs acc, tmp;
                for (const std::uint32_t c : cells)
                {
                    unite(acc, view(c), tmp);
                    acc.swap(tmp);
                }
                acc.shrink_to_fit();
                return acc;
            }

        private:
            std::size_t padded(int x, int y) const
            {
                return static_cast<std::size_t>(y + radius_) * pitch_ + static_cast<std::size_t>(x + radius_);
            }

            void cast(std::size_t cell, Runs &out)
            {
                ++viewsCast_;
                std::fill(window_.begin(), window_.end(), 0);
                const Index o = g_.fromLinear(cell);
                const std::uint8_t *base = state_.data() + padded(o.x(), o.y());
                const std::size_t n = offset_.size();
                for (std::size_t i = 0; i < n;)
                {
                    const std::uint8_t s = base[offset_[i]];
                    if (s == 0)
                    {
                        i = skip_[i];
                        continue;
                    }
                    if (s == 2)
                        window_[bit_[i] >> 6] |= std::uint64_t{1} << (bit_[i] & 63);
                    ++i;
                }
                // Runs, row by row (window row r is grid row o.y() - radius + r).
                const auto width = static_cast<std::int64_t>(g_.width);
                for (std::size_t r = 0; r < side_; ++r)
                {
                    const std::int64_t y = o.y() - radius_ + static_cast<std::int64_t>(r);
                    const std::int64_t rowFirst = y * width + o.x() - radius_;  // linear index of window column 0
                    for (std::size_t w = 0; w < words_; ++w)
                    {
                        std::uint64_t word = window_[r * words_ + w];
                        while (word != 0)
                        {
                            const int b = __builtin_ctzll(word);
                            const std::uint64_t rest = ~(word >> b);
                            const int len = rest == 0 ? 64 - b : std::min(64 - b, __builtin_ctzll(rest));
                            const auto l = static_cast<std::uint32_t>(rowFirst + static_cast<std::int64_t>(w * 64) + b);
                            if (!out.empty() && out.back().first + out.back().count == l)
                                out.back().count += static_cast<std::uint32_t>(len);
                            else
                                out.push_back({l, static_cast<std::uint32_t>(len)});
                            word = len + b >= 64 ? 0 : word & ~(((std::uint64_t{1} << len) - 1) << b);
                        }
                    }
                }
                out.shrink_to_fit();
            }

            const GridGeometry &g_;
            int radius_;
            std::size_t side_{0}, words_{0}, pitch_{0};
            std::vector<std::uint8_t> state_;
            std::vector<std::ptrdiff_t> offset_;
            std::vector<std::uint32_t> bit_, skip_;
            std::vector<std::uint64_t> window_;
            std::vector<std::int32_t> slot_;
            std::vector<Runs> views_;
            std::vector<std::size_t> cachedCells_;
            std::size_t storedRuns_{0};
            std::size_t viewsCast_{0};
        };

        /** What a path sees: per reachable free cell, how many of the path's parts see it (a part: a leg, with the
            union of the views of its cells, or the start's own view). */
        class Coverage
        {
        public:
            explicit Coverage(std::size_t cells) : seenBy_(cells, 0)
            {
            }

            /** Number of reachable free cells seen. */
            std::size_t seen() const
            {
                return seen_;
            }

            bool isSeen(std::size_t cell) const
            {
                return seenBy_[cell] != 0;
            }

            void add(const Runs &runs)
            {
                for (const Run &r : runs)
                    for (std::uint32_t i = r.first; i < r.first + r.count; ++i)
                        seen_ += seenBy_[i]++ == 0 ? 1 : 0;
            }

            void remove(const Runs &runs)
            {
                for (const Run &r : runs)
                    for (std::uint32_t i = r.first; i < r.first + r.count; ++i)
                        seen_ -= --seenBy_[i] == 0 ? 1 : 0;
            }

            /** Cells of \a runs not seen yet. */
            std::size_t gain(const Runs &runs) const
            {
                std::size_t n = 0;
                for (const Run &r : runs)
                    for (std::uint32_t i = r.first; i < r.first + r.count; ++i)
                        n += seenBy_[i] == 0 ? 1 : 0;
                return n;
            }

        private:
            std::vector<std::uint32_t> seenBy_;
            std::size_t seen_{0};
        };

        /** A tour leg: the grid path between two cells (GridSearch over the drivable cells) shortened by line of
            sight, as a polyline through cell centres. */
        struct Leg
        {
            std::vector<std::uint32_t> vertices;  ///< corners (cells; the polyline runs through their centres)
            std::vector<std::uint32_t> cells;     ///< the cells the polyline passes through, in order
            double length{0.0};                   ///< [m]
            Runs seen;                            ///< the union of the views of cells, once seenReady
            bool seenReady{false};
        };

        /** A leg of a tour, used in one direction. */
        struct LegRef
        {
            Leg *leg{nullptr};
            bool reversed{false};  ///< used from its last vertex to its first

            double length() const
            {
                return leg == nullptr ? 0.0 : leg->length;
            }
        };

        /** Legs between cells, computed once per pair and stored from the smaller cell index to the larger (a leg
            and its reverse are the same polyline). */
        class LegBuilder
        {
        public:
            LegBuilder(const GridGeometry &g, const std::vector<std::uint8_t> &drivable, ViewCache &views)
              : g_(g)
              , drivable_(drivable)
              , views_(views)
              , search_(g)
              , trees_(2, GridSearch(g))
              , stamp_(g.cellCount(), 0)
            {
            }

            /** Shortest-path trees from (up to two) \a sources to \a targets: until the next call, get() takes the
                grid path of a leg between a source and a target from them instead of searching again. */
            void plant(const std::vector<std::size_t> &sources, const std::vector<std::uint32_t> &targets)
            {
                treeTargets_.assign(targets.begin(), targets.end());
                std::sort(treeTargets_.begin(), treeTargets_.end());
                treeTargets_.erase(std::unique(treeTargets_.begin(), treeTargets_.end()), treeTargets_.end());
                for (std::size_t k = 0; k < trees_.size(); ++k)
                {
                    treeSource_[k] = k < sources.size() ? sources[k] : GridSearch::NONE;
                    if (treeSource_[k] != GridSearch::NONE)
                        searchGrid(trees_[k], drivable_, treeSource_[k], treeTargets_);
                }
            }

            LegRef get(std::size_t from, std::size_t to)
            {
                const std::size_t a = std::min(from, to), b = std::max(from, to);
                const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
                auto it = cache_.find(key);
                if (it == cache_.end())
                    it = cache_.emplace(key, compute(a, b)).first;
                return {&it->second, from > to};
            }

            /** What \a leg sees (computed on first use: most legs are only measured). */
            const Runs &seen(const LegRef &leg)
            {
                if (!leg.leg->seenReady)
                {
                    leg.leg->seen = views_.unionOf(leg.leg->cells);
                    leg.leg->seenReady = true;
                }
                return leg.leg->seen;
            }

            /** Whether the segment between the centres of two cells visits drivable cells only (traversed
                either way round). */
            bool lineOfSight(std::size_t a, std::size_t b) const
            {
                const auto ok = [&](const Index &c, double, double) { return drivable_[g_.linear(c)] != 0; };
                return traverseSegment(g_, centre(a), centre(b), ok) && traverseSegment(g_, centre(b), centre(a), ok);
            }

            GridSearch &search()
            {
                return search_;
            }

        private:
            Position centre(std::size_t cell) const
            {
                return g_.cellCenter(g_.fromLinear(cell));
            }

            Leg compute(std::size_t from, std::size_t to)
            {
                Leg leg;
                std::vector<std::size_t> path{from};
                bool backwards = false;  // path runs from `to` to `from` (pulled from a tree's source)
                if (from != to)
                {
                    const auto planted = [&](std::size_t c)
                    { return std::binary_search(treeTargets_.begin(), treeTargets_.end(), c); };
                    path.clear();
                    for (std::size_t k = 0; k < trees_.size() && path.empty(); ++k)
                    {
                        if (treeSource_[k] == from && planted(to))
                            path = trees_[k].pathTo(to);
                        else if (treeSource_[k] == to && planted(from))
                        {
                            path = trees_[k].pathTo(from);
                            backwards = true;
                        }
                    }
                    if (path.empty())
                    {
                        searchGrid(search_, drivable_, from, {to});
                        path = search_.pathTo(to);
                    }
                    if (path.empty())
                        throw InvalidArgument("reference tour: internal error, no grid path between drivable cells");
                }
                // Greedy string pulling: from each corner, the farthest path cell in sight (found by doubling,
                // then bisection), so the leg needs O(log n) sight checks per corner.
                std::vector<std::size_t> corners{path.front()};
                for (std::size_t i = 0; i + 1 < path.size();)
                {
                    std::size_t good = i + 1, bad = path.size();  // path[i + 1] is a grid step: always in sight
                    for (std::size_t step = 1; good + 1 < path.size();)
                    {
                        const std::size_t j = std::min(good + step, path.size() - 1);
                        if (!lineOfSight(path[i], path[j]))
                        {
                            bad = j;
                            break;
                        }
                        good = j;
                        step *= 2;
                    }
                    while (bad - good > 1)
                    {
                        const std::size_t mid = good + (bad - good) / 2;
                        (lineOfSight(path[i], path[mid]) ? good : bad) = mid;
                    }
                    corners.push_back(path[good]);
                    i = good;
                }
                // Then drop corners whose neighbours see each other, until none can be.
                for (bool changed = true; changed && corners.size() > 2;)
                {
                    changed = false;
                    for (std::size_t k = 1; k + 1 < corners.size();)
                    {
                        if (lineOfSight(corners[k - 1], corners[k + 1]))
                        {
                            corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(k));
                            changed = true;
                        }
                        else
                            ++k;
                    }
                }
                if (backwards)
                    std::reverse(corners.begin(), corners.end());
                for (const std::size_t c : corners)
                    leg.vertices.push_back(static_cast<std::uint32_t>(c));
                // The cells, each once: those traverseSegment() visits along each segment, either way round.
                if (++mark_ == 0)
                {
                    std::fill(stamp_.begin(), stamp_.end(), 0);
                    mark_ = 1;
                }
                const auto visit = [&](const Index &c, double, double)
                {
                    const std::size_t l = g_.linear(c);
                    if (stamp_[l] != mark_)
                    {
                        stamp_[l] = mark_;
                        leg.cells.push_back(static_cast<std::uint32_t>(l));
                    }
                    return true;
                };
                visit(g_.fromLinear(from), 0.0, 0.0);
                for (std::size_t k = 1; k < corners.size(); ++k)
                {
                    const Position a = centre(corners[k - 1]), b = centre(corners[k]);
                    leg.length += (b - a).norm();
                    traverseSegment(g_, a, b, visit);
                    traverseSegment(g_, b, a, visit);
                }
                leg.cells.shrink_to_fit();
                return leg;
            }

            const GridGeometry &g_;
            const std::vector<std::uint8_t> &drivable_;
            ViewCache &views_;
            GridSearch search_;
            std::vector<GridSearch> trees_;
            std::array<std::size_t, 2> treeSource_{GridSearch::NONE, GridSearch::NONE};
            std::vector<std::size_t> treeTargets_;
            std::unordered_map<std::uint64_t, Leg> cache_;
            std::vector<std::uint32_t> stamp_;
            std::uint32_t mark_{0};
        };

        /** Drivable cells: the placements reached from \a source by GridSearch's moves (8-neighbour steps, a
            diagonal one only when both cells beside it are placements too), the cells a tour can use. */
        std::vector<std::uint8_t> drivableFrom(const GridGeometry &g, const std::vector<std::uint8_t> &placements,
                                               std::size_t source)
        {
            return floodFill(g, placements, source, true);
        }

        /** Grid distance from every drivable cell to the nearest cell of a path [m] (GridSearch's moves), kept up to
            date as cells join the path. Cells that leave it (the leg an insertion splits) are not forgotten, so it is
            an estimate, a little low, for the construction's score only. */
        class PathDistance
        {
        public:
            PathDistance(const GridGeometry &g, const std::vector<std::uint8_t> &drivable)
              : g_(g), drivable_(drivable), distance_(g.cellCount(), std::numeric_limits<float>::infinity())
            {
            }

            double at(std::size_t cell) const
            {
                return static_cast<double>(distance_[cell]);
            }

            /** The cells \a cells join the path. */
            void relax(const std::vector<std::uint32_t> &cells)
            {
                using Item = std::pair<float, std::uint32_t>;
                std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
                for (const std::uint32_t c : cells)
                    if (distance_[c] > 0.0f)
                    {
                        distance_[c] = 0.0f;
                        open.emplace(0.0f, c);
                    }
                const auto res = static_cast<float>(g_.resolution);
                const auto diag = static_cast<float>(std::sqrt(2.0) * g_.resolution);
                const auto ok = [&](int x, int y)
                { return x >= 0 && y >= 0 && x < g_.width && y < g_.height && drivable_[g_.linear(Index(x, y))] != 0; };
                while (!open.empty())
                {
                    const auto [d, c] = open.top();
                    open.pop();
                    if (d > distance_[c])
                        continue;
                    const Index ci = g_.fromLinear(c);
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const int x = ci.x() + dx, y = ci.y() + dy;
                            if ((dx == 0 && dy == 0) || !ok(x, y) ||
                                (dx != 0 && dy != 0 && (!ok(x, ci.y()) || !ok(ci.x(), y))))
                                continue;
                            const float nd = d + (dx != 0 && dy != 0 ? diag : res);
                            const auto l = static_cast<std::uint32_t>(g_.linear(Index(x, y)));
                            if (nd < distance_[l])
                            {
                                distance_[l] = nd;
                                open.emplace(nd, l);
                            }
                        }
                }
            }

        private:
            const GridGeometry &g_;
            const std::vector<std::uint8_t> &drivable_;
            std::vector<float> distance_;
        };

        /** The tour under construction and local search: nodes (cells; node 0 the start's) and the legs between
            consecutive ones, with the coverage of the path kept up to date. */
        class Tour
        {
        public:
            Tour(const GridGeometry &g, const std::vector<std::uint8_t> &drivable, Coverage &coverage,
                 LegBuilder &legs, std::size_t startCell)
              : g_(g), drivable_(drivable), coverage_(coverage), legs_(legs), nodes_{startCell}
            {
            }

            const std::vector<std::size_t> &nodes() const
            {
                return nodes_;
            }

            const std::vector<LegRef> &legs() const
            {
                return tourLegs_;
            }

            double length() const
            {
                double l = 0.0;
                for (const LegRef &r : tourLegs_)
                    l += r.length();
                return l;
            }

            /** The cells needed for a move to be kept. */
            std::size_t needed{0};
            std::size_t dropped{0}, moved{0}, twoOpt{0}, orOpt{0};

            /** Insert \a cell where it lengthens the tour least of two options: splitting the leg that passes
                nearest to it (the cheapest detour, up to the search's rounding), or appending it at the end. */
            std::vector<LegRef> insert(std::size_t cell)
            {
                const std::size_t m = nodes_.size();
                std::vector<LegRef> added;
                std::vector<std::size_t> next = nodes_;
                LegRef append = legs_.get(nodes_.back(), cell);
                double best = append.length();
                added = {append};
                next.push_back(cell);
                std::size_t split = m;  // leg index to split; m for "append"
                if (m > 1)
                {
                    // The leg nearest to the cell: Dijkstra from it to the first path cell.
                    std::vector<std::size_t> targets;
                    for (const LegRef &r : tourLegs_)
                        for (const std::uint32_t c : r.leg->cells)
                            targets.push_back(c);
                    std::sort(targets.begin(), targets.end());
                    targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
                    const std::size_t hit = legs_.search().run(
                        {cell}, [&](const Index &c) { return drivable_[g_.linear(c)] != 0; },
                        targets, 1);
                    for (std::size_t k = 0; k < tourLegs_.size() && hit != GridSearch::NONE; ++k)
                    {
                        const auto &cells = tourLegs_[k].leg->cells;
                        if (std::find(cells.begin(), cells.end(), static_cast<std::uint32_t>(hit)) == cells.end())
                            continue;
                        const LegRef a = legs_.get(nodes_[k], cell), b = legs_.get(cell, nodes_[k + 1]);
                        const double cost = a.length() + b.length() - tourLegs_[k].length();
                        if (cost < best)
                        {
                            best = cost;
                            split = k;
                            added = {a, b};
                        }
                        break;
                    }
                }
                std::vector<LegRef> removed;
                if (split < m)
                {
                    removed.push_back(tourLegs_[split]);
                    next = nodes_;
                    next.insert(next.begin() + static_cast<std::ptrdiff_t>(split) + 1, cell);
                }
                for (const LegRef &r : added)
                    coverage_.add(legs_.seen(r));
                for (const LegRef &r : removed)
                    coverage_.remove(legs_.seen(r));
                setNodes(std::move(next));
                return added;
            }

            /** One round of local search; true when the tour changed. */
            bool improve()
            {
                bool changed = dropPass();
                changed = twoOptPass() || changed;
                changed = orOptPass() || changed;
                if (!changed)  // the most expensive pass, once the others have settled
                    changed = movePass();
                return changed;
            }

        private:
            double distance(std::size_t a, std::size_t b) const
            {
                const Index ca = g_.fromLinear(a), cb = g_.fromLinear(b);
                return g_.resolution *
                       std::hypot(static_cast<double>(ca.x() - cb.x()), static_cast<double>(ca.y() - cb.y()));
            }

            /** Whether \a b is one of the magic::NEIGHBOURS nodes nearest to \a a (straight-line distance; fewer
                than that many nodes are nearer to \a a than \a b). */
            bool close(std::size_t a, std::size_t b)
            {
                auto it = reach_.find(a);
                if (it == reach_.end())
                {
                    // The distance of a's magic::NEIGHBOURS-th nearest other node (infinite when there are fewer).
                    std::vector<double> d;
                    for (const std::size_t c : nodes_)
                        if (c != a)
                            d.push_back(distance(a, c));
                    double r = kInf;
                    if (d.size() >= magic::NEIGHBOURS)
                    {
                        std::nth_element(d.begin(), d.begin() + magic::NEIGHBOURS - 1, d.end());
                        r = d[magic::NEIGHBOURS - 1];
                    }
                    it = reach_.emplace(a, r).first;
                }
                return distance(a, b) <= it->second;
            }

            /** Whether a move that replaces the legs \a removed by \a added shortens the tour and keeps the
                coverage. When it does and \a commit, it is applied (the nodes become \a next); otherwise
                everything stays as it was. */
            bool tryMove(const std::vector<LegRef> &added, const std::vector<LegRef> &removed,
                         std::vector<std::size_t> next, bool commit = true, double minGain = magic::MIN_GAIN)
            {
                double delta = 0.0;
                for (const LegRef &r : added)
                    delta += r.length();
                for (const LegRef &r : removed)
                    delta -= r.length();
                if (!(delta < -minGain))
                    return false;
                for (const LegRef &r : added)
                    coverage_.add(legs_.seen(r));
                for (const LegRef &r : removed)
                    coverage_.remove(legs_.seen(r));
                const bool ok = coverage_.seen() >= needed;
                if (ok && commit)
                {
                    setNodes(std::move(next));
                    return true;
                }
                for (const LegRef &r : removed)
                    coverage_.add(legs_.seen(r));
                for (const LegRef &r : added)
                    coverage_.remove(legs_.seen(r));
                return ok;
            }

            void setNodes(std::vector<std::size_t> next)
            {
                nodes_ = std::move(next);
                reach_.clear();
                tourLegs_.clear();
                for (std::size_t k = 1; k < nodes_.size(); ++k)
                    tourLegs_.push_back(legs_.get(nodes_[k - 1], nodes_[k]));
            }

            /** Drop a viewpoint, its predecessor going straight to its successor (latest first). */
            bool dropPass()
            {
                bool changed = false;
                for (std::size_t k = nodes_.size() - 1; k >= 1 && k < nodes_.size(); --k)
                {
                    const bool last = k + 1 == nodes_.size();
                    std::vector<LegRef> removed{tourLegs_[k - 1]}, added;
                    if (!last)
                    {
                        removed.push_back(tourLegs_[k]);
                        added.push_back(legs_.get(nodes_[k - 1], nodes_[k + 1]));
                    }
                    std::vector<std::size_t> next = nodes_;
                    next.erase(next.begin() + static_cast<std::ptrdiff_t>(k));
                    if (tryMove(added, removed, std::move(next)))
                    {
                        ++dropped;
                        changed = true;
                    }
                }
                return changed;
            }

            /** Move a viewpoint along one of its legs, towards its predecessor or its successor, as far as the
                coverage allows (bisection over the leg's cells). */
            bool movePass()
            {
                bool changed = false;
                for (std::size_t k = 1; k < nodes_.size(); ++k)
                    for (int side = 0; side < 2; ++side)
                    {
                        const bool last = k + 1 == nodes_.size();
                        if (side == 1 && last)
                            continue;
                        // The leg's cells ordered from the viewpoint away (towards the other end).
                        const LegRef leg = side == 0 ? tourLegs_[k - 1] : tourLegs_[k];
                        std::vector<std::uint32_t> cells = leg.leg->cells;
                        if ((side == 0) != leg.reversed)
                            std::reverse(cells.begin(), cells.end());  // now cells.front() is the viewpoint
                        if (cells.size() < 3)
                            continue;
                        const double before = tourLegs_[k - 1].length() + (last ? 0.0 : tourLegs_[k].length());
                        const auto candidate = [&](std::size_t t, bool commit)
                        {
                            const std::size_t c = cells[t];
                            const double bound =
                                distance(nodes_[k - 1], c) + (last ? 0.0 : distance(c, nodes_[k + 1]));
                            if (bound >= before - g_.resolution)
                                return false;  // legs are never shorter than straight lines
                            std::vector<LegRef> added{legs_.get(nodes_[k - 1], c)};
                            std::vector<LegRef> removed{tourLegs_[k - 1]};
                            if (!last)
                            {
                                added.push_back(legs_.get(c, nodes_[k + 1]));
                                removed.push_back(tourLegs_[k]);
                            }
                            std::vector<std::size_t> next = nodes_;
                            next[k] = c;
                            return tryMove(added, removed, std::move(next), commit, g_.resolution);
                        };
                        // A move tried before between the same neighbours is not tried again.
                        const std::array<std::size_t, 4> key{nodes_[k - 1], nodes_[k], last ? nodes_[k] : nodes_[k + 1],
                                                             static_cast<std::size_t>(side)};
                        if (!failedMoves_.insert(key).second)
                            continue;
                        legs_.plant({nodes_[k - 1], last ? GridSearch::NONE : nodes_[k + 1]}, cells);
                        // Bisection for the farthest feasible cell (0 is the viewpoint itself, feasible; the far end
                        // is the drop, tried already). Feasibility is not monotone along the leg: this finds a
                        // boundary, not necessarily the farthest.
                        std::size_t good = 0, bad = cells.size() - 1;
                        while (bad - good > 1)
                        {
                            const std::size_t mid = good + (bad - good) / 2;
                            (candidate(mid, false) ? good : bad) = mid;
                        }
                        if (good > 0 && candidate(good, true))
                        {
                            ++moved;
                            changed = true;
                        }
                    }
                return changed;
            }

            /** 2-opt with the legs' lengths: reverse nodes i..j (the start stays first, the end may change). */
            bool twoOptPass()
            {
                bool changed = false;
                for (std::size_t i = 1; i + 1 < nodes_.size(); ++i)
                    for (std::size_t j = i + 1; j < nodes_.size(); ++j)
                    {
                        const bool tail = j + 1 < nodes_.size();
                        const double before = tourLegs_[i - 1].length() + (tail ? tourLegs_[j].length() : 0.0);
                        const double bound =
                            distance(nodes_[i - 1], nodes_[j]) + (tail ? distance(nodes_[i], nodes_[j + 1]) : 0.0);
                        if (bound >= before - magic::MIN_GAIN)
                            continue;  // legs are never shorter than straight lines
                        if (!close(nodes_[i - 1], nodes_[j]) && !(tail && close(nodes_[i], nodes_[j + 1])))
                            continue;
                        std::vector<LegRef> added{legs_.get(nodes_[i - 1], nodes_[j])};
                        std::vector<LegRef> removed{tourLegs_[i - 1]};
                        if (tail)
                        {
                            added.push_back(legs_.get(nodes_[i], nodes_[j + 1]));
                            removed.push_back(tourLegs_[j]);
                        }
                        std::vector<std::size_t> next = nodes_;
                        std::reverse(next.begin() + static_cast<std::ptrdiff_t>(i),
                                     next.begin() + static_cast<std::ptrdiff_t>(j) + 1);
                        if (tryMove(added, removed, std::move(next)))
                        {
                            ++twoOpt;
                            changed = true;
                        }
                    }
                return changed;
            }

            /** Or-opt: move a run of up to OR_OPT_SEGMENT consecutive viewpoints, either way round, to another
                place in the tour. */
            bool orOptPass()
            {
                bool changed = false;
                for (std::size_t s = 1; s <= magic::OR_OPT_SEGMENT; ++s)
                    for (std::size_t i = 1; i + s <= nodes_.size(); ++i)
                    {
                        const std::size_t m = nodes_.size();
                        if (i + s > m)
                            break;
                        const bool hasNext = i + s < m;
                        const std::size_t prev = nodes_[i - 1];
                        // Removing the run: its outer legs go, prev joins the node after it.
                        const double cut = tourLegs_[i - 1].length() + (hasNext ? tourLegs_[i + s - 1].length() : 0.0);
                        const double joinBound = hasNext ? distance(prev, nodes_[i + s]) : 0.0;
                        std::vector<std::size_t> rest(nodes_.begin(), nodes_.begin() + static_cast<std::ptrdiff_t>(i));
                        rest.insert(rest.end(), nodes_.begin() + static_cast<std::ptrdiff_t>(i + s), nodes_.end());
                        bool done = false;
                        for (std::size_t q = 0; q < rest.size() && !done; ++q)
                        {
                            if (q == i - 1)
                                continue;  // its own place
                            const bool inner = q + 1 < rest.size();
                            // The leg of the tour between rest[q] and rest[q + 1].
                            const std::size_t legIndex = q < i - 1 ? q : q + s;
                            const double open = inner ? tourLegs_[legIndex].length() : 0.0;
                            for (int flip = 0; flip < (s > 1 ? 2 : 1) && !done; ++flip)
                            {
                                const std::size_t first = nodes_[flip == 0 ? i : i + s - 1];
                                const std::size_t lastNode = nodes_[flip == 0 ? i + s - 1 : i];
                                const double bound = joinBound + distance(rest[q], first) +
                                                     (inner ? distance(lastNode, rest[q + 1]) : 0.0) - cut - open;
                                if (bound >= -magic::MIN_GAIN)
                                    continue;
                                if (!close(rest[q], first) && !(inner && close(lastNode, rest[q + 1])))
                                    continue;
                                std::vector<LegRef> added{legs_.get(rest[q], first)};
                                std::vector<LegRef> removed{tourLegs_[i - 1]};
                                if (hasNext)
                                {
                                    added.push_back(legs_.get(prev, nodes_[i + s]));
                                    removed.push_back(tourLegs_[i + s - 1]);
                                }
                                if (inner)
                                {
                                    added.push_back(legs_.get(lastNode, rest[q + 1]));
                                    removed.push_back(tourLegs_[legIndex]);
                                }
                                std::vector<std::size_t> run(nodes_.begin() + static_cast<std::ptrdiff_t>(i),
                                                             nodes_.begin() + static_cast<std::ptrdiff_t>(i + s));
                                if (flip == 1)
                                    std::reverse(run.begin(), run.end());
                                std::vector<std::size_t> next = rest;
                                next.insert(next.begin() + static_cast<std::ptrdiff_t>(q) + 1, run.begin(), run.end());
                                if (tryMove(added, removed, std::move(next)))
                                {
                                    ++orOpt;
                                    changed = done = true;
                                }
                            }
                        }
                    }
                return changed;
            }

            const GridGeometry &g_;
            const std::vector<std::uint8_t> &drivable_;
            Coverage &coverage_;
            LegBuilder &legs_;
            std::vector<std::size_t> nodes_;
            std::vector<LegRef> tourLegs_;
            std::set<std::array<std::size_t, 4>> failedMoves_;
            std::unordered_map<std::size_t, double> reach_;  ///< per node cell, see close()
        };
    }  // namespace

    ReferenceTour computeReferenceTour(const World &world, const Position &start, const ReferenceTourOptions &options)
    {
        const auto t0 = std::chrono::steady_clock::now();
        options.validate();
        const Index startCell = checkStart(world, start, options.robotRadius);
        const GridGeometry &g = world.geometry();
        const std::size_t n = g.cellCount();
        const std::size_t s = g.linear(startCell);

        const std::vector<std::uint8_t> placements = placementsFrom(world, startCell, options.robotRadius);
        const std::vector<std::uint8_t> reachable = freeFrom(world, placements);
        const std::vector<std::uint8_t> drivable = drivableFrom(g, placements, s);
        ReferenceTour result;
        result.reachableCells =
            static_cast<std::size_t>(std::count(reachable.begin(), reachable.end(), std::uint8_t{1}));
        result.reachableArea = static_cast<double>(result.reachableCells) * g.cellArea();

        // (a) Candidates: per block of k x k cells, the drivable cell nearest the block's centre.
        const int block = std::max(1, static_cast<int>(std::lround(options.viewpointSpacing / g.resolution)));
        const int bw = (g.width + block - 1) / block, bh = (g.height + block - 1) / block;
        std::vector<std::int64_t> blockBest(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh), -1);
        std::vector<double> blockDist(blockBest.size(), kInf);
        for (std::size_t i = 0; i < n; ++i)
        {
            if (drivable[i] == 0)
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

        // Coverage of the path; it starts as the start's own view (cast from the start itself) and its cell.
        ViewCache views(g, world.obstacleMask(), reachable, options.sensorRange,
                        effectiveBeams(options, g.resolution));
        Coverage coverage(n);
        {
            std::vector<std::uint32_t> stamp(n, 0), view;
            castView(world, reachable, start, options, stamp, 1, view);
            std::sort(view.begin(), view.end());
            Runs runs;
            for (const std::uint32_t i : view)
            {
                if (!runs.empty() && runs.back().first + runs.back().count == i)
                    ++runs.back().count;
                else
                    runs.push_back({i, 1});
            }
            coverage.add(runs);
            coverage.add(views.view(s));
        }
        LegBuilder legs(g, drivable, views);
        Tour tour(g, drivable, coverage, legs, s);

        // The target: a fraction of what the robot could see at all, the start's view and the candidates' views
        // together (some free cells of a real map, e.g. behind gaps in a wall, are seen from nowhere).
        {
            std::vector<std::uint8_t> visible(n, 0);
            for (std::size_t i = 0; i < n; ++i)
                visible[i] = coverage.isSeen(i) ? 1 : 0;
            for (const std::size_t c : candidates)
                for (const Run &r : views.view(c))
                    std::fill(visible.begin() + r.first, visible.begin() + r.first + r.count, std::uint8_t{1});
            result.visibleCells =
                static_cast<std::size_t>(std::count(visible.begin(), visible.end(), std::uint8_t{1}));
        }
        const auto needed = static_cast<std::size_t>(
            std::ceil(options.coverageTarget * static_cast<double>(result.visibleCells) - 1e-9));

        // (b) Greedy construction: the candidate with the most unseen cells in its own view per metre of detour
        // (2 x its grid distance to the path + magic::VIEWPOINT_COST) is inserted into the tour where it costs
        // least, until the path sees the target or no candidate adds anything. Lazy evaluation (ties: the lower
        // candidate index); scores can also rise as the path comes nearer, so the queue is rebuilt every
        // magic::REBUILD_EVERY insertions.
        PathDistance toPath(g, drivable);
        toPath.relax({static_cast<std::uint32_t>(s)});
        using Entry = std::pair<double, std::size_t>;  // (score, candidate)
        struct Worse
        {
            bool operator()(const Entry &a, const Entry &b) const
            {
                return a.first != b.first ? a.first < b.first : a.second > b.second;
            }
        };
        const auto score = [&](std::size_t c)
        {
            const auto gain = static_cast<double>(coverage.gain(views.view(candidates[c])));
            return gain / (2.0 * toPath.at(candidates[c]) + magic::VIEWPOINT_COST);
        };
        std::priority_queue<Entry, std::vector<Entry>, Worse> queue;
        const auto rebuild = [&]
        {
            queue = {};
            for (std::size_t c = 0; c < candidates.size(); ++c)
                if (const double sc = score(c); sc > 0.0)
                    queue.emplace(sc, c);
        };
        rebuild();
        std::size_t inserted = 0;
        while (coverage.seen() < needed && !queue.empty())
        {
            const Entry top = queue.top();
            queue.pop();
            const Entry fresh{score(top.second), top.second};
            if (fresh.first <= 0.0)
                continue;
            if (!queue.empty() && Worse()(fresh, queue.top()))
            {
                queue.push(fresh);
                continue;
            }
            for (const LegRef &r : tour.insert(candidates[fresh.second]))
                toPath.relax(r.leg->cells);
            if (++inserted % magic::REBUILD_EVERY == 0)
                rebuild();
        }
        result.constructedLength = tour.length();
        result.constructedViewpoints = inserted;

        // (c) Local search with the along-path coverage: drop, move, 2-opt, or-opt, while anything improves.
        tour.needed = std::min(needed, coverage.seen());
        for (int round = 0; round < options.improvementRounds; ++round)
        {
            ++result.rounds;
            if (!tour.improve())
                break;
        }
        result.prunedViewpoints = tour.dropped;
        result.movedViewpoints = tour.moved;
        result.twoOptMoves = tour.twoOpt;
        result.orOptMoves = tour.orOpt;

        // Result: the polyline of the legs and what it sees.
        const std::vector<std::size_t> &nodes = tour.nodes();
        for (std::size_t k = 0; k < nodes.size(); ++k)
        {
            const Index c = g.fromLinear(nodes[k]);
            result.viewpointCells.push_back(c);
            result.viewpoints.push_back(k == 0 ? start : g.cellCenter(c));
        }
        std::vector<Position> path{g.cellCenter(startCell)};
        for (const LegRef &r : tour.legs())
        {
            const auto &v = r.leg->vertices;
            for (std::size_t k = 1; k < v.size(); ++k)
                path.push_back(g.cellCenter(g.fromLinear(r.reversed ? v[v.size() - 1 - k] : v[k])));
        }
        result.tourLength = 0.0;
        for (std::size_t k = 1; k < path.size(); ++k)
            result.tourLength += (path[k] - path[k - 1]).norm();
        if (options.computePath)
            result.path = std::move(path);
        result.seenCells = coverage.seen();
        result.coverage = result.reachableCells == 0
                              ? 1.0
                              : static_cast<double>(result.seenCells) / static_cast<double>(result.reachableCells);
        result.seen.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i)
            result.seen[i] = coverage.isSeen(i) ? 1 : 0;
        result.viewsCast = views.viewsCast();
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return result;
    }
}  // namespace srm::evaluation
