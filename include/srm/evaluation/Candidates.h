/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_CANDIDATES_H
#define SRM_EVALUATION_CANDIDATES_H

#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/SemanticMap.h"
#include "srm/Types.h"
#include "srm/evaluation/GoalBook.h"
#include "srm/evaluation/PlannerBackend.h"
#include "srm/planners/ExplorationStrategy.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief The candidate goals of one decision: every frontier cluster that \a book has not given up becomes
            a candidate when \a backend finds it a goal (PlannerBackend::goalFor(), after computeDistances(\a robot,
            \a relaxed)), labelled from \a semantic. A cluster whose only goal is where the robot stands (and has
            scanned) is given up in \a book. The strategies choose among the result
            (planners::ExplorationStrategy). */
        std::vector<planners::TargetCandidate> frontierCandidates(const FrontierResult &frontiers,
                                                                  PlannerBackend &backend, const Position &robot,
                                                                  bool relaxed, const GoalFilter &filter,
                                                                  GoalBook &book, const SemanticMap &semantic,
                                                                  const GridGeometry &geometry);
    }  // namespace evaluation
}  // namespace srm

#endif
