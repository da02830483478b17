/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_PATH_FOLLOWER_H
#define SRM_EVALUATION_PATH_FOLLOWER_H

#include <cstddef>
#include <vector>

#include "srm/Types.h"
#include "srm/evaluation/ExplorationOptions.h"
#include "srm/evaluation/ExplorationResult.h"
#include "srm/evaluation/PlanningContext.h"
#include "srm/evaluation/World.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief The simulated robot's motion along a path: it turns in place at RobotModel::maxTurnRate towards the
            next waypoint, then drives straight at maxSpeed. Every motion is checked on the partial map
            (PlanningContext::motionAllowed()) before it is made, and independently against the ground truth
            (World::discFits() every 2 cm): a motion overlapping a true obstacle is counted as a collision. The
            pose is recorded at each waypoint reached. */
        class PathFollower
        {
        public:
            enum class Outcome
            {
                Moved,    ///< the time step was used up on the way
                Arrived,  ///< the last waypoint was reached
                Blocked   ///< the next motion is not allowed on the partial map
            };

            /** \param trajectory where reached waypoints are recorded; \param collisions counter of motions that
                overlap the ground truth. All references must outlive the follower. */
            PathFollower(const RobotModel &robot, const World &world, const PlanningContext &context, Pose2D start,
                         std::vector<TrajectoryPoint> &trajectory, std::size_t &collisions);

            /** \brief Follow \a path from its second point (the first is where the robot is). */
            void follow(std::vector<Position> path);
            /** \brief Forget the path. */
            void stop();
            /** \brief Advance for at most \a dt seconds; the time used is added to travelTime(). */
            Outcome advance(double dt);
            /** \brief Some motion of the rest of the path is no longer allowed on the partial map. */
            bool remainingPathBlocked() const;

            bool hasPath() const
            {
                return !path_.empty();
            }
            const std::vector<Position> &path() const
            {
                return path_;
            }
            const Pose2D &pose() const
            {
                return pose_;
            }
            Position position() const
            {
                return Position(pose_.x, pose_.y);
            }
            /** \brief Time spent turning and driving [s]. */
            double travelTime() const
            {
                return travelTime_;
            }
            /** \brief Distance driven [m]. */
            double pathLength() const
            {
                return pathLength_;
            }

        private:
            const RobotModel *robot_;
            const World *world_;
            const PlanningContext *context_;
            Pose2D pose_;
            std::vector<TrajectoryPoint> *trajectory_;
            std::size_t *collisions_;
            std::vector<Position> path_;
            std::size_t next_{0};
            double travelTime_{0.0};
            double pathLength_{0.0};
        };

        /** \brief \a a to \a b keeps a disc of \a radius clear of the ground truth's obstacles, checked every \a step
            metres (both ends included) with World::discFits(). */
        bool segmentFitsTruth(const World &world, const Position &a, const Position &b, double radius, double step);
    }  // namespace evaluation
}  // namespace srm

#endif
