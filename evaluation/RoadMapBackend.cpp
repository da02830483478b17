/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The exploration loop's planner backend on the road map G: the SRM planner (srm::planners::SRM) and distances on G.

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>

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
            /** Vertices within this distance of the robot [m] in line of sight are sources of the distances on G. */
            constexpr double kSourceRadius = 3.0;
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
            fromVertex_.clear();
            const auto &setup = context_->planSetup();
            const ob::ScopedState<> from = planners::toState(setup->getStateSpace(), robot);
            const auto si = setup->getSpaceInformation();
            const bool startValid = si->isValid(from.get());
            // The sources: the vertices the planner's start joins (the query connections nearest that a valid motion
            // reaches), and every vertex within kSourceRadius in line of sight, each at its straight distance: the
            // path the loop executes is shortcut by line of sight, and a distance through the nearest vertex only
            // would overestimate it by the detour to that vertex.
            std::vector<std::pair<std::size_t, double>> sources;
            auto reaches = [&](const Position &q)
            {
                const ob::ScopedState<> to = planners::toState(setup->getStateSpace(), q);
                // From a place no longer valid for planning, the planner starts at escapePoint(); the execution
                // check stands in for that here.
                return startValid ? si->checkMotion(from.get(), to.get()) : context_->motionAllowed(robot, q);
            };
            const unsigned int connections = planner_->getQueryConnections();
            std::vector<std::size_t> tried;
            for (const std::size_t v : rm.nearestK(robot, connections + 1))
            {
                tried.push_back(v);
                const Position q = rm.vertex(v).position;
                if (sources.size() < connections && reaches(q))
                    sources.emplace_back(v, (q - robot).norm());
            }
            std::sort(tried.begin(), tried.end());
            for (const std::size_t v : rm.withinRadius(robot, kSourceRadius))
            {
                const Position q = rm.vertex(v).position;
                if (!std::binary_search(tried.begin(), tried.end(), v) && reaches(q))
                    sources.emplace_back(v, (q - robot).norm());
            }
            if (sources.empty())
            {
                // No vertex is reachable by a valid motion from here (the robot is boxed in by walls seen since, or G
                // has no vertex near): measure from the nearest vertices anyway, with straight-line offsets, so that
                // the frontiers stay candidates and the planner (escape motion, lazy checks) decides; the loop's
                // fallbacks plan on the grid when that fails.
                for (const std::size_t v : rm.nearestK(robot, 3))
                    sources.emplace_back(v, (rm.vertex(v).position - robot).norm());
            }
            vertexDistance_.clear();
            if (!sources.empty())
                vertexDistance_ = rm.distancesFrom(sources, uncheckedFactor_);

            return !vertexDistance_.empty();
        }

        GoalChoice RoadMapBackend::goalFor(const FrontierCluster &cluster, const GoalFilter &filter)
        {
            // The goal is a frontier cell itself, joined to G as the SRM planner joins a query state: through one of
            // its 2 k nearest vertices (k = query connections) that a valid motion reaches (addQueryVertex()), or
            // straight from the robot (connectDirectly()). Its distance is the least d_G(v) + |v - cell| over those
            // joins. As on the grid (GridBackend::goalFor()), the reachable cells are taken nearest first and the
            // first whose scan promises the minimum information is the goal (about 8 tried, spread over the
            // cluster): the robot drives up to the frontier it clears, not to a vertex that merely sees it.
            const RoadMap &rm = *roadMap_;
            const GridGeometry &g = context_->grid().geometry();
            const auto &setup = context_->planSetup();
            const auto si = setup->getSpaceInformation();
            const auto space = setup->getStateSpace();
            GoalChoice choice;
            if (cluster.cells.empty() || rm.vertexCount() == 0)
                return choice;

            // The vertices near the cluster: those nearest to a sample of its cells (and the ones Alg. 2 saw it from).
            const std::size_t joins = 2 * static_cast<std::size_t>(planner_->getQueryConnections());
            std::vector<std::size_t> near(cluster.vertices.begin(), cluster.vertices.end());
            const std::size_t stride = std::max<std::size_t>(1, cluster.cells.size() / 24);
            for (std::size_t k = 0; k < cluster.cells.size(); k += stride)
                for (const std::size_t v : rm.nearestK(g.cellCenter(cluster.cells[k]), joins))
                    near.push_back(v);
            std::sort(near.begin(), near.end());
            near.erase(std::unique(near.begin(), near.end()), near.end());

            // Each cell's joins (its 2 k nearest of those vertices) as (distance via the join, cell, vertex), and the
            // direct motion from the robot; then resolved cheapest first, one motion check per join tried.
            struct Join
            {
                double distance;
                std::size_t cell;
                std::size_t vertex;  // rm.vertexCount(): straight from the robot
                bool operator<(const Join &o) const
                {
                    return distance < o.distance ||
                           (distance == o.distance && (cell < o.cell || (cell == o.cell && vertex < o.vertex)));
                }
            };
            const std::size_t direct = rm.vertexCount();
            std::vector<Join> options;
            std::vector<std::pair<double, std::size_t>> byDistance;
            for (std::size_t k = 0; k < cluster.cells.size(); ++k)
            {
                const Position p = g.cellCenter(cluster.cells[k]);
                if (filter.blacklisted(p) || !context_->fitsForPlanning(p))
                    continue;
                byDistance.clear();
                for (const std::size_t v : near)
                    if (v < vertexDistance_.size() && std::isfinite(vertexDistance_[v]))
                        byDistance.emplace_back((rm.vertex(v).position - p).norm(), v);
                const std::size_t n = std::min(joins, byDistance.size());
                std::partial_sort(byDistance.begin(), byDistance.begin() + static_cast<std::ptrdiff_t>(n),
                                  byDistance.end());
                for (std::size_t j = 0; j < n; ++j)
                    options.push_back({vertexDistance_[byDistance[j].second] + byDistance[j].first, k,
                                       byDistance[j].second});
                options.push_back({(p - robot_).norm(), k, direct});
            }
            std::sort(options.begin(), options.end());
            std::vector<std::uint8_t> resolved(cluster.cells.size(), 0);
            std::vector<Join> reachable;  // per cell its cheapest valid join, nearest cell first
            const ob::ScopedState<> from = planners::toState(space, robot_);
            for (const Join &o : options)
            {
                if (resolved[o.cell])
                    continue;
                const ob::ScopedState<> to = planners::toState(space, g.cellCenter(cluster.cells[o.cell]));
                const bool valid =
                    o.vertex == direct
                        ? si->checkMotion(from.get(), to.get())
                        : si->checkMotion(planners::toState(space, rm.vertex(o.vertex).position).get(), to.get());
                if (!valid)
                    continue;
                resolved[o.cell] = 1;
                reachable.push_back(o);
            }

            const std::size_t step = std::max<std::size_t>(1, reachable.size() / 8);
            for (std::size_t j = 0; j < reachable.size(); j += step)
            {
                const Join &o = reachable[j];
                const Position p = g.cellCenter(cluster.cells[o.cell]);
                if (o.distance < kAtRobotDistance)
                {
                    choice.atRobot = true;
                    continue;
                }
                const double info = filter.information(p);
                if (info < filter.minInformation)
                    continue;
                planners::TargetCandidate c;
                c.position = p;
                c.information = info;
                c.distance = o.distance;
                if (o.vertex != direct)
                    c.vertex = o.vertex;
                choice.goal = c;
                break;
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
                const double offsets = (roadMap_->vertex(*a.vertex).position - a.position).norm() +
                                       (roadMap_->vertex(*b.vertex).position - b.position).norm();
                auto it = fromVertex_.find(*a.vertex);
                if (it == fromVertex_.end())
                    it = fromVertex_.emplace(*a.vertex, roadMap_->distancesFrom(*a.vertex, nullptr, uncheckedFactor_))
                             .first;
                const double d = it->second[*b.vertex];
                return std::isfinite(d) ? d + offsets : 1e6;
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
