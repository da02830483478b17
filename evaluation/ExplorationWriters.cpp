/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The files of a run (ExplorationResult.h): metrics.json through nlohmann-json, and the CSV tables.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "srm/Image.h"
#include "srm/evaluation/ExplorationResult.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            /** A JSON number, or null when not finite (JSON has no NaN or infinity). */
            nlohmann::ordered_json jsonNumber(double v)
            {
                return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
            }

            /** Median, 90th percentile, maximum and total of \a v (all 0 when empty). */
            nlohmann::ordered_json summary(std::vector<double> v)
            {
                double median = 0.0, p90 = 0.0, max = 0.0, total = 0.0;
                if (!v.empty())
                {
                    std::sort(v.begin(), v.end());
                    median = v[v.size() / 2];
                    p90 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(v.size())))];
                    max = v.back();
                    for (const double x : v)
                        total += x;
                }
                nlohmann::ordered_json o;
                o["median"] = jsonNumber(median);
                o["p90"] = jsonNumber(p90);
                o["max"] = jsonNumber(max);
                o["total"] = jsonNumber(total);
                return o;
            }

            /** A CSV number: 10 significant digits; "null" when not finite (as in the JSON). */
            std::string csvNumber(double v)
            {
                if (!std::isfinite(v))
                    return "null";
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, "%.10g", v);
                return buffer;
            }
        }  // namespace

        void writeMetricsJson(const std::string &path, const ExplorationResult &result, std::optional<double> referenceLength)
        {
            const ExplorationMetrics &m = result.metrics;
            nlohmann::ordered_json o;
            o["strategy"] = m.strategy;
            o["planner"] = m.planner;
            o["labeller"] = m.labeller;
            o["optimize"] = m.optimize;
            o["map"] = m.map;
            o["seed"] = m.seed;
            o["path_length_m"] = jsonNumber(m.pathLength);
            o["mission_time_s"] = jsonNumber(m.missionTime);
            o["travel_time_s"] = jsonNumber(m.travelTime);
            o["compute_time_s"] = jsonNumber(m.computeTime);
            o["mapping_time_s"] = jsonNumber(m.mappingTime);
            o["wall_time_s"] = jsonNumber(m.wallTime);
            o["coverage"] = jsonNumber(m.coverage);
            o["final_entropy_bits"] = jsonNumber(m.finalEntropy);
            o["explored_area_m2"] = jsonNumber(m.exploredArea);
            o["reachable_free_area_m2"] = jsonNumber(m.reachableFreeArea);
            o["decisions"] = m.decisions;
            o["replans"] = m.replans;
            o["replans_blocked"] = m.replansBlocked;
            o["replans_target_explored"] = m.replansExplored;
            o["replans_new_room"] = m.replansNewRoom;
            o["blacklisted"] = m.blacklisted;
            o["planning_failures"] = m.planningFailures;
            o["collisions"] = m.collisions;
            o["edges_invalidated"] = m.edgesInvalidated;
            o["clusters_blocked"] = m.clustersBlocked;
            o["clusters_left"] = m.clustersLeft;
            o["reachable_clusters_left"] = m.reachableClustersLeft;
            o["clusters_left_by_reason"] = nlohmann::ordered_json::object();
            for (const auto &[reason, n] : m.clustersLeftByReason)
                o["clusters_left_by_reason"][reason] = n;
            o["fallback_decisions"] = m.fallbackDecisions;
            o["fallback_plans"] = m.fallbackPlans;
            o["scans"] = m.scans;
            o["road_map_vertices"] = m.roadMapVertices;
            if (referenceLength)
            {
                o["reference_path_length_m"] = jsonNumber(*referenceLength);
                o["path_length_over_reference"] =
                    jsonNumber(*referenceLength > 0.0 ? m.pathLength / *referenceLength : std::nan(""));
            }
            std::vector<double> detection, planning, optimization, decision;
            for (const auto &d : result.decisions)
            {
                detection.push_back(d.detectionTime);
                planning.push_back(d.planningTime);
                optimization.push_back(d.optimizationTime);
                decision.push_back(d.decisionTime);
            }
            o["frontier_detection_time_s"] = summary(detection);
            o["decision_time_s"] = summary(decision);
            o["planning_time_s"] = summary(planning);
            o["optimization_time_s"] = summary(optimization);
            o["finished"] = m.finished;
            o["stop_reason"] = m.stopReason;
            // Strings that are not valid UTF-8 (a map name from a file) are written with replacement characters
            // rather than failing the run.
            writeFileAtomically(path, o.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
        }

        void writeTimeSeriesCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "mission_time_s,travel_time_s,path_length_m,entropy_bits,explored_area_m2,coverage\n";
            for (const auto &s : result.timeSeries)
                o << csvNumber(s.missionTime) << ',' << csvNumber(s.travelTime) << ',' << csvNumber(s.pathLength) << ','
                  << csvNumber(s.entropy) << ',' << csvNumber(s.exploredArea) << ',' << csvNumber(s.coverage) << '\n';
            writeFileAtomically(path, o.str());
        }

        void writeTrajectoryCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "travel_time_s,x_m,y_m,yaw_rad\n";
            for (const auto &t : result.trajectory)
                o << csvNumber(t.travelTime) << ',' << csvNumber(t.pose.x) << ',' << csvNumber(t.pose.y) << ','
                  << csvNumber(t.pose.yaw) << '\n';
            writeFileAtomically(path, o.str());
        }

        void writeDecisionsCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "mission_time_s,robot_x_m,robot_y_m,goal_x_m,goal_y_m,clusters,candidates,planned,planned_length_m,"
                 "detection_time_s,decision_time_s,planning_time_s,optimization_time_s,candidates_from,planned_by,outcome,driven_m,entropy_reduced_bits,reason\n";
            for (const auto &d : result.decisions)
            {
                std::string reason = d.reason;
                std::replace(reason.begin(), reason.end(), ',', ';');
                o << csvNumber(d.missionTime) << ',' << csvNumber(d.robot.x()) << ',' << csvNumber(d.robot.y()) << ','
                  << csvNumber(d.goal.x()) << ',' << csvNumber(d.goal.y()) << ',' << d.clusters << ',' << d.candidates
                  << ',' << (d.planned ? 1 : 0) << ',' << csvNumber(d.plannedLength) << ','
                  << csvNumber(d.detectionTime) << ',' << csvNumber(d.decisionTime) << ','
                  << csvNumber(d.planningTime) << ',' << csvNumber(d.optimizationTime) << ',' << d.candidatesFrom << ','
                  << d.plannedBy << ',' << d.outcome << ',' << csvNumber(d.driven) << ','
                  << csvNumber(d.entropyReduced) << ',' << reason << '\n';
            }
            writeFileAtomically(path, o.str());
        }
    }  // namespace evaluation
}  // namespace srm
