/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_PLANNING_CONTEXT_H
#define SRM_EVALUATION_PLANNING_CONTEXT_H

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/geometric/SimpleSetup.h>

#include "srm/DistanceField.h"
#include "srm/OccupancyGrid.h"
#include "srm/Types.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief Clearance of executed motions [m] for a robot of \a robotRadius on a grid of \a resolution: the grid
            checkers measure between cell centres, and half a cell diagonal more keeps the disc clear of the obstacle
            cells' squares (what World::discFits() checks). Planning adds its margin to it. */
        inline double executionClearance(double robotRadius, double resolution)
        {
            return robotRadius + 0.5 * std::sqrt(2.0) * resolution;
        }

        /** \brief What every planner backend of the exploration loop shares: the two OMPL setups on the partial map
            (planning with the robot radius plus half a cell diagonal plus the planning margin, execution without the
            margin), the motion rules (valid motions, the escape from a place walls seen since made too tight,
            deterministic shortcutting) and the seeded state samplers.

            The setups check against \a grid and \a field, which must outlive the context. Samplers of the planning
            space take seeds from one counter (nextSeed()), so that equal seeds give equal runs. */
        class PlanningContext
        {
        public:
            /** \param planRadius clearance of planned motions [m]; \param execRadius of executed motions [m];
                \param seed first value of the sampler seed counter. */
            PlanningContext(const OccupancyGrid &grid, const DistanceField &field, double planRadius, double execRadius,
                            std::uint_fast32_t seed);
            PlanningContext(const PlanningContext &) = delete;
            PlanningContext &operator=(const PlanningContext &) = delete;

            const OccupancyGrid &grid() const
            {
                return *grid_;
            }
            const DistanceField &field() const
            {
                return *field_;
            }
            double planRadius() const
            {
                return planRadius_;
            }
            double execRadius() const
            {
                return execRadius_;
            }
            /** \brief The setup planners run in (planning clearance). */
            const ompl::geometric::SimpleSetupPtr &planSetup() const
            {
                return planSetup_;
            }
            /** \brief The next seed of the counter that also seeds the planning space's samplers. */
            std::uint_fast32_t nextSeed()
            {
                return ++seed_;
            }

            /** \brief The robot fits at \a p with the planning clearance. */
            bool fitsForPlanning(const Position &p) const;
            /** \brief A motion the robot may make: valid on the current map (execution clearance, or the planning one
                when \a planning), or, from a place that is no longer valid for execution (a wall seen close by), one
                that never comes nearer to an obstacle than the robot already is and never enters an Occupied cell. */
            bool motionAllowed(const Position &a, const Position &b, bool planning = false) const;
            /** \brief The nearest place within 1 m of \a from, valid for planning, that motionAllowed() reaches. */
            std::optional<Position> escapePoint(const Position &from) const;
            /** \brief Line-of-sight shortcutting, deterministic: the path is first cut into pieces of at most 0.1 m;
                from each kept point, as far along the path as a valid motion (planning clearance, or the execution
                one when \a planning is false) reaches; a first motion that leaves an invalid place is kept as it is. */
            std::vector<Position> shortcut(const std::vector<Position> &points, bool planning = true) const;

            /** \brief Solve the query \a from -> \a goal in planSetup() with the planner \a allocate returns
                (called once the setup is cleared), within \a planningTime seconds and, when \a iterations > 0, that
                many termination checks (a fixed count makes sampling planners reproducible). A robot whose place is
                no longer valid for planning starts at escapePoint(). \a afterSolve (optional) runs after the solve,
                whatever its outcome. \return the shortcut path, or nothing when no exact solution was found. */
            std::optional<std::vector<Position>> solve(const std::function<ompl::base::PlannerPtr()> &allocate,
                                                       const Position &from,
                                                       const Position &goal, double planningTime, unsigned int iterations,
                                                       const std::function<void()> &afterSolve = {});

        private:
            const OccupancyGrid *grid_;
            const DistanceField *field_;
            double planRadius_;
            double execRadius_;
            std::uint_fast32_t seed_;
            ompl::geometric::SimpleSetupPtr planSetup_;
            ompl::geometric::SimpleSetupPtr execSetup_;
        };
    }  // namespace evaluation
}  // namespace srm

#endif
