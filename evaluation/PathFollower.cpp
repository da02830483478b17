/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/PathFollower.h"

#include <algorithm>
#include <cmath>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            /** To (-pi, pi]; \a a is a heading difference of at most a few turns. */
            double wrapAngle(double a)
            {
                while (a > M_PI)
                    a -= 2.0 * M_PI;
                while (a < -M_PI)
                    a += 2.0 * M_PI;
                return a;
            }
        }  // namespace

        bool segmentFitsTruth(const World &world, const Position &a, const Position &b, double radius, double step)
        {
            const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
            for (int k = 0; k <= n; ++k)
                if (!world.discFits(a + (b - a) * (static_cast<double>(k) / n), radius))
                    return false;
            return true;
        }

        std::size_t countTrajectoryCollisions(const World &world, const std::vector<TrajectoryPoint> &trajectory,
                                              double radius, double step)
        {
            if (!(step > 0.0) || !std::isfinite(step))
                throw InvalidArgument("countTrajectoryCollisions: step [m] must be finite and > 0, got " +
                                      detail::formatNumber(step));
            std::size_t collisions = 0;
            for (std::size_t i = 0; i < trajectory.size(); ++i)
            {
                const Position b(trajectory[i].pose.x, trajectory[i].pose.y);
                const Position a = i == 0 ? b : Position(trajectory[i - 1].pose.x, trajectory[i - 1].pose.y);
                if (!segmentFitsTruth(world, a, b, radius, step))
                    ++collisions;
            }
            return collisions;
        }

        PathFollower::PathFollower(const RobotModel &robot, const World &world, const PlanningContext &context,
                                   Pose2D start, std::vector<TrajectoryPoint> &trajectory, std::size_t &collisions)
          : robot_(&robot)
          , world_(&world)
          , context_(&context)
          , pose_(start)
          , trajectory_(&trajectory)
          , collisions_(&collisions)
        {
        }

        void PathFollower::follow(std::vector<Position> path)
        {
            path_ = std::move(path);
            next_ = 1;
        }

        void PathFollower::stop()
        {
            path_.clear();
            next_ = 0;
        }

        PathFollower::Outcome PathFollower::advance(double dt)
        {
            const RobotModel &robot = *robot_;
            double remaining = dt;
            while (remaining > 1e-12)
            {
                if (next_ >= path_.size())
                    return Outcome::Arrived;
                const Position target = path_[next_];
                const Position here = position();
                const Eigen::Vector2d delta = target - here;
                const double d = delta.norm();
                if (d < 1e-9)
                {
                    ++next_;
                    trajectory_->push_back({travelTime_, pose_});
                    continue;
                }
                const double heading = std::atan2(delta.y(), delta.x());
                const double turn = wrapAngle(heading - pose_.yaw);
                if (std::abs(turn) > 1e-9)
                {
                    const double need = std::abs(turn) / robot.maxTurnRate;
                    if (need <= remaining)
                    {
                        pose_.yaw = heading;
                        remaining -= need;
                        travelTime_ += need;
                    }
                    else
                    {
                        pose_.yaw = wrapAngle(pose_.yaw + std::copysign(robot.maxTurnRate * remaining, turn));
                        travelTime_ += remaining;
                        remaining = 0.0;
                        break;
                    }
                }
                const double move = std::min(d, robot.maxSpeed * remaining);
                const Position next = move >= d ? target : Position(here + delta * (move / d));
                if (!context_->motionAllowed(here, next))
                    return Outcome::Blocked;
                if (!segmentFitsTruth(*world_, here, next, robot.radius, 0.02))
                    ++*collisions_;
                pose_.x = next.x();
                pose_.y = next.y();
                pathLength_ += move;
                const double used = move / robot.maxSpeed;
                travelTime_ += used;
                remaining -= used;
                if (move >= d)
                {
                    ++next_;
                    trajectory_->push_back({travelTime_, pose_});
                }
            }
            return next_ >= path_.size() ? Outcome::Arrived : Outcome::Moved;
        }

        bool PathFollower::remainingPathBlocked() const
        {
            Position from = position();
            for (std::size_t k = next_; k < path_.size(); ++k)
            {
                if (!context_->motionAllowed(from, path_[k]))
                    return true;
                from = path_[k];
            }
            return false;
        }
    }  // namespace evaluation
}  // namespace srm
