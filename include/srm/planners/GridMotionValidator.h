/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_GRID_MOTION_VALIDATOR_H
#define SRM_PLANNERS_GRID_MOTION_VALIDATOR_H

#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/ClassForward.h>

#include "srm/planners/GridValidityChecker.h"

namespace srm
{
    namespace planners
    {
        OMPL_CLASS_FORWARD(GridMotionValidator);

        /** \brief Exact motion validator of a disc robot on a GridMap: checks every cell the motion sweeps.

            @par Short description
            The centre of the disc moves along the straight segment between the two positions (linear
            interpolation of x, y in RealVectorStateSpace and SE2StateSpace alike). The motion is valid when both
            ends lie inside the grid and every cell the segment crosses, found by the grid traversal of Amanatides
            and Woo (srm::traverseSegment()), passes GridValidityChecker::isCellValid(): the same test as the
            states', applied to each cell once. Unlike OMPL's DiscreteMotionValidator, which samples at a fixed
            resolution, this never steps over a thin obstacle whatever the motion's length, and costs
            O(length / resolution) cell look-ups.

            Counts valid and invalid motions (getValidMotionCount(), getInvalidMotionCount()). */
        class GridMotionValidator : public ompl::base::MotionValidator
        {
        public:
            /** \brief A validator using \a checker's map and radius. @throw InvalidArgument when \a checker is null. */
            GridMotionValidator(const ompl::base::SpaceInformationPtr &si, GridValidityCheckerPtr checker);

            /** \brief A validator using the GridValidityChecker installed in \a si.
                @throw InvalidArgument when si's state validity checker is not a GridValidityChecker. */
            explicit GridMotionValidator(const ompl::base::SpaceInformationPtr &si);

            /** \brief True when every cell the motion s1 -> s2 crosses is valid and both ends lie in the grid. */
            bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;

            /** \brief checkMotion(), and on failure the last valid state and its time along the motion: just before
                (within a hundredth of a cell) the point where the segment enters the first invalid cell or leaves the
                grid. lastValid.first may be null; it is left untouched, as is lastValid.second, when the motion is
                valid. When s1 itself is invalid, the time is 0 and the state a copy of s1. */
            bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                             std::pair<ompl::base::State *, double> &lastValid) const override;

            /** \brief Time t in [0, 1] at which the segment a -> b first enters an invalid cell or leaves the grid,
                or a negative value when the whole segment is valid. \a lastGoodEnter receives the time at which the
                segment entered the last valid cell before t (0 when t is 0). */
            double firstInvalidTime(const Position &a, const Position &b, double &lastGoodEnter) const;

            /** \brief The checker whose map and radius are used. */
            const GridValidityCheckerPtr &checker() const
            {
                return checker_;
            }

        private:
            GridValidityCheckerPtr checker_;
        };
    }  // namespace planners
}  // namespace srm

#endif
