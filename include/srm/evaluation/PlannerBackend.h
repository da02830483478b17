/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_PLANNER_BACKEND_H
#define SRM_EVALUATION_PLANNER_BACKEND_H

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/GridSearch.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"
#include "srm/evaluation/PlanningContext.h"
#include "srm/planners/ExplorationStrategy.h"

namespace srm
{
    namespace planners
    {
        class SRM;
    }

    namespace evaluation
    {
        /** \brief A goal this near to the robot [m] is where it stands, and it has scanned there already: no goal. */
        constexpr double kAtRobotDistance = 0.1;

        /** \brief What a backend needs to judge a goal: blacklisted places, the expected information of a scan at a
            place [bits], and the least information a goal must promise [bits]. */
        struct GoalFilter
        {
            std::function<bool(const Position &)> blacklisted;
            std::function<double(const Position &)> information;
            double minInformation{0.0};
        };

        /** \brief The goal a backend chose for a frontier cluster. Without a goal, \a atRobot says that the only
            place that would do is where the robot stands and has scanned: the cluster cannot be cleared from here. */
        struct GoalChoice
        {
            std::optional<planners::TargetCandidate> goal;
            bool atRobot{false};
        };

        /** \brief Planning options shared by every backend. */
        struct BackendOptions
        {
            double planningTime{1.0};        ///< wall-clock cap of one query [s]
            unsigned int iterations{2000};   ///< termination checks of a sampling planner's query (reproducibility)
            unsigned int queryConnections{5};///< road map: vertices a query state joins (SRM::setQueryConnections())
            double reconnectRadius{2.0};     ///< road map: local repair after a lazy deletion (SRM::setReconnectRadius())
        };

        /** \brief How the exploration loop plans: one small interface (the shape of nav2_core::GlobalPlanner), one
            implementation per kind of planner, chosen by name once in createPlannerBackend(). The loop never asks
            which backend it holds.

            Per decision the loop calls prepare(), then computeDistances() (and, when that offers nothing and
            hasRelaxedDistances(), computeDistances(relaxed = true)), goalFor() for each frontier cluster,
            distanceBetween() for the strategy's tours, and plan() for the chosen candidate(s). */
        class PlannerBackend
        {
        public:
            virtual ~PlannerBackend() = default;

            /** \brief The name createPlannerBackend() knows it by. */
            virtual std::string name() const = 0;
            /** \brief Adapt to the map as it is now (once per decision, before the candidates). \return the road-map
                edges found blocked on the way. */
            virtual std::size_t prepare()
            {
                return 0;
            }
            /** \brief Distances from \a robot for this decision; \a relaxed: the second try, when the first offered no
                candidate. \return false when nothing is reachable (no candidate at all). */
            virtual bool computeDistances(const Position &robot, bool relaxed) = 0;
            /** \brief Whether computeDistances(robot, true) measures differently from the first try. */
            virtual bool hasRelaxedDistances() const
            {
                return false;
            }
            /** \brief The goal for \a cluster (position, distance, information, vertex), after computeDistances(). */
            virtual GoalChoice goalFor(const FrontierCluster &cluster, const GoalFilter &filter) = 0;
            /** \brief Travel distance between two candidates for the strategy's tours; empty: straight lines. Valid
                until the next computeDistances(). */
            virtual std::function<double(const planners::TargetCandidate &, const planners::TargetCandidate &)>
            distanceBetween()
            {
                return {};
            }
            /** \brief A path [m] from \a robot to \a target's goal, or nothing. */
            virtual std::optional<std::vector<Position>> plan(const Position &robot,
                                                              const planners::TargetCandidate &target) = 0;
            /** \brief Whether a failed plan() means the goal is unreachable (an exact planner), so that it is
                blacklisted at once rather than after ExplorationOptions::maxAttempts failures. */
            virtual bool failureIsFinal() const = 0;
        };

        /** \brief Goals on the grid: the loop's distances are a Dijkstra (GridSearch) from the robot's cell (from its
            escape point, PlanningContext::escapePoint(), when walls seen since make its place too tight) over the
            Free cells with the planning clearance; a cluster's goal is its reachable cell nearest to the robot whose
            scan promises the minimum information (of about 8 tried, nearest first). Plans are the grid's shortest
            path, shortcut by line of sight (the navfn-like planner of explore_lite's stack); exact, so a failure is
            final.

            With Clearance::Execution (the loop's recovery, when no goal is found with the planning clearance) the
            search and the shortcut use the execution clearance: the robot still fits, without the margin kept
            against range noise; it is named "grid-recovery".

            With Clearance::ThroughUnknown (the loop's last resort) the search also enters Unknown cells, at the
            execution clearance, as the validity checker and the motion validator do (they count only Occupied cells
            as obstacles): it offers the clusters that are reachable only through space not yet observed (a wall's
            stretch never hit by the laser, a streak of free cells behind it). The robot drives there, scanning on
            the way, and the path follower stops it as soon as a scan shows the way blocked; it is named
            "grid-unknown". */
        class GridBackend : public PlannerBackend
        {
        public:
            /** \brief The clearance the search and the plans keep. */
            enum class Clearance
            {
                Planning,
                Execution,
                ThroughUnknown
            };
            explicit GridBackend(PlanningContext &context, Clearance clearance = Clearance::Planning);
            std::string name() const override;
            bool computeDistances(const Position &robot, bool relaxed) override;
            GoalChoice goalFor(const FrontierCluster &cluster, const GoalFilter &filter) override;
            std::optional<std::vector<Position>> plan(const Position &robot,
                                                      const planners::TargetCandidate &target) override;
            bool failureIsFinal() const override;

            /** \brief Grid distance [m] from the robot to \a cell (infinity when not reached or not searched). */
            double distance(std::size_t cell) const;

        protected:
            PlanningContext *context_;

        private:
            Clearance clearance_;
            std::optional<GridSearch> search_;
            bool searched_{false};
            Position robot_{0.0, 0.0};
            Position from_{0.0, 0.0};  // where the search starts: the robot, or its escape point
            double offset_{0.0};       // [m] from the robot to from_
        };

        /** \brief Goals as GridBackend; plans by an OMPL sampling planner in the planning setup, chosen by name
            (samplingPlannerNames()). Planners that sample run a fixed number of termination checks and are seeded
            from the context's counter; a failure is not final (a sampling planner may miss an existing path). */
        class SamplingBackend : public GridBackend
        {
        public:
            /** \throw InvalidArgument for a name not in samplingPlannerNames(). */
            SamplingBackend(PlanningContext &context, const std::string &planner, const BackendOptions &options);
            std::string name() const override;
            std::optional<std::vector<Position>> plan(const Position &robot,
                                                      const planners::TargetCandidate &target) override;
            bool failureIsFinal() const override;

        private:
            std::string planner_;
            BackendOptions options_;
        };

        /** \brief Planning on the road map G with the SRM planner (A*, lazy edge validation, local repair), whose
            findings (edges found blocked or free, repairs) are written into G: the planner borrows G
            (planners::SRM::useRoadMap()) and follows its changes, nothing is copied per query. prepare() settles the
            edges the map now decides (settleKnownEdges()); distances are Dijkstra on G from the vertices a valid motion from the robot
            reaches, over Valid edges first and, when that offers nothing, Unchecked edges at twice their length;
            a cluster's goal is its frontier cell nearest to the robot (joined to G as the planner joins a query state:
            through one of its 2 k nearest vertices a valid motion reaches, or straight from the robot) whose scan
            promises the minimum information, as on the grid. G must outlive the backend. */
        class RoadMapBackend : public PlannerBackend
        {
        public:
            RoadMapBackend(PlanningContext &context, RoadMap &roadMap, const BackendOptions &options);
            ~RoadMapBackend() override;
            std::string name() const override;
            std::size_t prepare() override;
            bool computeDistances(const Position &robot, bool relaxed) override;
            bool hasRelaxedDistances() const override;
            GoalChoice goalFor(const FrontierCluster &cluster, const GoalFilter &filter) override;
            std::function<double(const planners::TargetCandidate &, const planners::TargetCandidate &)>
            distanceBetween() override;
            std::optional<std::vector<Position>> plan(const Position &robot,
                                                      const planners::TargetCandidate &target) override;
            bool failureIsFinal() const override;

            /** \brief Distance [m] on G from the robot to each vertex (after computeDistances()). */
            const std::vector<double> &vertexDistances() const
            {
                return vertexDistance_;
            }

        private:
            PlanningContext *context_;
            RoadMap *roadMap_;
            BackendOptions options_;
            std::shared_ptr<planners::SRM> planner_;
            Position robot_{0.0, 0.0};
            double uncheckedFactor_;
            std::vector<double> vertexDistance_;
            std::map<std::size_t, std::vector<double>> fromVertex_;   // distances on G from a candidate's vertex
        };

        /** \brief Names of the OMPL planners SamplingBackend knows ("rrtstar", "rrtconnect", "prmstar", ...). */
        std::vector<std::string> samplingPlannerNames();
        /** \brief Every backend name: "srm", "grid" and samplingPlannerNames(). */
        std::vector<std::string> plannerBackendNames();
        /** \brief The backend called \a name ("srm": RoadMapBackend on \a roadMap; "grid": GridBackend; otherwise a
            SamplingBackend). \throw InvalidArgument for an unknown name, listing the known ones. */
        std::unique_ptr<PlannerBackend> createPlannerBackend(const std::string &name, PlanningContext &context,
                                                             RoadMap &roadMap, const BackendOptions &options);
    }  // namespace evaluation
}  // namespace srm

#endif
