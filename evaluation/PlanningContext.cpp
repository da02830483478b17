/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/PlanningContext.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "srm/planners/GridSetup.h"

namespace ob = ompl::base;

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            /** Largest gap between the points shortcut() tries to join [m]. */
            constexpr double kShortcutSpacing = 0.1;
            /** Passes of shortcut()'s corner cutting. */
            constexpr int kCornerPasses = 8;

            /** A sampler of the plane whose generator is seeded (OMPL's default samplers take seeds from the
                process-wide sequence, so two runs in one process would differ). */
            class SeededRealVectorSampler : public ob::RealVectorStateSampler
            {
            public:
                SeededRealVectorSampler(const ob::StateSpace *space, std::uint_fast32_t seed)
                  : ob::RealVectorStateSampler(space)
                {
                    rng_.setLocalSeed(seed);
                }
            };
        }  // namespace

        PlanningContext::PlanningContext(const OccupancyGrid &grid, const DistanceField &field, double planRadius,
                                         double execRadius, std::uint_fast32_t seed)
          : grid_(&grid), field_(&field), planRadius_(planRadius), execRadius_(execRadius), seed_(seed)
        {
            planSetup_ = planners::makeGridSetup(grid, field, planRadius);
            execSetup_ = planners::makeGridSetup(grid, field, execRadius);
            planSetup_->getStateSpace()->setStateSamplerAllocator(
                [this](const ob::StateSpace *space) -> ob::StateSamplerPtr
                { return std::make_shared<SeededRealVectorSampler>(space, nextSeed()); });
        }

        bool PlanningContext::fitsForPlanning(const Position &p) const
        {
            const ob::ScopedState<> st = planners::toState(planSetup_->getStateSpace(), p);
            return planSetup_->getSpaceInformation()->isValid(st.get());
        }

        bool PlanningContext::motionAllowed(const Position &a, const Position &b, bool planning) const
        {
            const auto &setup = planning ? planSetup_ : execSetup_;
            const auto si = setup->getSpaceInformation();
            const ob::ScopedState<> sa = planners::toState(setup->getStateSpace(), a);
            const ob::ScopedState<> sb = planners::toState(setup->getStateSpace(), b);
            if (si->checkMotion(sa.get(), sb.get()))
                return true;
            if (planning || si->isValid(sa.get()))
                return false;
            // An escape: from a place that walls seen since have made too tight, a motion that never comes nearer to
            // an obstacle than the robot already is (or than the execution radius, if that is nearer) and never
            // enters an Occupied cell.
            const GridGeometry &g = grid_->geometry();
            const auto ca = g.worldToCell(a);
            if (!ca)
                return false;
            const double floor = std::min(field_->distance(*ca), execRadius_) - 0.5 * g.resolution;
            const double l = (b - a).norm();
            const int n = std::max(1, static_cast<int>(std::ceil(2.0 * l / g.resolution)));
            for (int k = 1; k <= n; ++k)
            {
                const auto c = g.worldToCell(a + (b - a) * (static_cast<double>(k) / n));
                if (!c || grid_->state(*c) == CellState::Occupied || field_->distance(*c) < floor)
                    return false;
            }
            return true;
        }

        std::optional<Position> PlanningContext::escapePoint(const Position &from) const
        {
            const GridGeometry &g = grid_->geometry();
            const auto cell = g.worldToCell(from);
            if (!cell)
                return std::nullopt;
            const int reach = static_cast<int>(std::ceil(1.0 / g.resolution));
            std::vector<std::pair<double, Position>> places;
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx)
                {
                    const Index c(cell->x() + dx, cell->y() + dy);
                    if (!g.contains(c) || grid_->state(c) != CellState::Free)
                        continue;
                    const Position p = g.cellCenter(c);
                    const double d = (p - from).norm();
                    if (d <= 1.0)
                        places.emplace_back(d, p);
                }
            std::sort(places.begin(), places.end(),
                      [](const auto &a, const auto &b)
                      {
                          return a.first < b.first ||
                                 (a.first == b.first && (a.second.y() < b.second.y() ||
                                                         (a.second.y() == b.second.y() && a.second.x() < b.second.x())));
                      });
            for (const auto &[d, p] : places)
                if (fitsForPlanning(p) && motionAllowed(from, p))
                    return p;
            return std::nullopt;
        }

        std::vector<Position> PlanningContext::shortcut(const std::vector<Position> &sparse, bool planning) const
        {
            if (sparse.size() <= 2)
                return sparse;
            const auto &setup = planning ? planSetup_ : execSetup_;
            const ob::ScopedState<> first = planners::toState(setup->getStateSpace(), sparse.front());
            // A first motion that leaves an invalid place (the escape) is kept as it is.
            const bool escape = !setup->getSpaceInformation()->isValid(first.get());
            // Then points at most kShortcutSpacing apart along the path: from a waypoint, line of sight usually
            // reaches a point along the next segment though not its far end, and with the waypoints alone a road-map
            // or RRT* path keeps the detour through each vertex (a grid path's points are a cell apart already).
            std::vector<Position> points{sparse.front()};
            for (std::size_t k = 1; k < sparse.size(); ++k)
            {
                const Position &a = sparse[k - 1], &b = sparse[k];
                const int pieces = escape && k == 1
                                       ? 1
                                       : std::max(1, static_cast<int>(std::ceil((b - a).norm() / kShortcutSpacing)));
                for (int j = 1; j < pieces; ++j)
                    points.push_back(a + (b - a) * (static_cast<double>(j) / pieces));
                points.push_back(b);
            }
            std::vector<Position> out{points.front()};
            std::size_t i = 0;
            if (escape)
            {
                out.push_back(points[1]);
                i = 1;
            }
            while (i + 1 < points.size())
            {
                std::size_t j = i + 1;
                while (j + 1 < points.size() && motionAllowed(points[i], points[j + 1], planning))
                    ++j;
                out.push_back(points[j]);
                i = j;
            }
            // Then the corners are cut: at each inner waypoint, the points a half (a quarter, an eighth, a
            // sixteenth) of the way back along the previous segment and on along the next are joined when that
            // motion is valid, the waypoint giving way to the two; a few passes, then the waypoints that have become
            // unnecessary are dropped. The greedy pass keeps a waypoint where the line of sight around an obstacle's
            // corner is lost, often well off the corner (a road-map vertex); cutting moves the path onto the corner.
            // Only paths with the planning clearance: cut to the execution clearance, a path would be blocked by
            // the next scan's range noise.
            const std::size_t fixed = escape ? 2 : 1;  // the escape motion stays as it is
            for (int pass = 0; planning && pass < kCornerPasses; ++pass)
            {
                bool cut = false;
                std::vector<Position> next(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(fixed));
                for (std::size_t k = fixed; k < out.size(); ++k)
                {
                    if (k + 1 == out.size())
                    {
                        next.push_back(out[k]);
                        break;
                    }
                    const Position &before = next.back(), &corner = out[k], &after = out[k + 1];
                    bool done = false;
                    for (double f = 0.5; f >= 1.0 / 16.0 && !done; f *= 0.5)
                    {
                        const Position u = corner + f * (before - corner), v = corner + f * (after - corner);
                        if ((u - v).norm() < 1e-3)
                            break;
                        if (motionAllowed(u, v, planning))
                        {
                            next.push_back(u);
                            next.push_back(v);
                            cut = done = true;
                        }
                    }
                    if (!done)
                        next.push_back(corner);
                }
                // Waypoints that the motion from the last kept one to the next makes unnecessary.
                std::vector<Position> kept(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(fixed));
                for (std::size_t k = fixed; k < next.size(); ++k)
                    if (k + 1 == next.size() || !motionAllowed(kept.back(), next[k + 1], planning))
                        kept.push_back(next[k]);
                out = std::move(kept);
                if (!cut)
                    break;
            }
            return out;
        }

        std::optional<std::vector<Position>> PlanningContext::solve(const std::function<ob::PlannerPtr()> &allocate,
                                                                    const Position &from, const Position &goal,
                                                                    double planningTime, unsigned int iterations,
                                                                    const std::function<void()> &afterSolve)
        {
            using Clock = std::chrono::steady_clock;
            auto &ss = *planSetup_;
            const auto space = ss.getStateSpace();
            ss.clear();
            ss.setPlanner(allocate());
            // The robot's own place may have become invalid for the (inflated) planning radius as walls grew in the
            // map: start from the nearest valid place a free motion reaches.
            Position start = from;
            std::vector<Position> prefix;
            if (!fitsForPlanning(from))
            {
                const auto escape = escapePoint(from);
                if (!escape)
                    return std::nullopt;
                start = *escape;
                prefix.push_back(from);
            }
            ss.setStartAndGoalStates(planners::toState(space, start), planners::toState(space, goal));
            std::size_t calls = 0;
            const auto deadline = Clock::now() + std::chrono::duration<double>(planningTime);
            const ob::PlannerTerminationCondition ptc(
                [&]
                {
                    if (iterations > 0 && ++calls > iterations)
                        return true;
                    return Clock::now() > deadline;
                });
            const ob::PlannerStatus status = ss.solve(ptc);
            if (afterSolve)
                afterSolve();
            if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath())
                return std::nullopt;
            std::vector<Position> out = prefix;
            for (const Position &p : planners::pathPositions(ss.getSolutionPath()))
                out.push_back(p);
            // Every planner's path is shortcut the same way (road-map and RRT* paths zigzag); OMPL's own
            // PathSimplifier draws from the process-wide seed sequence, which would break reproducibility.
            return shortcut(out);
        }
    }  // namespace evaluation
}  // namespace srm
