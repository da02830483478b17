/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/optimization/InformationObjective.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/planners/GridSetup.h"

namespace srm
{
    namespace optimization
    {
        namespace
        {

        }  // namespace

        void InformationObjectiveOptions::validate() const
        {
            detail::require(epsilon > 0.0 && epsilon <= 1.0, "InformationObjectiveOptions: epsilon", epsilon, "in (0, 1]");
            detail::require(informationScale >= 0.0 && std::isfinite(informationScale),
                    "InformationObjectiveOptions: informationScale [bits/m]", informationScale, ">= 0, finite");
            detail::require(integrationStep >= 0.0 && std::isfinite(integrationStep),
                    "InformationObjectiveOptions: integrationStep [m]", integrationStep, ">= 0, finite");
            detail::require(directionBins >= 4, "InformationObjectiveOptions: directionBins", directionBins, ">= 4");
            detail::require(costThreshold >= 0.0 && std::isfinite(costThreshold),
                    "InformationObjectiveOptions: costThreshold [m]", costThreshold, ">= 0, finite");
        }

        InformationObjective::InformationObjective(const ompl::base::SpaceInformationPtr &si, PathRewardConstPtr reward,
                                                   const InformationObjectiveOptions &options)
          : ompl::base::OptimizationObjective(si), reward_(std::move(reward)), options_(options)
        {
            options_.validate();
            if (!reward_)
                throw InvalidArgument("InformationObjective: the reward is null");
            if (options_.informationScale <= 0.0)
                throw InvalidArgument(
                    "InformationObjective: informationScale = 0; give it, or construct the "
                    "objective with a reference path to derive it");
            scale_ = options_.informationScale;
            init();
        }

        InformationObjective::InformationObjective(const ompl::base::SpaceInformationPtr &si, PathRewardConstPtr reward,
                                                   const ompl::geometric::PathGeometric &referencePath,
                                                   const InformationObjectiveOptions &options)
          : ompl::base::OptimizationObjective(si), reward_(std::move(reward)), options_(options)
        {
            options_.validate();
            if (!reward_)
                throw InvalidArgument("InformationObjective: the reward is null");
            // information() does not depend on the scale; init() needs it only for the threshold and heuristic.
            init();
            scale_ = options_.informationScale > 0.0
                         ? options_.informationScale
                         : reward_->options().lambda * information(planners::pathPositions(referencePath));
            if (!(scale_ > 0.0))
                throw InvalidArgument(
                    "InformationObjective: the reference path reveals no information (or lambda is "
                    "0), so it cannot set informationScale; give informationScale");
        }

        void InformationObjective::init()
        {
            type_ = planners::planarSpaceType(*si_->getStateSpace());
            step_ = options_.integrationStep > 0.0 ? options_.integrationStep : reward_->latticeSpacing();
            description_ = "SRM information-aware path cost";
            setCostThreshold(ompl::base::Cost(options_.costThreshold));
            const double eps = options_.epsilon;
            const planners::PlanarSpaceType type = type_;
            // Admissible: every path to the goal region is at least as long, in the plane, as the distance to the
            // nearest goal state minus the region's threshold (a state-space distance, never below the planar one),
            // and costs at least epsilon per metre. Goals of other kinds get 0.
            setCostToGoHeuristic(
                [eps, type](const ompl::base::State *state, const ompl::base::Goal *goal)
                {
                    const Position p = planners::planarPosition(state, type);
                    double d = std::numeric_limits<double>::infinity();
                    double threshold = 0.0;
                    if (const auto *g = dynamic_cast<const ompl::base::GoalState *>(goal))
                    {
                        d = (planners::planarPosition(g->getState(), type) - p).norm();
                        threshold = g->getThreshold();
                    }
                    else if (const auto *gs = dynamic_cast<const ompl::base::GoalStates *>(goal))
                    {
                        for (std::size_t i = 0; i < gs->getStateCount(); ++i)
                            d = std::min(
                                d, (planners::planarPosition(gs->getState(static_cast<unsigned int>(i)), type) - p)
                                       .norm());
                        threshold = gs->getThreshold();
                    }
                    if (!std::isfinite(d))
                        return ompl::base::Cost(0.0);
                    return ompl::base::Cost(eps * std::max(0.0, d - threshold));
                });
        }

        ompl::base::Cost InformationObjective::stateCost(const ompl::base::State *) const
        {
            return identityCost();
        }

        double InformationObjective::noveltyDensity(const Position &position, double heading) const
        {
            const std::int64_t cell = reward_->latticeIndex(position);
            if (cell < 0)
                return 0.0;
            const int bins = options_.directionBins;
            const double width = 2.0 * M_PI / bins;
            double w = std::fmod(heading, 2.0 * M_PI);
            if (w < 0.0)
                w += 2.0 * M_PI;
            const int bin = static_cast<int>(std::floor(w / width + 0.5)) % bins;
            if (novelty_.empty())
                novelty_.assign(reward_->latticeCellCount() * static_cast<std::size_t>(bins),
                                std::numeric_limits<float>::quiet_NaN());
            float &cached = novelty_[static_cast<std::size_t>(cell * bins + bin)];
            if (!std::isnan(cached))
                return static_cast<double>(cached);
            // The step that ends at the lattice cell's centre, along the bin's direction.
            const PathRewardOptions &ro = reward_->options();
            const double direction = bin * width;
            const bool fullCircle = ro.rays.fov >= 2.0 * M_PI - 1e-12;
            const double yaw = fullCircle ? ro.rays.yaw : direction + ro.rays.yaw;
            const Position x = reward_->latticeCenter(cell);
            const Position previous = x - ro.scanSpacing * Position(std::cos(direction), std::sin(direction));
            const double nu = reward_->scanNovelty(x, previous, yaw) / ro.scanSpacing;
            cached = static_cast<float>(nu);
            return nu;
        }

        double InformationObjective::costPerMetre(const Position &position, double heading) const
        {
            return std::max(options_.epsilon, std::exp(-noveltyDensity(position, heading) / scale_));
        }

        template <class F>
        double InformationObjective::integrate(const Position &a, const Position &b, F &&f) const
        {
            const double length = (b - a).norm();
            if (length <= 0.0)
                return 0.0;
            const double n = std::max(1.0, std::ceil(length / step_ - 1e-9));
            const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
            double sum = 0.0;
            for (double k = 0.5; k < n; k += 1.0)
                sum += f(noveltyDensity(a + (k / n) * (b - a), heading));
            return sum * length / n;
        }

        double InformationObjective::segmentCost(const Position &a, const Position &b) const
        {
            const auto w = [&](double nu) { return std::max(options_.epsilon, std::exp(-nu / scale_)); };
            return 0.5 * (integrate(a, b, w) + integrate(b, a, w));
        }

        double InformationObjective::pathCost(const std::vector<Position> &path) const
        {
            double c = 0.0;
            for (std::size_t i = 1; i < path.size(); ++i)
                c += segmentCost(path[i - 1], path[i]);
            return c;
        }

        double InformationObjective::information(const std::vector<Position> &path) const
        {
            double sum = 0.0;
            for (std::size_t i = 1; i < path.size(); ++i)
                sum += integrate(path[i - 1], path[i], [](double nu) { return nu; });
            return sum;
        }

        ompl::base::Cost InformationObjective::motionCost(const ompl::base::State *s1,
                                                          const ompl::base::State *s2) const
        {
            return ompl::base::Cost(
                segmentCost(planners::planarPosition(s1, type_), planners::planarPosition(s2, type_)));
        }

        ompl::base::Cost InformationObjective::motionCostHeuristic(const ompl::base::State *s1,
                                                                   const ompl::base::State *s2) const
        {
            const double d = (planners::planarPosition(s2, type_) - planners::planarPosition(s1, type_)).norm();
            return ompl::base::Cost(options_.epsilon * d);
        }
    }  // namespace optimization
}  // namespace srm
