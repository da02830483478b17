/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_RESULT_H
#define SRM_EVALUATION_EXPLORATION_RESULT_H

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "srm/Types.h"
#include "srm/evaluation/World.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief One sample of the time series, taken after every scan. */
        struct ExplorationSample
        {
            double missionTime{0.0};  ///< [s]
            double travelTime{0.0};   ///< [s]
            double pathLength{0.0};   ///< executed so far [m]
            double entropy{0.0};      ///< H(M_o) [bits]
            double exploredArea{0.0}; ///< known cells (free or occupied) [m^2]
            double coverage{0.0};     ///< reachable free cells of the ground truth that are known (Free or Occupied) in M_o / reachable free cells
        };

        /** \brief One pose of the executed trajectory (at each scan and each path vertex). */
        struct TrajectoryPoint
        {
            double travelTime{0.0};
            Pose2D pose;
        };

        /** \brief One decision and its timings. */
        struct DecisionRecord
        {
            double missionTime{0.0};   ///< when it was taken [s]
            Position robot{0.0, 0.0};  ///< [m]
            Position goal{0.0, 0.0};   ///< [m]
            std::size_t candidates{0}; ///< candidates offered to the strategy
            std::size_t clusters{0};   ///< frontier clusters detected
            std::string reason;        ///< the strategy's reason
            /** \brief The backend whose goal the chosen candidate was (PlannerBackend::name()): the run's planner, or
                a fallback, "grid", "grid-recovery" or "grid-unknown", when it offered no candidate at all, or "grid" when the run's
                planner had no goal for the chosen cluster (the grid at the planning clearance completes its
                candidates). */
            std::string candidatesFrom;
            /** \brief The backend that planned the path (a fallback when the first failed); empty without a path. */
            std::string plannedBy;
            bool planned{false};       ///< a path was found
            double plannedLength{0.0}; ///< [m], after optimization
            double detectionTime{0.0}; ///< frontier detection [s]
            double decisionTime{0.0};  ///< candidates and strategy, including its path optimizations [s]
            double planningTime{0.0};  ///< path planning [s]
            double optimizationTime{0.0}; ///< CEM on the chosen path [s]
            /** \brief How following the path ended: "arrived", "blocked" (the path ran into what the scans found),
                "target_explored" (its cluster was cleared on the way), "new_room" (a room appeared and the strategy
                re-decides), "time_limit", or "no_path" (nothing planned). */
            std::string outcome{"no_path"};
            double driven{0.0};         ///< metres driven until the next decision [m]
            double entropyReduced{0.0}; ///< map entropy removed by the scans until the next decision [bits]
        };

        /** \brief Final figures of a run (DESIGN.md section 5). */
        struct ExplorationMetrics
        {
            std::string strategy, planner, labeller, map;
            std::uint_fast32_t seed{0};
            bool optimize{false};
            double pathLength{0.0};     ///< executed [m]
            double travelTime{0.0};     ///< at the robot's speed and turn-rate limits [s]
            double computeTime{0.0};    ///< measured time of every decision [s]
            double missionTime{0.0};    ///< travel + compute (compute when countComputeTime) [s]
            double mappingTime{0.0};    ///< per-scan map, road-map and label updates, reported apart [s]
            double wallTime{0.0};       ///< the whole simulation [s]
            double coverage{0.0};       ///< final coverage in [0, 1]
            double finalEntropy{0.0};   ///< [bits]
            double exploredArea{0.0};   ///< [m^2]
            double reachableFreeArea{0.0}; ///< the coverage's denominator [m^2]
            std::size_t decisions{0};
            std::size_t replans{0};     ///< path abandoned because it was blocked, its target explored or a room appeared
            std::size_t replansBlocked{0}, replansExplored{0}, replansNewRoom{0};  ///< the three reasons
            std::size_t blacklisted{0};
            std::size_t planningFailures{0};
            std::size_t collisions{0};  ///< executed motions overlapping ground-truth obstacles (should be 0)
            std::size_t edgesInvalidated{0};  ///< road-map edges found blocked before decisions (srm planner)
            std::size_t clustersBlocked{0};   ///< frontier clusters given up: the robot reached its goal and scanned,
                                              ///< yet the goal still promised half its information (not observable)
            /** \brief Frontier clusters of the last detection when the run ended, and how many of them the robot
                could reach (a grid search from the robot over the cells where it fits with the execution clearance,
                Unknown cells counted as free): a run that ends "explored" with reachable clusters left ended too early. */
            std::size_t clustersLeft{0}, reachableClustersLeft{0};
            /** \brief The clusters left, by why they were left: "unreachable" (no path even through Unknown cells),
                "unobservable" (the robot went there and scanned, and they stayed: given up), "low_information" (a
                scan at any of their cells would bring less than the minimum gain), "blacklisted" (every planner and
                fallback failed to reach their goal), "no_goal" (none of the above, yet no backend offered a goal). A
                run ends "explored" only when every cluster left is unreachable, unobservable or low in information;
                "stuck" when others are left. */
            std::map<std::string, std::size_t> clustersLeftByReason;
            /** \brief Decisions whose candidates came from a fallback backend, and paths a fallback planned after the
                run's planner failed. */
            std::size_t fallbackDecisions{0}, fallbackPlans{0};
            std::size_t scans{0};
            std::size_t roadMapVertices{0};
            bool finished{false};       ///< no reachable frontier cluster of the minimum size remains
            /** \brief "explored" (no candidate left from any backend, and no reachable cluster left that was not
                given up as unobservable or low in information), "stuck" (no candidate left, yet reachable clusters;
                or no progress over ExplorationOptions::stuckDecisions decisions), "time_limit" or "decision_limit". */
            std::string stopReason;
        };

        /** \brief Everything a run records. */
        struct ExplorationResult
        {
            ExplorationMetrics metrics;
            std::vector<ExplorationSample> timeSeries;
            std::vector<TrajectoryPoint> trajectory;
            std::vector<DecisionRecord> decisions;
        };

        /** \brief Write metrics as JSON (keys: path_length_m, mission_time_s, travel_time_s, compute_time_s,
            mapping_time_s, wall_time_s, coverage, final_entropy_bits, explored_area_m2, reachable_free_area_m2,
            decisions, replans, blacklisted, planning_failures, collisions, clusters_left, reachable_clusters_left,
            clusters_left_by_reason, fallback_decisions, fallback_plans,
            scans, road_map_vertices, finished,
            stop_reason, strategy, planner, labeller, optimize, map, seed, reference_path_length_m (when \a referenceLength
            is given), and per-decision timing summaries). Atomic (temporary file, then rename).
            \throw FileError naming the file. */
        void writeMetricsJson(const std::string &path, const ExplorationResult &result,
                              std::optional<double> referenceLength = {});
        /** \brief CSV: mission_time_s,travel_time_s,path_length_m,entropy_bits,explored_area_m2,coverage. Atomic. */
        void writeTimeSeriesCsv(const std::string &path, const ExplorationResult &result);
        /** \brief CSV: travel_time_s,x_m,y_m,yaw_rad. Atomic. */
        void writeTrajectoryCsv(const std::string &path, const ExplorationResult &result);
        /** \brief CSV of the decisions with their timings. Atomic. */
        void writeDecisionsCsv(const std::string &path, const ExplorationResult &result);

        /** \brief Number of trajectory motions that overlap ground-truth obstacles, checked independently every
            \a step metres with World::discFits(). */
        std::size_t countTrajectoryCollisions(const World &world, const std::vector<TrajectoryPoint> &trajectory,
                                              double radius, double step = 0.01);
    }  // namespace evaluation
}  // namespace srm

#endif
