/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/ScriptedTour.h"

#include "srm/RayTracing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <sstream>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/GridSearch.h"

namespace srm::evaluation
{
    namespace magic
    {
        /** \brief Relative slack when dividing a leg into pose intervals, so that a leg of exactly k spacings gets k
            intervals despite rounding. */
        constexpr double spacingSlack = 1e-9;
    }  // namespace magic

    namespace
    {
        std::string num(double v)
        {
            std::ostringstream s;
            s.precision(10);
            s << v;
            return s.str();
        }

        constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
        constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

        /** The traversable cells of a world and the grid moves between them. */
        class CellGraph
        {
        public:
            CellGraph(const World &world, double radius) : g_(world.geometry()), fits_(g_.cellCount(), 0)
            {
                for (std::size_t i = 0; i < fits_.size(); ++i)
                    fits_[i] = world.discFits(g_.cellCenter(g_.fromLinear(i)), radius) ? 1 : 0;
            }

            const GridGeometry &geometry() const
            {
                return g_;
            }

            bool fits(const Index &c) const
            {
                return g_.contains(c) && fits_[g_.linear(c)] != 0;
            }

            bool fits(std::size_t i) const
            {
                return fits_[i] != 0;
            }

            /** Calls f(neighbour linear index, step cost [cells]) for every allowed move out of traversable cell i:
                to a traversable 4- or 8-neighbour, a diagonal one only when both corner cells are traversable. */
            template <typename F>
            void forEachMove(std::size_t i, F &&f) const
            {
                const Index c = g_.fromLinear(i);
                for (int k = 0; k < 8; ++k)
                {
                    const Index n(c.x() + kDx[k], c.y() + kDy[k]);
                    if (!fits(n))
                        continue;
                    if (k >= 4 && (!fits(Index(c.x() + kDx[k], c.y())) || !fits(Index(c.x(), c.y() + kDy[k]))))
                        continue;
                    f(g_.linear(n), k >= 4 ? std::sqrt(2.0) : 1.0);
                }
            }

            /** Flags of the cells reachable from \a from. */
            std::vector<std::uint8_t> reachableFrom(std::size_t from) const
            {
                std::vector<std::uint8_t> seen(fits_.size(), 0);
                std::vector<std::size_t> stack{from};
                seen[from] = 1;
                while (!stack.empty())
                {
                    const std::size_t i = stack.back();
                    stack.pop_back();
                    forEachMove(i,
                                [&](std::size_t n, double)
                                {
                                    if (seen[n] == 0)
                                    {
                                        seen[n] = 1;
                                        stack.push_back(n);
                                    }
                                });
                }
                return seen;
            }

        private:
            GridGeometry g_;
            std::vector<std::uint8_t> fits_;
        };

        double pointBoxDistanceSquared(const Position &p, const Position &lo, const Position &hi)
        {
            const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
            const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
            return dx * dx + dy * dy;
        }

        double pointSegmentDistanceSquared(const Position &p, const Position &a, const Position &b)
        {
            const Position d = b - a;
            const double len2 = d.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
            return (a + t * d - p).squaredNorm();
        }

        /** Exact test of the disc of \a radius swept along a-b against the world's obstacle squares and the grid's
            rectangle (touching allowed, as World::discFits()). Cost: O(cells in the segment's bounding box). */
        bool sweptDiscFits(const World &world, const Position &a, const Position &b, double radius)
        {
            if (!world.discFits(a, radius) || !world.discFits(b, radius))
                return false;  // the rectangle is convex: both end discs inside means the whole swept disc is
            const GridGeometry &g = world.geometry();
            const double res = g.resolution;
            const double r2 = radius * radius;
            const Position lo = a.cwiseMin(b) - Position(radius, radius);
            const Position hi = a.cwiseMax(b) + Position(radius, radius);
            const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - g.origin.x()) / res)));
            const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - g.origin.y()) / res)));
            const int x1 = std::min(g.width - 1, static_cast<int>(std::floor((hi.x() - g.origin.x()) / res)));
            const int y1 = std::min(g.height - 1, static_cast<int>(std::floor((hi.y() - g.origin.y()) / res)));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x)
                {
                    if (!world.isObstacle(Index(x, y)))
                        continue;
                    const Position blo(g.origin.x() + x * res, g.origin.y() + y * res);
                    const Position bhi = blo + Position(res, res);
                    if (double t0 = 0.0, t1 = 0.0; clipSegmentToBox(a, b, blo, bhi, t0, t1))
                        return false;
                    // Disjoint convex sets: the nearest pair involves a vertex of one of them.
                    double d2 = std::min(pointBoxDistanceSquared(a, blo, bhi), pointBoxDistanceSquared(b, blo, bhi));
                    for (const Position &corner : {blo, bhi, Position(blo.x(), bhi.y()), Position(bhi.x(), blo.y())})
                        d2 = std::min(d2, pointSegmentDistanceSquared(corner, a, b));
                    if (d2 < r2)
                        return false;
                }
            return true;
        }

        /** The shortest path (GridSearch, cell indices from \a from) to the nearest of \a goals by path length, and
            the index of that goal in \a goals; nothing when none is reachable. */
        std::optional<std::pair<std::vector<std::size_t>, std::size_t>> searchNearest(
            GridSearch &search, const CellGraph &graph, std::size_t from, const std::vector<std::size_t> &goals)
        {
            const std::size_t reached =
                search.run({from}, [&](const Index &c) { return graph.fits(c); }, goals, 1);
            if (reached == GridSearch::NONE)
                return std::nullopt;
            const auto slot = static_cast<std::size_t>(std::find(goals.begin(), goals.end(), reached) - goals.begin());
            return std::make_pair(search.pathTo(reached), slot);
        }

        /** Drop the interior points of collinear runs (and repeated points) of a polyline. */
        std::vector<Position> mergeCollinear(const std::vector<Position> &points)
        {
            std::vector<Position> out;
            for (const Position &p : points)
            {
                if (!out.empty() && p == out.back())
                    continue;
                if (out.size() >= 2)
                {
                    const Position d1 = out.back() - out[out.size() - 2];
                    const Position d2 = p - out.back();
                    const double cross = d1.x() * d2.y() - d1.y() * d2.x();
                    if (std::abs(cross) <= 1e-12 * d1.norm() * d2.norm() && d1.dot(d2) > 0.0)
                    {
                        out.back() = p;
                        continue;
                    }
                }
                out.push_back(p);
            }
            return out;
        }
    }  // namespace

    void ScriptedTourOptions::validate() const
    {
        if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
            throw InvalidArgument("ScriptedTourOptions: robotRadius must be finite and >= 0 [m], got " +
                                  num(robotRadius));
        if (!(scanSpacing > 0.0) || !std::isfinite(scanSpacing))
            throw InvalidArgument("ScriptedTourOptions: scanSpacing must be finite and > 0 [m], got " +
                                  num(scanSpacing));
        if (!(latticeSpacing > 0.0) || !std::isfinite(latticeSpacing))
            throw InvalidArgument("ScriptedTourOptions: latticeSpacing must be finite and > 0 [m], got " +
                                  num(latticeSpacing));
    }

    namespace
    {
        Pose2D requireStart(const World &world)
        {
            if (!world.start())
                throw InvalidArgument("ScriptedTour: world '" + world.name() +
                                      "' has no start pose; pass one explicitly");
            return *world.start();
        }
    }  // namespace

    ScriptedTour::ScriptedTour(const World &world, const ScriptedTourOptions &options)
      : ScriptedTour(world, requireStart(world), options)
    {
    }

    ScriptedTour::ScriptedTour(const World &world, const Pose2D &start, const ScriptedTourOptions &options)
      : options_(options), worldName_(world.name())
    {
        options_.validate();
        if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
            throw InvalidArgument("ScriptedTour: start pose must be finite, got (" + num(start.x) + ", " +
                                  num(start.y) + ", " + num(start.yaw) + ")");
        const double r = options_.robotRadius;
        const Position s = start.position();
        if (!world.discFits(s, r))
            throw InvalidArgument("ScriptedTour: the robot disc of radius " + num(r) +
                                  " m does not fit at the start (" + num(s.x()) + ", " + num(s.y()) + ") of world '" +
                                  world.name() + "'");

        const CellGraph graph(world, r);
        const GridGeometry &g = graph.geometry();

        // Join the start to a traversable cell centre: its own cell or a neighbour, nearest first.
        const Index startCell = *g.worldToCell(s);
        std::vector<Index> near{startCell};  // first, so that it wins ties
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (dx != 0 || dy != 0)
                    near.emplace_back(startCell.x() + dx, startCell.y() + dy);
        std::stable_sort(near.begin(), near.end(),
                         [&](const Index &a, const Index &b)
                         { return (g.cellCenter(a) - s).squaredNorm() < (g.cellCenter(b) - s).squaredNorm(); });
        std::optional<std::size_t> entry;
        for (const Index &c : near)
            if (graph.fits(c) && sweptDiscFits(world, s, g.cellCenter(c), r))
            {
                entry = g.linear(c);
                break;
            }
        if (!entry)
            throw InvalidArgument("ScriptedTour: no cell centre next to the start (" + num(s.x()) + ", " + num(s.y()) +
                                  ") can be reached with the robot disc of radius " + num(r) + " m");
        const std::vector<std::uint8_t> reachable = graph.reachableFrom(*entry);

        // Viewpoints: one per labelled region, else the lattice.
        std::vector<std::size_t> goals;
        std::vector<int> goalRegion;
        const auto &labels = world.labels();
        if (options_.useLabels && labels)
        {
            std::vector<std::uint8_t> seen(g.cellCount(), 0);
            for (const RegionInfo &region : labels->regions)
            {
                const auto id = static_cast<std::uint16_t>(region.id);
                const auto inRegion = [&](std::size_t i) { return reachable[i] != 0 && labels->cells[i] == id; };
                std::vector<std::size_t> best;
                for (std::size_t i = 0; i < g.cellCount(); ++i)
                {
                    if (!inRegion(i) || seen[i] != 0)
                        continue;
                    std::vector<std::size_t> component{i}, stack{i};
                    seen[i] = 1;
                    while (!stack.empty())
                    {
                        const std::size_t c = stack.back();
                        stack.pop_back();
                        graph.forEachMove(c,
                                          [&](std::size_t m, double)
                                          {
                                              if (seen[m] == 0 && inRegion(m))
                                              {
                                                  seen[m] = 1;
                                                  stack.push_back(m);
                                                  component.push_back(m);
                                              }
                                          });
                    }
                    if (component.size() > best.size())
                        best = std::move(component);
                }
                if (best.empty())
                    continue;
                std::sort(best.begin(), best.end());
                Position centroid(0.0, 0.0);
                for (const std::size_t c : best)
                    centroid += g.cellCenter(g.fromLinear(c));
                centroid /= static_cast<double>(best.size());
                std::size_t pick = best.front();
                double bestD2 = std::numeric_limits<double>::infinity();
                for (const std::size_t c : best)
                {
                    const double d2 = (g.cellCenter(g.fromLinear(c)) - centroid).squaredNorm();
                    if (d2 < bestD2)
                    {
                        bestD2 = d2;
                        pick = c;
                    }
                }
                goals.push_back(pick);
                goalRegion.push_back(region.id);
            }
        }
        if (goals.empty())
        {
            usesLattice_ = true;
            const double step = options_.latticeSpacing;
            const Position hi = g.maxCorner();
            for (int j = 0; g.origin.y() + (j + 0.5) * step < hi.y(); ++j)
                for (int i = 0; g.origin.x() + (i + 0.5) * step < hi.x(); ++i)
                {
                    const auto c = g.worldToCell(g.origin + Position((i + 0.5) * step, (j + 0.5) * step));
                    if (c && reachable[g.linear(*c)] != 0)
                    {
                        goals.push_back(g.linear(*c));
                        goalRegion.push_back(0);
                    }
                }
        }

        // Greedy tour: nearest remaining waypoint by path distance, leg by leg.
        poses_.push_back(start);
        waypoints_.push_back(TourWaypoint{s, 0, 0, 0.0});
        path_.push_back(s);
        std::size_t current = *entry;
        GridSearch search(g);
        while (!goals.empty())
        {
            auto found = searchNearest(search, graph, current, goals);
            if (!found)
                break;  // cannot happen: every goal is reachable
            const auto &[cells, slot] = *found;
            // From the previous waypoint (the start, first) through the cell centres; cells[0] is `current`.
            std::vector<Position> leg{path_.back()};
            for (const std::size_t c : cells)
                leg.push_back(g.cellCenter(g.fromLinear(c)));
            leg = mergeCollinear(leg);

            // Poses evenly spaced by arc length along the leg, the last at the waypoint.
            std::vector<double> along{0.0};
            for (std::size_t k = 1; k < leg.size(); ++k)
                along.push_back(along.back() + (leg[k] - leg[k - 1]).norm());
            const double legLength = along.back();
            if (legLength > 0.0)
            {
                const auto intervals = static_cast<std::size_t>(
                    std::max(1.0, std::ceil(legLength / options_.scanSpacing - magic::spacingSlack)));
                std::size_t segment = 1;
                for (std::size_t k = 1; k <= intervals; ++k)
                {
                    const double at = k == intervals
                                          ? legLength
                                          : legLength * static_cast<double>(k) / static_cast<double>(intervals);
                    while (segment + 1 < leg.size() && along[segment] < at)
                        ++segment;
                    const Position a = leg[segment - 1], b = leg[segment];
                    const double span = along[segment] - along[segment - 1];
                    const double t = span > 0.0 ? std::clamp((at - along[segment - 1]) / span, 0.0, 1.0) : 1.0;
                    const Position p = k == intervals ? leg.back() : Position(a + t * (b - a));
                    poses_.push_back(Pose2D{p.x(), p.y(), std::atan2(b.y() - a.y(), b.x() - a.x())});
                }
                path_.insert(path_.end(), leg.begin() + 1, leg.end());
            }
            length_ += legLength;
            waypoints_.push_back(TourWaypoint{leg.back(), goalRegion[slot], poses_.size() - 1, length_});

            current = cells.back();
            goals.erase(goals.begin() + static_cast<std::ptrdiff_t>(slot));
            goalRegion.erase(goalRegion.begin() + static_cast<std::ptrdiff_t>(slot));
        }
        path_ = mergeCollinear(path_);
    }

    std::size_t ScriptedTour::poseCountAt(double fraction) const
    {
        if (!(fraction >= 0.0 && fraction <= 1.0))
            throw InvalidArgument("ScriptedTour::poseCountAt: fraction must be in [0, 1], got " + num(fraction));
        const auto n = static_cast<double>(poses_.size());
        return std::min(poses_.size(), static_cast<std::size_t>(std::ceil(fraction * n - magic::spacingSlack)));
    }
}  // namespace srm::evaluation
