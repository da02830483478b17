/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/GridMotionValidator.h"

#include <algorithm>
#include <string>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/RayTracing.h"

namespace srm
{
    namespace planners
    {
        namespace magic
        {
            /** \brief The last valid state of a failed motion is placed this far before the first invalid point,
                in cells (or halfway into the last valid cell when that is closer). */
            constexpr double kLastValidBackoffCells = 0.01;
        }  // namespace magic

        GridMotionValidator::GridMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                                 GridValidityCheckerPtr checker)
          : ompl::base::MotionValidator(si), checker_(std::move(checker))
        {
            if (!checker_)
                throw InvalidArgument("GridMotionValidator: null GridValidityChecker");
        }

        namespace
        {
            GridValidityCheckerPtr gridChecker(const ompl::base::SpaceInformationPtr &si)
            {
                auto checker = std::dynamic_pointer_cast<GridValidityChecker>(si->getStateValidityChecker());
                if (!checker)
                    throw InvalidArgument(
                        "GridMotionValidator: the space information's state validity checker is " +
                        std::string(si->getStateValidityChecker() ? "not a GridValidityChecker" : "not set"));
                return checker;
            }
        }  // namespace

        GridMotionValidator::GridMotionValidator(const ompl::base::SpaceInformationPtr &si)
          : GridMotionValidator(si, gridChecker(si))
        {
        }

        double GridMotionValidator::firstInvalidTime(const Position &a, const Position &b, double &lastGoodEnter) const
        {
            const GridValidityChecker &checker = *checker_;
            const GridGeometry &g = checker.map().geometry();
            lastGoodEnter = 0.0;
            if (!checker.isValidPosition(a))
                return 0.0;
            double bad = -1.0, enter = 0.0, exit = 0.0;
            traverseSegment(g, a, b,
                            [&](const Index &cell, double tEnter, double tExit)
                            {
                                if (!checker.isCellValidUnchecked(cell))
                                {
                                    bad = tEnter;
                                    return false;
                                }
                                enter = tEnter;
                                exit = tExit;
                                return true;
                            });
            // The end cell by worldToCell() as the states see it; it is outside the grid when the segment leaves it,
            // and then the traversal, clipped to the grid, ended where the segment leaves.
            if (bad < 0.0 && !checker.isValidPosition(b))
                bad = exit;
            if (bad >= 0.0)
                lastGoodEnter = std::min(enter, bad);
            return bad;
        }

        bool GridMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const
        {
            double enter = 0.0;
            const bool ok = firstInvalidTime(checker_->position(s1), checker_->position(s2), enter) < 0.0;
            if (ok)
                ++valid_;
            else
                ++invalid_;
            return ok;
        }

        bool GridMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                                              std::pair<ompl::base::State *, double> &lastValid) const
        {
            const Position a = checker_->position(s1);
            const Position b = checker_->position(s2);
            double enter = 0.0;
            const double bad = firstInvalidTime(a, b, enter);
            if (bad < 0.0)
            {
                ++valid_;
                return true;
            }
            ++invalid_;

            // Back off from the first invalid point into the last valid cell; confirm the state is valid there,
            // which rounding at a cell boundary could otherwise spoil.
            const double length = (b - a).norm();
            double t = 0.0;
            if (bad > 0.0 && length > 0.0)
            {
                const double backoff = magic::kLastValidBackoffCells * checker_->map().geometry().resolution / length;
                const double candidates[2] = {bad - std::min(backoff, 0.5 * (bad - enter)), 0.5 * (bad + enter)};
                for (const double c : candidates)
                {
                    if (c > 0.0 && checker_->isValidPosition(a + c * (b - a)))
                    {
                        t = c;
                        break;
                    }
                }
            }
            if (lastValid.first != nullptr)
            {
                if (t > 0.0)
                    si_->getStateSpace()->interpolate(s1, s2, t, lastValid.first);
                else
                    si_->copyState(lastValid.first, s1);
            }
            lastValid.second = t;
            return false;
        }
    }  // namespace planners
}  // namespace srm
