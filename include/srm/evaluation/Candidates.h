/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_CANDIDATES_H
#define SRM_EVALUATION_CANDIDATES_H

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/OccupancyGrid.h"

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

        /** \brief Complete \a candidates with \a fallback's: the clusters of \a frontiers that no candidate covers (the
            run's planner found them no goal, e.g. a frontier cell its road map cannot be joined to) get
            \a fallback's goal, when it has one (frontierCandidates() with \a fallback, distances not relaxed).
            \return the clusters added, in the order appended; none (and no search) when every cluster is covered. */
        std::vector<std::size_t> completeCandidates(std::vector<planners::TargetCandidate> &candidates,
                                                    const FrontierResult &frontiers, PlannerBackend &fallback,
                                                    const Position &robot, const GoalFilter &filter, GoalBook &book,
                                                    const SemanticMap &semantic, const GridGeometry &geometry);

        /** \brief Why each frontier cluster of \a frontiers is left when no backend offers a candidate, counted by
            reason: "unreachable" (no cell of it reached by a grid search from \a robot over the cells that are not
            Occupied, Unknown counted as free, where the robot fits with \a radius by \a field), "unobservable"
            (given up in \a book: scanned from its goal, it stayed), "blacklisted" (a reached cell lies within a
            blacklisted goal's radius), "low_information" (a scan at any of up to 8 reached cells, spread over the
            cluster, would bring less than \a minInformation bits with \a rays), "no_goal" (none of these). */
        std::map<std::string, std::size_t> clustersLeftByReason(const FrontierResult &frontiers,
                                                                const OccupancyGrid &grid, const DistanceField &field,
                                                                const Position &robot, double radius,
                                                                const GoalBook &book, const GainRays &rays,
                                                                double minInformation);

        /** \brief A run without candidates has explored its world when no cluster is left "blacklisted" or
            "no_goal" (clustersLeftByReason()): what is left cannot be reached, observed or is not worth a scan. */
        bool nothingLeftToExplore(const std::map<std::string, std::size_t> &reasons);
    }  // namespace evaluation
}  // namespace srm

#endif
