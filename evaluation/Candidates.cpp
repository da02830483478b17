/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Candidates.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "srm/GridSearch.h"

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

        std::vector<std::size_t> completeCandidates(std::vector<planners::TargetCandidate> &candidates,
                                                    const FrontierResult &frontiers, PlannerBackend &fallback,
                                                    const Position &robot, const GoalFilter &filter, GoalBook &book,
                                                    const SemanticMap &semantic, const GridGeometry &geometry)
        {
            std::vector<bool> covered(frontiers.clusters.size(), false);
            for (const auto &c : candidates)
                covered.at(c.cluster) = true;
            std::vector<std::size_t> added;
            if (std::find(covered.begin(), covered.end(), false) == covered.end())
                return added;
            for (auto &c : frontierCandidates(frontiers, fallback, robot, false, filter, book, semantic, geometry))
                if (!covered[c.cluster])
                {
                    added.push_back(c.cluster);
                    candidates.push_back(std::move(c));
                }
            return added;
        }

        std::map<std::string, std::size_t> clustersLeftByReason(const FrontierResult &frontiers,
                                                                const OccupancyGrid &grid, const DistanceField &field,
                                                                const Position &robot, double radius,
                                                                const GoalBook &book, const GainRays &rays,
                                                                double minInformation)
        {
            const GridGeometry &g = grid.geometry();
            std::map<std::string, std::size_t> left;
            std::optional<GridSearch> search;
            if (const auto cell = g.worldToCell(robot))
            {
                search.emplace(g);
                const DistanceField::ClearanceTest clear = field.clearanceTest(radius);
                search->run({g.linear(*cell)}, [&](const Index &c)
                            { return grid.state(c) != CellState::Occupied && field.clears(c, clear); });
            }
            for (const FrontierCluster &cluster : frontiers.clusters)
            {
                std::vector<Position> reached;
                for (const Index &c : cluster.cells)
                    if (search && std::isfinite(search->distance(g.linear(c))))
                        reached.push_back(g.cellCenter(c));
                std::string why;
                if (reached.empty())
                    why = "unreachable";
                else if (book.mostlyBlocked(cluster.cells))
                    why = "unobservable";
                else if (std::any_of(reached.begin(), reached.end(),
                                     [&](const Position &p) { return book.isBlacklisted(p); }))
                    why = "blacklisted";
                else
                {
                    double best = 0.0;
                    const std::size_t stride = std::max<std::size_t>(1, reached.size() / 8);
                    for (std::size_t k = 0; k < reached.size(); k += stride)
                        best = std::max(best, grid.informationGain(reached[k], rays));
                    why = best < minInformation ? "low_information" : "no_goal";
                }
                ++left[why];
            }
            return left;
        }

        bool nothingLeftToExplore(const std::map<std::string, std::size_t> &reasons)
        {
            return reasons.count("blacklisted") == 0 && reasons.count("no_goal") == 0;
        }
    }  // namespace evaluation
}  // namespace srm
