/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Candidates.h"

namespace srm
{
    namespace evaluation
    {
        std::vector<planners::TargetCandidate> frontierCandidates(const FrontierResult &frontiers,
                                                                  PlannerBackend &backend, const Position &robot,
                                                                  bool relaxed, const GoalFilter &filter,
                                                                  GoalBook &book, const SemanticMap &semantic,
                                                                  const GridGeometry &geometry)
        {
            std::vector<planners::TargetCandidate> out;
            if (!backend.computeDistances(robot, relaxed))
                return out;
            for (std::size_t i = 0; i < frontiers.clusters.size(); ++i)
            {
                const FrontierCluster &cluster = frontiers.clusters[i];
                if (book.mostlyBlocked(cluster.cells))
                    continue;
                const GoalChoice choice = backend.goalFor(cluster, filter);
                if (!choice.goal)
                {
                    // Only the place where the robot stands (and has scanned) would do: the cluster cannot be cleared
                    // from here.
                    if (choice.atRobot)
                        book.block(cluster.cells);
                    continue;
                }
                planners::TargetCandidate c = *choice.goal;
                c.cluster = i;
                c.frontierCells = cluster.size();
                c.label = semantic.labelOf(cluster, geometry);
                out.push_back(c);
            }
            return out;
        }
    }  // namespace evaluation
}  // namespace srm
