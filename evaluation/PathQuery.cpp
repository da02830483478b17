/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// One path query on a grid (PathQuery.h): the exploration loop's planning setup and planners, and CEM.

#include "srm/evaluation/PathQuery.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <ompl/geometric/PathGeometric.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/evaluation/PlannerBackend.h"
#include "srm/evaluation/PlanningContext.h"
#include "srm/optimization/CEMPathOptimizer.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/ExplorationStrategy.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/SRM.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            using detail::formatNumber;

            double seconds(std::chrono::steady_clock::time_point since)
            {
                return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
            }

        }  // namespace

        void PathQueryOptions::validate() const
        {
            if (planner != "srm")
            {
                const auto names = samplingPlannerNames();
                if (std::find(names.begin(), names.end(), planner) == names.end())
                    throw InvalidArgument("PathQueryOptions.planner: unknown planner '" + planner +
                                          "' (known: srm, " + detail::joinNames(names) + ")");
            }
            detail::require(robotRadius > 0.0 && std::isfinite(robotRadius), "PathQueryOptions.robotRadius [m]",
                            robotRadius, "finite and > 0");
            detail::require(margin >= 0.0 && std::isfinite(margin), "PathQueryOptions.margin [m]", margin,
                            "finite and >= 0");
            detail::require(planningTime > 0.0 && std::isfinite(planningTime), "PathQueryOptions.planningTime [s]",
                            planningTime, "finite and > 0");
            detail::require(iterations >= 1, "PathQueryOptions.iterations", iterations, ">= 1");
            detail::require(lambda >= 0.0 && std::isfinite(lambda), "PathQueryOptions.lambda [1/m]", lambda,
                            "finite and >= 0");
            detail::require(cemIterations >= 1, "PathQueryOptions.cemIterations", cemIterations, ">= 1");
            detail::require(cemSamples >= 2, "PathQueryOptions.cemSamples", cemSamples, ">= 2");
            detail::require(optimizationTime > 0.0 && std::isfinite(optimizationTime),
                            "PathQueryOptions.optimizationTime [s]", optimizationTime, "finite and > 0");
        }

        PathQueryResult planPath(const OccupancyGrid &grid, const Position &start, const Position &goal,
                                 const PathQueryOptions &options)
        {
            options.validate();
            const GridGeometry &g = grid.geometry();
            for (const auto &[what, p] : {std::pair<const char *, Position>{"start", start}, {"goal", goal}})
                if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !g.worldToCell(p))
                    throw InvalidArgument(std::string("planPath: the ") + what + " (" + formatNumber(p.x()) + ", " +
                                          formatNumber(p.y()) + ") is outside the grid");

            // The exploration loop's clearances: execution, and planning = that + margin; the field reaches the
            // planning clearance and two cells.
            const double execRadius = executionClearance(options.robotRadius, g.resolution);
            const double planRadius = execRadius + options.margin;
            DistanceField field(g, planRadius + 2.0 * g.resolution);
            field.compute([&grid](const Index &c) { return grid.state(c) == CellState::Occupied; });
            PlanningContext context(grid, field, planRadius, execRadius, options.seed);
            for (const auto &[what, p] : {std::pair<const char *, Position>{"start", start}, {"goal", goal}})
                if (!context.fitsForPlanning(p))
                    throw InvalidArgument(std::string("planPath: the robot (radius ") +
                                          formatNumber(options.robotRadius) + " m, margin " +
                                          formatNumber(options.margin) + " m) does not fit at the " + what + " (" +
                                          formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")");

            PathQueryResult r;
            const auto t0 = std::chrono::steady_clock::now();
            std::optional<std::vector<Position>> path;
            if (options.planner == "srm")
            {
                path = context.solve(
                    [&context]
                    {
                        auto srm = std::make_shared<planners::SRM>(context.planSetup()->getSpaceInformation());
                        srm->setLocalSeed(context.nextSeed());
                        return ompl::base::PlannerPtr(srm);
                    },
                    start, goal, options.planningTime, 0);  // it stops at its first solution: time cap only
            }
            else
            {
                BackendOptions b;
                b.planningTime = options.planningTime;
                b.iterations = options.iterations;
                SamplingBackend backend(context, options.planner, b);
                planners::TargetCandidate target;
                target.position = goal;
                path = backend.plan(start, target);
            }
            r.planningTime = seconds(t0);
            if (!path || path->size() < 2)
                return r;
            r.solved = true;
            r.path = std::move(*path);

            if (options.optimize)
            {
                const auto t1 = std::chrono::steady_clock::now();
                optimization::PathRewardOptions ro;
                ro.lambda = options.lambda;
                const auto reward = std::make_shared<optimization::PathReward>(grid, ro);
                const auto si = context.planSetup()->getSpaceInformation();
                const auto space = context.planSetup()->getStateSpace();
                optimization::CEMOptions o;
                o.iterations = options.cemIterations;
                o.samplesPerIteration = options.cemSamples;
                o.seed = options.seed;
                o.maxSegmentLength = 2.0;
                optimization::CEMPathOptimizer cem(si, reward, o);
                ompl::geometric::PathGeometric geometric(si);
                for (const Position &x : r.path)
                    geometric.append(planners::toState(space, x).get());
                const optimization::PathOptimizationResult cemResult = cem.optimize(geometric, options.optimizationTime);
                r.path = planners::pathPositions(geometric);
                r.informationBefore = cemResult.input.information;  // exact evaluations, by optimize()
                r.informationAfter = cemResult.output.information;
                r.optimizationTime = seconds(t1);
            }
            r.length = optimization::PathReward::pathLength(r.path);
            return r;
        }
    }  // namespace evaluation
}  // namespace srm
