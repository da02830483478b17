/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// PathConstraints (validity, turning angle, minimum segment length of a candidate path) and subdividePath().

#include "srm/optimization/PathReward.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/RayTracing.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

#include "PathRewardDetail.h"

namespace srm
{
    namespace optimization
    {
        PathConstraints::PathConstraints(const ompl::base::SpaceInformationPtr &si,
                                         const ompl::geometric::PathGeometric &input, double maxTurningAngle,
                                         double lengthBound)
          : si_(si), maxTurn_(maxTurningAngle), lengthBound_(lengthBound)
        {
            if (!si_)
                throw InvalidArgument("PathConstraints: the space information is null");
            if (input.getStateCount() < 2)
                throw InvalidArgument("PathConstraints: the input path has " + std::to_string(input.getStateCount()) +
                                      " states, at least 2 are needed");
            detail::require(maxTurningAngle >= 0.0 && maxTurningAngle <= M_PI, "PathConstraints: maxTurningAngle [rad]",
                    maxTurningAngle, "in [0, pi]");
            detail::require(lengthBound >= 0.0 && std::isfinite(lengthBound), "PathConstraints: lengthBound [m]", lengthBound,
                    ">= 0, finite");
            planners::planarSpaceType(*si_->getStateSpace());
            input_ = planners::pathPositions(input);
            states_.resize(input_.size(), nullptr);
            for (std::size_t i = 0; i < states_.size(); ++i)
                states_[i] = si_->allocState();
            si_->copyState(states_.front(), input.getState(0));
            si_->copyState(states_.back(), input.getState(static_cast<unsigned int>(input.getStateCount() - 1)));
        }

        PathConstraints::~PathConstraints()
        {
            for (ompl::base::State *s : states_)
                si_->freeState(s);
        }

        double PathConstraints::maxTurningAngle(const std::vector<Position> &positions)
        {
            double worst = 0.0;
            for (std::size_t i = 1; i + 1 < positions.size(); ++i)
            {
                const Position a = positions[i] - positions[i - 1];
                const Position b = positions[i + 1] - positions[i];
                if (a.norm() < magic::kDegenerateLength || b.norm() < magic::kDegenerateLength)
                    continue;
                const double cross = a.x() * b.y() - a.y() * b.x();
                worst = std::max(worst, std::atan2(std::abs(cross), a.dot(b)));
            }
            return worst;
        }

        void PathConstraints::writeStates(const std::vector<Position> &positions) const
        {
            const ompl::base::StateSpace &space = *si_->getStateSpace();
            const std::size_t n = input_.size();
            for (std::size_t i = 1; i + 1 < n; ++i)
            {
                const Position next = i + 2 == n ? input_.back() : positions[i + 1];
                const Position d = next - positions[i];
                planners::toState(space, positions[i], std::atan2(d.y(), d.x()), states_[i]);
            }
        }

        PathViolation PathConstraints::check(const std::vector<Position> &positions) const
        {
            const std::size_t n = input_.size();
            if (positions.size() != n)
                throw InvalidArgument("PathConstraints::check: " + std::to_string(positions.size()) +
                                      " positions for a path of " + std::to_string(n) + " states");
            auto at = [&](std::size_t i) -> const Position &
            { return i == 0 ? input_.front() : (i + 1 == n ? input_.back() : positions[i]); };
            double length = 0.0;
            for (std::size_t i = 1; i < n; ++i)
                length += (at(i) - at(i - 1)).norm();
            if (length > lengthBound_ * (1.0 + 1e-12))
                return PathViolation::Length;
            for (std::size_t i = 1; i + 1 < n; ++i)
            {
                const Position a = at(i) - at(i - 1), b = at(i + 1) - at(i);
                if (a.norm() < magic::kDegenerateLength || b.norm() < magic::kDegenerateLength)
                    continue;
                const double cross = a.x() * b.y() - a.y() * b.x();
                if (std::atan2(std::abs(cross), a.dot(b)) > maxTurn_ + 1e-12)
                    return PathViolation::Turning;
            }
            writeStates(positions);
            for (std::size_t i = 1; i + 1 < n; ++i)
                if (!si_->satisfiesBounds(states_[i]) || !si_->isValid(states_[i]))
                    return PathViolation::State;
            for (std::size_t i = 1; i < n; ++i)
                if (!si_->checkMotion(states_[i - 1], states_[i]))
                    return PathViolation::Motion;
            return PathViolation::None;
        }

        ompl::geometric::PathGeometric PathConstraints::toPath(const std::vector<Position> &positions) const
        {
            if (positions.size() != input_.size())
                throw InvalidArgument("PathConstraints::toPath: " + std::to_string(positions.size()) +
                                      " positions for a path of " + std::to_string(input_.size()) + " states");
            writeStates(positions);
            ompl::geometric::PathGeometric path(si_);
            for (const ompl::base::State *s : states_)
                path.append(s);
            return path;
        }

        ompl::geometric::PathGeometric subdividePath(const ompl::geometric::PathGeometric &path,
                                                     double maxSegmentLength)
        {
            detail::require(maxSegmentLength >= 0.0 && std::isfinite(maxSegmentLength), "subdividePath: maxSegmentLength [m]",
                    maxSegmentLength, ">= 0, finite");
            if (maxSegmentLength == 0.0 || path.getStateCount() < 2)
                return path;
            const std::vector<Position> p = planners::pathPositions(path);
            const ompl::base::SpaceInformationPtr &si = path.getSpaceInformation();
            ompl::geometric::PathGeometric out(si);
            out.append(path.getState(0));
            ompl::base::State *tmp = si->allocState();
            for (std::size_t i = 1; i < p.size(); ++i)
            {
                const double len = (p[i] - p[i - 1]).norm();
                const auto pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(len / maxSegmentLength - 1e-9)));
                for (unsigned int j = 1; j < pieces; ++j)
                {
                    si->getStateSpace()->interpolate(path.getState(static_cast<unsigned int>(i - 1)),
                                                     path.getState(static_cast<unsigned int>(i)),
                                                     static_cast<double>(j) / pieces, tmp);
                    out.append(tmp);
                }
                out.append(path.getState(static_cast<unsigned int>(i)));
            }
            si->freeState(tmp);
            return out;
        }
    }  // namespace optimization
}  // namespace srm
