/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The planner backends of the exploration loop that measure on the grid (GridBackend, SamplingBackend), the table
// of OMPL sampling planners, and the factory. RoadMapBackend is in RoadMapBackend.cpp.

#include "srm/detail/Format.h"
#include "srm/evaluation/PlannerBackend.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "srm/Exceptions.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            /** An OMPL planner whose own generator (the protected member rng_) is seeded, so that equal seeds give
                equal runs (OMPL seeds it from the process-wide sequence). */
            template <class P>
            class Seeded : public P
            {
            public:
                Seeded(const ob::SpaceInformationPtr &si, std::uint_fast32_t seed) : P(si)
                {
                    this->rng_.setLocalSeed(seed);
                }
            };

            /** One OMPL planner SamplingBackend can run. */
            struct SamplingPlanner
            {
                const char *name;
                /** Whether a query runs a fixed number of termination checks (reproducible runs); PRM* grows its
                    road map until the time cap. */
                bool counted;
                ob::PlannerPtr (*allocate)(const ob::SpaceInformationPtr &si, PlanningContext &context);
            };

            const std::vector<SamplingPlanner> &samplingPlanners()
            {
                static const std::vector<SamplingPlanner> table{
                    {"rrtstar", true,
                     [](const ob::SpaceInformationPtr &si, PlanningContext &c) -> ob::PlannerPtr
                     { return std::make_shared<Seeded<og::RRTstar>>(si, c.nextSeed()); }},
                    {"rrtconnect", true,
                     [](const ob::SpaceInformationPtr &si, PlanningContext &c) -> ob::PlannerPtr
                     { return std::make_shared<Seeded<og::RRTConnect>>(si, c.nextSeed()); }},
                    {"rrt", true,
                     [](const ob::SpaceInformationPtr &si, PlanningContext &c) -> ob::PlannerPtr
                     { return std::make_shared<Seeded<og::RRT>>(si, c.nextSeed()); }},
                    {"prmstar", false,
                     [](const ob::SpaceInformationPtr &si, PlanningContext &) -> ob::PlannerPtr
                     { return std::make_shared<og::PRMstar>(si); }},
                };
                return table;
            }

            const SamplingPlanner *findSamplingPlanner(const std::string &name)
            {
                for (const SamplingPlanner &p : samplingPlanners())
                    if (name == p.name)
                        return &p;
                return nullptr;
            }

            /** Cost factor of a recovery step into a cell below the planning clearance (GridBackend, execution
                clearance). */
            constexpr double kTightCellCost = 4.0;

        }  // namespace

        // ---- GridBackend -----------------------------------------------------------------------------------------

        GridBackend::GridBackend(PlanningContext &context, Clearance clearance)
          : context_(&context), clearance_(clearance)
        {
        }

        std::string GridBackend::name() const
        {
            switch (clearance_)
            {
                case Clearance::Planning:
                    return "grid";
                case Clearance::Execution:
                    return "grid-recovery";
                case Clearance::ThroughUnknown:
                    break;
            }
            return "grid-unknown";
        }

        bool GridBackend::computeDistances(const Position &robot, bool /*relaxed*/)
        {
            const OccupancyGrid &grid = context_->grid();
            const DistanceField &field = context_->field();
            const GridGeometry &g = grid.geometry();
            robot_ = robot;
            if (!search_)
                search_.emplace(g);
            // From a place no longer valid for planning (walls seen close by), the search starts where the escape
            // motion leads (PlanningContext::escapePoint()), as plan() does: the robot's own cell may have no
            // neighbour with the planning clearance, and nothing would be reached.
            from_ = robot;
            offset_ = 0.0;
            const bool planning = clearance_ == Clearance::Planning;
            if (planning && !context_->fitsForPlanning(robot))
                if (const auto escape = context_->escapePoint(robot))
                {
                    from_ = *escape;
                    offset_ = (*escape - robot).norm();
                }
            const auto startCell = g.worldToCell(from_);
            searched_ = startCell.has_value();
            if (!searched_)
                return true;
            const double radius = planning ? context_->planRadius() : context_->execRadius();
            const DistanceField::ClearanceTest clear = field.clearanceTest(radius);
            const bool unknownToo = clearance_ == Clearance::ThroughUnknown;
            auto passable = [&](const Index &c)
            {
                const CellState s = grid.state(c);
                return (s == CellState::Free || (unknownToo && s == CellState::Unknown)) && field.clears(c, clear);
            };
            if (planning)
                search_->run({g.linear(*startCell)}, passable);
            else
            {
                // The recovery goes through cells below the planning clearance only where it must: they cost
                // kTightCellCost times their length (its distances are that cost), so its paths keep the margin
                // against range noise elsewhere.
                const DistanceField::ClearanceTest plan = field.clearanceTest(context_->planRadius());
                search_->runWithCost({g.linear(*startCell)}, passable, [&](const Index &c)
                                     { return field.clears(c, plan) ? 1.0 : kTightCellCost; });
            }
            return true;
        }

        double GridBackend::distance(std::size_t cell) const
        {
            return searched_ ? search_->distance(cell) + offset_ : std::numeric_limits<double>::infinity();
        }

        GoalChoice GridBackend::goalFor(const FrontierCluster &cluster, const GoalFilter &filter)
        {
            // The reachable cluster cells nearest to the robot first; the first whose scan would bring at least the
            // minimum gain (a few tried).
            const GridGeometry &g = context_->grid().geometry();
            GoalChoice choice;
            std::vector<std::pair<double, std::size_t>> cells;
            for (std::size_t k = 0; k < cluster.cells.size(); ++k)
            {
                const double d = distance(g.linear(cluster.cells[k]));
                if (std::isfinite(d) && !filter.blacklisted(g.cellCenter(cluster.cells[k])))
                    cells.emplace_back(d, k);
            }
            std::sort(cells.begin(), cells.end());
            const std::size_t stride = std::max<std::size_t>(1, cells.size() / 8);
            for (std::size_t j = 0; j < cells.size(); j += stride)
            {
                const Position p = g.cellCenter(cluster.cells[cells[j].second]);
                if (cells[j].first < kAtRobotDistance)
                {
                    choice.atRobot = true;
                    continue;
                }
                const double info = filter.information(p);
                if (info >= filter.minInformation)
                {
                    planners::TargetCandidate c;
                    c.position = p;
                    c.information = info;
                    c.distance = cells[j].first;
                    choice.goal = c;
                    break;
                }
            }
            return choice;
        }

        std::optional<std::vector<Position>> GridBackend::plan(const Position &robot,
                                                               const planners::TargetCandidate &target)
        {
            const GridGeometry &g = context_->grid().geometry();
            const auto gc = g.worldToCell(target.position);
            if (!gc || !std::isfinite(distance(g.linear(*gc))))
                return std::nullopt;
            std::vector<Position> cells;
            if (from_ != robot)
                cells.push_back(robot);  // the escape motion first
            for (const std::size_t c : search_->pathTo(g.linear(*gc)))
                cells.push_back(g.cellCenter(g.fromLinear(c)));
            // The exact start before its cell's centre: the search's steps join cell centres, and a first motion
            // from elsewhere in the start cell may clip a corner cell the search never entered (the shortcut drops
            // the centre when the direct motion is valid).
            cells.insert(cells.begin() + (from_ != robot ? 1 : 0), from_);
            // Shortcuts keep the planning clearance, also for the recovery: its path stays a cell-by-cell one where
            // only the execution clearance fits, and is straightened where the margin fits.
            return context_->shortcut(cells, true);
        }

        bool GridBackend::failureIsFinal() const
        {
            return true;
        }

        // ---- SamplingBackend -------------------------------------------------------------------------------------

        SamplingBackend::SamplingBackend(PlanningContext &context, const std::string &planner,
                                         const BackendOptions &options)
          : GridBackend(context), planner_(planner), options_(options)
        {
            if (!findSamplingPlanner(planner))
                throw InvalidArgument("SamplingBackend: unknown OMPL planner '" + planner +
                                      "' (known: " + srm::detail::joinNames(samplingPlannerNames()) + ")");
        }

        std::string SamplingBackend::name() const
        {
            return planner_;
        }

        std::optional<std::vector<Position>> SamplingBackend::plan(const Position &robot,
                                                                   const planners::TargetCandidate &target)
        {
            const SamplingPlanner &p = *findSamplingPlanner(planner_);
            PlanningContext &c = *context_;
            return c.solve([&] { return p.allocate(c.planSetup()->getSpaceInformation(), c); }, robot, target.position,
                           options_.planningTime, p.counted ? options_.iterations : 0);
        }

        bool SamplingBackend::failureIsFinal() const
        {
            return false;
        }

        // ---- factory ---------------------------------------------------------------------------------------------

        std::vector<std::string> samplingPlannerNames()
        {
            std::vector<std::string> out;
            for (const SamplingPlanner &p : samplingPlanners())
                out.emplace_back(p.name);
            return out;
        }

        std::vector<std::string> plannerBackendNames()
        {
            std::vector<std::string> out{"srm", "grid"};
            for (const std::string &n : samplingPlannerNames())
                out.push_back(n);
            return out;
        }

        std::unique_ptr<PlannerBackend> createPlannerBackend(const std::string &name, PlanningContext &context,
                                                             RoadMap &roadMap, const BackendOptions &options)
        {
            if (name == "srm")
                return std::make_unique<RoadMapBackend>(context, roadMap, options);
            if (name == "grid")
                return std::make_unique<GridBackend>(context);
            if (findSamplingPlanner(name))
                return std::make_unique<SamplingBackend>(context, name, options);
            throw InvalidArgument("unknown planner '" + name + "' (known: " + srm::detail::joinNames(plannerBackendNames()) + ")");
        }
    }  // namespace evaluation
}  // namespace srm
