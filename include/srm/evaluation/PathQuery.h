/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_PATH_QUERY_H
#define SRM_EVALUATION_PATH_QUERY_H

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "srm/OccupancyGrid.h"
#include "srm/Types.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief Settings of planPath(). */
        struct PathQueryOptions
        {
            /** \brief "srm" (the SRM planner growing its own road map, standalone), or one of
                samplingPlannerNames(): "rrtstar", "rrtconnect", "rrt", "prmstar". */
            std::string planner{"srm"};
            /** \brief Robot radius [m], > 0; paths keep radius + half a cell diagonal + margin from Occupied cells
                (the exploration loop's planning clearance). */
            double robotRadius{0.2};
            /** \brief Extra clearance [m], >= 0. */
            double margin{0.05};
            /** \brief Wall-clock cap of the query [s], > 0, and termination checks of the sampling planners (a fixed
                count repeats exactly), >= 1. */
            double planningTime{1.0};
            unsigned int iterations{2000};
            /** \brief Seed of the planner's and the samplers' generators. */
            std::uint_fast32_t seed{1};
            /** \brief Refine the path with CEM (CEMPathOptimizer, the reward I exp(-lambda l) on the grid). */
            bool optimize{false};
            /** \brief lambda of the reward [1/m], >= 0; CEM's iterations (>= 1), samples per iteration (>= 2) and
                wall-clock cap [s] (> 0). */
            double lambda{0.2};
            unsigned int cemIterations{12};
            unsigned int cemSamples{32};
            double optimizationTime{0.5};
            /** \brief \throw InvalidArgument naming the field and its value (an unknown planner lists the known). */
            void validate() const;
        };

        /** \brief What planPath() found. */
        struct PathQueryResult
        {
            /** \brief An exact solution was found. */
            bool solved{false};
            /** \brief The path [m], start to goal, shortcut as the exploration loop shortcuts (and refined by CEM when
                asked); empty when not solved. */
            std::vector<Position> path;
            /** \brief Its length [m]. */
            double length{0.0};
            /** \brief With optimize: the expected information along the path [bits] before and after CEM. */
            std::optional<double> informationBefore, informationAfter;
            /** \brief Wall-clock times [s]. */
            double planningTime{0.0}, optimizationTime{0.0};
        };

        /** \brief One path query on a grid (a known map as OccupancyGrid::fromMap(), or a partial one): the planner
            in the exploration loop's planning setup (PlanningContext: Occupied cells are obstacles, Unknown is
            free), then, with options.optimize, CEM. Equal options give equal paths: the planners' generators are seeded,
            RRT*, RRTConnect and RRT count termination checks, SRM stops at its first solution (PRM* grows until the
            time cap, and any wall-clock cap that fires first ends a query early).
            \throw InvalidArgument for invalid options, or a start or goal outside the grid or where the robot does
            not fit (the message names it). */
        PathQueryResult planPath(const OccupancyGrid &grid, const Position &start, const Position &goal,
                                 const PathQueryOptions &options = PathQueryOptions());
    }  // namespace evaluation
}  // namespace srm

#endif
