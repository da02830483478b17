/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Validation of the exploration's options (ExplorationOptions.h).

#include "srm/evaluation/ExplorationOptions.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/evaluation/PlannerBackend.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            using detail::formatNumber;

            void requirePositive(double v, const char *field)
            {
                if (!(v > 0.0) || !std::isfinite(v))
                    throw InvalidArgument(std::string(field) + " must be finite and > 0, got " + formatNumber(v));
            }

            void requireNonNegative(double v, const char *field)
            {
                if (!(v >= 0.0) || !std::isfinite(v))
                    throw InvalidArgument(std::string(field) + " must be finite and >= 0, got " + formatNumber(v));
            }
        }  // namespace

        void RobotModel::validate() const
        {
            requirePositive(radius, "RobotModel.radius [m]");
            requirePositive(maxSpeed, "RobotModel.maxSpeed [m/s]");
            requirePositive(maxTurnRate, "RobotModel.maxTurnRate [rad/s]");
            requirePositive(scanRate, "RobotModel.scanRate [Hz]");
        }

        void ExplorationOptions::validate() const
        {
            robot.validate();
            laser.validate();
            frontier.validate();
            roadMap.validate();
            requireNonNegative(growthMargin, "ExplorationOptions.growthMargin [m]");
            requireNonNegative(planningMargin, "ExplorationOptions.planningMargin [m]");
            if (!(misclassificationRate >= 0.0 && misclassificationRate <= 1.0))
                throw InvalidArgument("ExplorationOptions.misclassificationRate must be in [0, 1], got " +
                                      formatNumber(misclassificationRate));
            requirePositive(planningTime, "ExplorationOptions.planningTime [s]");
            if (plannerIterations < 1)
                throw InvalidArgument("ExplorationOptions.plannerIterations must be >= 1, got 0");
            if (cemIterations < 1)
                throw InvalidArgument("ExplorationOptions.cemIterations must be >= 1, got 0");
            if (cemSamples < 2)
                throw InvalidArgument("ExplorationOptions.cemSamples must be >= 2, got " + std::to_string(cemSamples));
            requirePositive(optimizationTime, "ExplorationOptions.optimizationTime [s]");
            requireNonNegative(lambda, "ExplorationOptions.lambda [1/m]");
            requireNonNegative(decisionLambda, "ExplorationOptions.decisionLambda [1/m]");
            requireNonNegative(blacklistRadius, "ExplorationOptions.blacklistRadius [m]");
            if (maxAttempts < 1)
                throw InvalidArgument("ExplorationOptions.maxAttempts must be >= 1, got 0");
            if (stuckDecisions < 1)
                throw InvalidArgument("ExplorationOptions.stuckDecisions must be >= 1, got 0");
            requirePositive(missionTimeLimit, "ExplorationOptions.missionTimeLimit [s]");
            if (maxDecisions < 1)
                throw InvalidArgument("ExplorationOptions.maxDecisions must be >= 1, got 0");
            const std::vector<std::string> planners = plannerBackendNames();
            if (!planner.empty() && std::find(planners.begin(), planners.end(), planner) == planners.end())
                throw InvalidArgument("ExplorationOptions.planner: unknown planner '" + planner + "' (known: " +
                                      srm::detail::joinNames(planners) + ")");
            if (!labeller.empty() && labeller != "ground-truth" && labeller != "geometric")
                throw InvalidArgument("ExplorationOptions.labeller: unknown labeller '" + labeller +
                                      "' (known: ground-truth, geometric)");
            if (start && (!std::isfinite(start->x) || !std::isfinite(start->y) || !std::isfinite(start->yaw)))
                throw InvalidArgument("ExplorationOptions.start must be finite, got (" + formatNumber(start->x) + ", " +
                                      formatNumber(start->y) + ", " + formatNumber(start->yaw) + ")");
        }
    }  // namespace evaluation
}  // namespace srm
