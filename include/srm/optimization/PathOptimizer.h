/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OPTIMIZATION_PATH_OPTIMIZER_H
#define SRM_OPTIMIZATION_PATH_OPTIMIZER_H

#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/ClassForward.h>

#include "srm/Types.h"
#include "srm/optimization/PathReward.h"

namespace srm
{
    namespace optimization
    {
        OMPL_CLASS_FORWARD(PathOptimizer);

        /** \brief Base of the informative path optimizers (CEMPathOptimizer, NLoptPathOptimizer): the shape of
            ompl::geometric::PathSimplifier (constructed from a SpaceInformation, optimize() in place under a
            termination condition), and everything the methods share.

            optimize() checks the path, evaluates it exactly (PathOptimizationResult::input, the length bound
            l(P_hat)), subdivides it (maxSegmentLength()), builds the constraints (PathConstraints with
            maxTurningAngle()), and, when there is an interior via-point to vary, lets the method search
            (search()). A better path that the method found replaces the input, evaluated exactly; the result is
            never worse than the input. Not thread-safe. */
        class PathOptimizer
        {
        public:
            virtual ~PathOptimizer();
            PathOptimizer(const PathOptimizer &) = delete;
            PathOptimizer &operator=(const PathOptimizer &) = delete;

            /** \brief Optimise \a path in place; it is replaced only by a better path that satisfies every
                constraint (exact reward), otherwise left unchanged.
                @throw InvalidArgument when the path has fewer than 2 states. */
            PathOptimizationResult optimize(ompl::geometric::PathGeometric &path,
                                            const ompl::base::PlannerTerminationCondition &ptc);

            /** \brief optimize() with a time limit [s]. */
            PathOptimizationResult optimize(ompl::geometric::PathGeometric &path, double maxTime);

            /** \brief The reward model. */
            const PathRewardConstPtr &reward() const
            {
                return reward_;
            }

            /** \brief The space information. */
            const ompl::base::SpaceInformationPtr &getSpaceInformation() const
            {
                return si_;
            }

            /** \brief The class name, used in messages ("CEMPathOptimizer", ...). */
            const std::string &getName() const
            {
                return name_;
            }

        protected:
            /** \brief @throw InvalidArgument when \a si or \a reward is null or the space is not planar. */
            PathOptimizer(std::string name, ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward);

            /** \brief The subdivision of the input (the options' maxSegmentLength, 0: none) [m]. */
            virtual double maxSegmentLength() const = 0;
            /** \brief The turning limit of the constraints (the options' maxTurningAngle) [rad]. */
            virtual double maxTurningAngle() const = 0;

            /** \brief The method: vary the interior via-points of constraints.inputPositions() (at least 3 points)
                under \a constraints until \a ptc or its own end; fill \a r's counters and flags (iterations,
                samples, converged, terminated, bestRewardPerIteration). Returns true with \a best (all positions,
                ends included) when a candidate's exact reward beat r.input.reward. */
            virtual bool search(const PathConstraints &constraints, const ompl::base::PlannerTerminationCondition &ptc,
                                PathOptimizationResult &r, std::vector<Position> &best) = 0;

            ompl::base::SpaceInformationPtr si_;
            PathRewardConstPtr reward_;

        private:
            std::string name_;
        };
    }  // namespace optimization
}  // namespace srm

#endif
