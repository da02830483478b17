/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_START_H
#define SRM_EVALUATION_EXPLORATION_START_H

#include "srm/Types.h"
#include "srm/evaluation/ExplorationOptions.h"
#include "srm/evaluation/World.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief The default start of a world without one: the free cell nearest the centre of the largest
            connected region of cells where the robot fits (ties: lowest row, then column), yaw 0.
            \throw InvalidArgument when the robot fits nowhere. */
        Pose2D defaultStart(const World &world, double robotRadius);

        /** \brief The start of a run: ExplorationOptions::start, else the world's start, else defaultStart() for the
            radius the road map grows with (robot radius plus the clearance margins and one cell, so that planning and
            growth work from the first scan), or for the robot's own radius when nothing that wide fits. */
        Pose2D explorationStart(const World &world, const ExplorationOptions &options);
    }  // namespace evaluation
}  // namespace srm

#endif
