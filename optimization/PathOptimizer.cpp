/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/optimization/PathOptimizer.h"

#include <string>
#include <utility>

#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include "srm/Exceptions.h"
#include "srm/planners/GridSetup.h"

namespace srm
{
    namespace optimization
    {
        PathOptimizer::PathOptimizer(std::string name, ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward)
          : si_(std::move(si)), reward_(std::move(reward)), name_(std::move(name))
        {
            if (!si_)
                throw InvalidArgument(name_ + ": the space information is null");
            if (!reward_)
                throw InvalidArgument(name_ + ": the reward is null");
            planners::planarSpaceType(*si_->getStateSpace());
        }

        PathOptimizer::~PathOptimizer() = default;

        PathOptimizationResult PathOptimizer::optimize(ompl::geometric::PathGeometric &path, double maxTime)
        {
            return optimize(path, ompl::base::timedPlannerTerminationCondition(maxTime));
        }

        PathOptimizationResult PathOptimizer::optimize(ompl::geometric::PathGeometric &path,
                                                       const ompl::base::PlannerTerminationCondition &ptc)
        {
            const ompl::time::point start = ompl::time::now();
            if (path.getStateCount() < 2)
                throw InvalidArgument(name_ + "::optimize: the path has " + std::to_string(path.getStateCount()) +
                                      " states, at least 2 are needed");
            PathOptimizationResult r;
            r.input = reward_->evaluate(path, Evaluation::Exact);
            r.output = r.input;
            r.lengthBound = r.input.length;

            const ompl::geometric::PathGeometric work = subdividePath(path, maxSegmentLength());
            const PathConstraints constraints(si_, work, maxTurningAngle(), r.lengthBound);
            if (constraints.inputPositions().size() < 3)
                r.converged = true;  // no interior via-point: nothing to vary
            else
            {
                std::vector<Position> best;
                if (search(constraints, ptc, r, best))
                {
                    path = constraints.toPath(best);
                    r.improved = true;
                    r.output = reward_->evaluate(path, Evaluation::Exact);
                }
            }
            r.time = ompl::time::seconds(ompl::time::now() - start);
            OMPL_DEBUG("%s: %u iterations, %zu accepted, %zu rejected, reward %g -> %g in %g s", name_.c_str(),
                       r.iterations, r.samplesAccepted, r.samplesRejected, r.input.reward, r.output.reward, r.time);
            return r;
        }
    }  // namespace optimization
}  // namespace srm
