/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The exploration loop's planner backend on the road map G: the SRM planner (srm::planners::SRM) and distances on G.

#include <algorithm>
#include <cmath>
#include <limits>

#include "srm/evaluation/PlannerBackend.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            /** In the candidates' distances on G, road-map edges not yet known to be free (settleKnownEdges() marks
                the known ones Valid) are not used; only when that leaves no candidate at all do they count, at this
                many times their length (a robot cut off from the known part of G must not conclude "explored"). */
            constexpr double kUncheckedFactor = 2.0;
        }  // namespace

        RoadMapBackend::RoadMapBackend(PlanningContext &context, RoadMap &roadMap, const BackendOptions &options)
          : context_(&context)
          , roadMap_(&roadMap)
          , options_(options)
          , planner_(std::make_shared<planners::SRM>(context.planSetup()->getSpaceInformation()))
          , uncheckedFactor_(std::numeric_limits<double>::infinity())
        {
            planner_->setQueryConnections(options.queryConnections);
            planner_->setReconnectRadius(options.reconnectRadius);  // rejoin G where a lazy deletion splits it
            planner_->useRoadMap(roadMap);  // borrowed: the planner follows G's change journal, nothing is copied
        }

        RoadMapBackend::~RoadMapBackend() = default;

        std::string RoadMapBackend::name() const
        {
            return "srm";
        }

        std::size_t RoadMapBackend::prepare()
        {
            // Settle the Unchecked edges the map now decides: blocked by cells known Occupied (for the planning
            // radius) -> Invalid; free and through known cells only -> Valid. The others cross Unknown cells and stay
            // Unchecked. Lazy validation would find the blocked ones one failed query at a time (Alg. 1, bridging and
            // neighbour edges make many edges through space unknown when they were added), and the candidates'
            // distances on G use the Valid edges (kUncheckedFactor), so that a goal seems near only when a known way
            // leads there.
            // Valid edges are checked again too: walls seen since they were checked (or the range noise thickening a
            // wall) may block them, and a search trusts Valid edges.
            const planners::SettledEdges settled = planners::settleKnownEdges(
                *roadMap_, context_->grid(), *context_->planSetup()->getSpaceInformation(), true);
            return settled.invalid + settled.revoked;
        }

        bool RoadMapBackend::hasRelaxedDistances() const
        {
            return true;
        }

        bool RoadMapBackend::computeDistances(const Position &robot, bool relaxed)
        {
            // Distances on G from the robot, through the vertices the SRM planner connects the robot to: the nearest
            // ones (query connections) that a valid motion reaches.
            const RoadMap &rm = *roadMap_;
            robot_ = robot;
            uncheckedFactor_ = relaxed ? kUncheckedFactor : std::numeric_limits<double>::infinity();
            gainCache_.clear();
            fromVertex_.clear();
            const auto &setup = context_->planSetup();
            const ob::ScopedState<> from = planners::toState(setup->getStateSpace(), robot);
            const auto si = setup->getSpaceInformation();
            const bool startValid = si->isValid(from.get());
            vertexDistance_.assign(rm.vertexCount(), std::numeric_limits<double>::infinity());
            std::size_t sources = 0;
            const unsigned int connections = planner_->getQueryConnections();
            for (const std::size_t v : rm.nearestK(robot, connections + 1))
            {
                const Position q = rm.vertex(v).position;
                const ob::ScopedState<> to = planners::toState(setup->getStateSpace(), q);
                // From a place no longer valid for planning, the planner starts at escapePoint(); the execution check
                // stands in for that here.
                const bool reaches = startValid ? si->checkMotion(from.get(), to.get()) : context_->motionAllowed(robot, q);
                if (sources >= connections || !reaches)
                    continue;
                ++sources;
                const double offset = (q - robot).norm();
                const std::vector<double> d = rm.distancesFrom(v, nullptr, uncheckedFactor_);
                for (std::size_t k = 0; k < d.size(); ++k)
                    vertexDistance_[k] = std::min(vertexDistance_[k], d[k] + offset);
            }
            if (sources == 0)
            {
                // No vertex is reachable by a valid motion from here (the robot is boxed in by walls seen since, or G
                // has no vertex near): measure from the nearest vertices anyway, with straight-line offsets, so that
                // the frontiers stay candidates and the planner (escape motion, lazy checks) decides. Finishing as
                // "explored" here would be false.
                for (const std::size_t v : rm.nearestK(robot, 3))
                {
                    const double offset = (rm.vertex(v).position - robot).norm();
                    const std::vector<double> d = rm.distancesFrom(v, nullptr, uncheckedFactor_);
                    for (std::size_t k = 0; k < d.size(); ++k)
                        vertexDistance_[k] = std::min(vertexDistance_[k], d[k] + offset);
                    ++sources;
                }
            }
            if (sources == 0)
                vertexDistance_.clear();
            return !vertexDistance_.empty();
        }

        GoalChoice RoadMapBackend::goalFor(const FrontierCluster &cluster, const GoalFilter &filter)
        {
            // Of the 12 vertices seeing the cluster nearest to its cells, the one nearest to the robot on G whose scan
            // promises at least half of the best of them (and the minimum gain): the robot stops at the door of a room
            // it can see into rather than walking to the far wall.
            const RoadMap &rm = *roadMap_;
            const GridGeometry &g = context_->grid().geometry();
            GoalChoice choice;
            std::vector<std::size_t> seeing = cluster.vertices;
            if (seeing.empty())
                seeing = rm.nearestK(cluster.centroid, 8);
            std::vector<std::pair<double, std::size_t>> near;
            const std::size_t stride = std::max<std::size_t>(1, cluster.cells.size() / 32);
            for (const std::size_t v : seeing)
            {
                if (v >= vertexDistance_.size() || !std::isfinite(vertexDistance_[v]))
                    continue;
                const Position p = rm.vertex(v).position;
                if (filter.blacklisted(p) || !context_->fitsForPlanning(p))
                    continue;
                double df = std::numeric_limits<double>::infinity();
                for (std::size_t k = 0; k < cluster.cells.size(); k += stride)
                    df = std::min(df, (g.cellCenter(cluster.cells[k]) - p).squaredNorm());
                near.emplace_back(df, v);
            }
            const std::size_t rated = std::min<std::size_t>(12, near.size());
            std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(rated), near.end());
            std::vector<std::pair<double, std::size_t>> gains;
            double top = 0.0;
            for (std::size_t k = 0; k < rated; ++k)
            {
                const std::size_t v = near[k].second;
                auto it = gainCache_.find(v);
                if (it == gainCache_.end())
                    it = gainCache_.emplace(v, filter.information(rm.vertex(v).position)).first;
                gains.emplace_back(it->second, v);
                top = std::max(top, it->second);
            }
            double best = std::numeric_limits<double>::infinity();
            planners::TargetCandidate c;
            for (const auto &[info, v] : gains)
                if (info >= std::max(filter.minInformation, 0.5 * top) && vertexDistance_[v] < kAtRobotDistance)
                    choice.atRobot = true;  // where the robot stands and has scanned: no goal
                else if (info >= std::max(filter.minInformation, 0.5 * top) &&
                         (vertexDistance_[v] < best || (vertexDistance_[v] == best && c.vertex && v < *c.vertex)))
                {
                    best = vertexDistance_[v];
                    c.vertex = v;
                    c.position = rm.vertex(v).position;
                    c.information = info;
                }
            if (std::isfinite(best))
            {
                c.distance = best;
                choice.goal = c;
            }
            return choice;
        }

        std::function<double(const planners::TargetCandidate &, const planners::TargetCandidate &)>
        RoadMapBackend::distanceBetween()
        {
            // Room-to-room travel on G (straight lines for goals that are no vertex).
            return [this](const planners::TargetCandidate &a, const planners::TargetCandidate &b)
            {
                if (!a.vertex || !b.vertex)
                    return (a.position - b.position).norm();
                auto it = fromVertex_.find(*a.vertex);
                if (it == fromVertex_.end())
                    it = fromVertex_.emplace(*a.vertex, roadMap_->distancesFrom(*a.vertex, nullptr, uncheckedFactor_))
                             .first;
                const double d = it->second[*b.vertex];
                return std::isfinite(d) ? d : 1e6;
            };
        }

        std::optional<std::vector<Position>> RoadMapBackend::plan(const Position &robot,
                                                                  const planners::TargetCandidate &target)
        {
            // What the query learnt (edges found blocked or free, repairs) is written into G; its start and goal
            // vertices are not (they are no places of the map, and G would gain two per decision).
            return context_->solve([this] { return planner_; }, robot, target.position, options_.planningTime, 0,
                                   [this] { planner_->commitToRoadMap(false); });
        }

        bool RoadMapBackend::failureIsFinal() const
        {
            return false;
        }
    }  // namespace evaluation
}  // namespace srm
