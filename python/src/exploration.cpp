/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the exploration loop (evaluation/Exploration.h): options, results, the run itself.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <ompl/util/Console.h>

#include "common.h"
#include "field_names.h"
#include "srm/Exceptions.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/ExplorationStart.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/Render.h"
#include "srm/planners/ExplorationStrategy.h"

namespace srm::python
{
    using namespace pybind11::literals;
    using namespace srm::evaluation;

    namespace
    {
        /** Python name of a C++ field name: camelCase -> snake_case (lambda -> lambda_). */
        std::string snakeCase(const std::string &name)
        {
            if (name == "lambda")
                return "lambda_";
            std::string out;
            for (char c : name)
            {
                if (c >= 'A' && c <= 'Z')
                {
                    out += '_';
                    out += static_cast<char>(c - 'A' + 'a');
                }
                else
                    out += c;
            }
            return out;
        }
    }  // namespace

    std::string pythonField(const std::string &message, bool nested)
    {
        struct Prefix
        {
            const char *cpp;
            const char *python;  // attribute of ExplorationOptions
        };
        static const Prefix prefixes[] = {{"ExplorationOptions.", ""},   {"RobotModel.", "robot."},
                                          {"RoadMapParams.", "road_map."}, {"FrontierOptions: ", "frontier."},
                                          {"LaserConfig: ", "laser."},     {"ReferenceTourOptions: ", ""},
                                          {"GeometricLabellerOptions: ", ""}, {"PathQueryOptions.", ""}};
        for (const Prefix &p : prefixes)
        {
            const std::string prefix = p.cpp;
            const std::size_t at = message.find(prefix);
            if (at == std::string::npos)
                continue;
            std::size_t end = at + prefix.size();
            while (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) != 0))
                ++end;
            const std::string field = message.substr(at + prefix.size(), end - at - prefix.size());
            if (field.empty())
                return "";
            return (nested ? std::string(p.python) : std::string()) + snakeCase(field);
        }
        return "";
    }

    void rethrowWithPythonField(const InvalidArgument &e, bool nested)
    {
        const std::string message = e.what();
        const std::string field = pythonField(message, nested);
        if (field.empty() || message.find("(Python: ") != std::string::npos)
            throw e;
        throw InvalidArgument(message + " (Python: " + field + ")");
    }

    namespace
    {


        py::array_t<double> trajectoryArray(const std::vector<TrajectoryPoint> &trajectory)
        {
            py::array_t<double> out({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{4}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < trajectory.size(); ++i)
            {
                const auto k = static_cast<py::ssize_t>(i);
                a(k, 0) = trajectory[i].travelTime;
                a(k, 1) = trajectory[i].pose.x;
                a(k, 2) = trajectory[i].pose.y;
                a(k, 3) = trajectory[i].pose.yaw;
            }
            return out;
        }

        std::vector<TrajectoryPoint> trajectoryFromArray(
            const py::array_t<double, py::array::c_style | py::array::forcecast> &a)
        {
            if (a.ndim() != 2 || a.shape(1) != 4)
                throw InvalidArgument("trajectory: expected an array of shape (n, 4): travel_time, x, y, yaw");
            auto v = a.unchecked<2>();
            std::vector<TrajectoryPoint> out(static_cast<std::size_t>(a.shape(0)));
            for (py::ssize_t k = 0; k < a.shape(0); ++k)
            {
                TrajectoryPoint &p = out[static_cast<std::size_t>(k)];
                p.travelTime = v(k, 0);
                p.pose = Pose2D{v(k, 1), v(k, 2), v(k, 3)};
            }
            return out;
        }

        /** The time series as a numpy structured array (one float64 field per ExplorationSample member). */
        py::array timeSeriesArray(const std::vector<ExplorationSample> &samples)
        {
            static const char *const names[] = {"mission_time", "travel_time", "path_length",
                                                "entropy",      "explored_area", "coverage"};
            py::list fields;
            for (const char *name : names)
                fields.append(py::make_tuple(name, "<f8"));
            const py::dtype dtype = py::dtype::from_args(fields);
            py::array out(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(samples.size())});
            auto *data = static_cast<double *>(out.mutable_data());
            for (std::size_t i = 0; i < samples.size(); ++i)
            {
                const ExplorationSample &s = samples[i];
                double *row = data + 6 * i;
                row[0] = s.missionTime;
                row[1] = s.travelTime;
                row[2] = s.pathLength;
                row[3] = s.entropy;
                row[4] = s.exploredArea;
                row[5] = s.coverage;
            }
            return out;
        }


        /** A Pose2D from None, a Pose2D or a sequence (x, y[, yaw]). */
        std::optional<Pose2D> poseFromObject(const py::handle &obj, const char *what)
        {
            if (obj.is_none())
                return std::nullopt;
            if (py::isinstance<Pose2D>(obj))
                return obj.cast<Pose2D>();
            if (py::isinstance<py::sequence>(obj) && !py::isinstance<py::str>(obj))
            {
                const auto seq = obj.cast<py::sequence>();
                if (seq.size() == 2 || seq.size() == 3)
                    return Pose2D{seq[0].cast<double>(), seq[1].cast<double>(),
                                  seq.size() == 3 ? seq[2].cast<double>() : 0.0};
            }
            throw InvalidArgument(std::string(what) + ": expected None, a Pose2D or (x, y[, yaw])");
        }

        FrontierMethod frontierMethodFromObject(const py::handle &obj)
        {
            if (py::isinstance<FrontierMethod>(obj))
                return obj.cast<FrontierMethod>();
            if (py::isinstance<py::str>(obj))
            {
                const auto name = obj.cast<std::string>();
                for (FrontierMethod m : {FrontierMethod::Srm, FrontierMethod::SrmUnpruned, FrontierMethod::Wavefront,
                                         FrontierMethod::Naive})
                    if (name == toString(m))
                        return m;
                if (name == "wavefront")
                    return FrontierMethod::Wavefront;
                throw InvalidArgument("frontier_method: unknown method '" + name +
                                      "' (known: srm, srm-unpruned, wfd, naive)");
            }
            throw InvalidArgument("frontier_method: expected a FrontierMethod or its name");
        }

        void initRobotAndOptions(py::module_ &m)
        {
            const RobotModel r0;
            py::class_<RobotModel>(m, "RobotModel", "The simulated disc robot: turns in place, drives straight.")
                .def(py::init([](double radius, double maxSpeed, double maxTurnRate, double scanRate) {
                         RobotModel r;
                         r.radius = radius;
                         r.maxSpeed = maxSpeed;
                         r.maxTurnRate = maxTurnRate;
                         r.scanRate = scanRate;
                         return r;
                     }),
                     "radius"_a = r0.radius, "max_speed"_a = r0.maxSpeed, "max_turn_rate"_a = r0.maxTurnRate,
                     "scan_rate"_a = r0.scanRate)
                .def_readwrite("radius", &RobotModel::radius, "Disc radius [m], > 0.")
                .def_readwrite("max_speed", &RobotModel::maxSpeed, "Linear speed [m/s], > 0.")
                .def_readwrite("max_turn_rate", &RobotModel::maxTurnRate, "Turn rate [rad/s], > 0.")
                .def_readwrite("scan_rate", &RobotModel::scanRate, "Scans per second of travel [Hz], > 0.")
                .def(
                    "validate", [](const RobotModel &r) { withPythonFieldNames(false, [&] { r.validate(); }); },
                    "Raise InvalidArgument (a ValueError) naming the first invalid field.")
                .def("__repr__", [](const RobotModel &r) {
                    return "RobotModel(radius=" + std::to_string(r.radius) + ", max_speed=" +
                           std::to_string(r.maxSpeed) + ", max_turn_rate=" + std::to_string(r.maxTurnRate) +
                           ", scan_rate=" + std::to_string(r.scanRate) + ")";
                });

            const ExplorationOptions d;
            py::class_<ExplorationOptions>(
                m, "ExplorationOptions",
                "Settings of an exploration run (C++ ExplorationOptions; field names in snake_case, `lambda` is "
                "`lambda_`). Nested settings (robot, laser, sensor_model, frontier, road_map) are objects whose "
                "fields can be set in place: `options.robot.radius = 0.25`. Not validated until validate() or "
                "Exploration(): errors name the field.")
                .def(py::init([](const std::string &strategy, const std::string &planner, std::optional<bool> optimize,
                                 std::uint64_t seed, const RobotModel &robot, const LaserConfig &laser,
                                 const SensorModel &sensorModel, const py::object &frontierMethod,
                                 const FrontierOptions &frontier, const RoadMapParams &roadMap, double planningMargin,
                                 double growthMargin, const std::string &labeller, double misclassificationRate,
                                 double planningTime, unsigned int plannerIterations, unsigned int cemIterations,
                                 unsigned int cemSamples, double optimizationTime, double lambda,
                                 double decisionLambda, double blacklistRadius, unsigned int maxAttempts, unsigned int stuckDecisions,
                                 double missionTimeLimit, unsigned int maxDecisions, bool countComputeTime,
                                 const py::object &start) {
                         ExplorationOptions o;
                         o.strategy = strategy;
                         o.planner = planner;
                         o.optimize = optimize;
                         o.seed = static_cast<std::uint_fast32_t>(seed);
                         o.robot = robot;
                         o.laser = laser;
                         o.sensorModel = sensorModel;
                         o.frontierMethod = frontierMethodFromObject(frontierMethod);
                         o.frontier = frontier;
                         o.roadMap = roadMap;
                         o.planningMargin = planningMargin;
                         o.growthMargin = growthMargin;
                         o.labeller = labeller;
                         o.misclassificationRate = misclassificationRate;
                         o.planningTime = planningTime;
                         o.plannerIterations = plannerIterations;
                         o.cemIterations = cemIterations;
                         o.cemSamples = cemSamples;
                         o.optimizationTime = optimizationTime;
                         o.lambda = lambda;
                         o.decisionLambda = decisionLambda;
                         o.blacklistRadius = blacklistRadius;
                         o.maxAttempts = maxAttempts;
                         o.stuckDecisions = stuckDecisions;
                         o.missionTimeLimit = missionTimeLimit;
                         o.maxDecisions = maxDecisions;
                         o.countComputeTime = countComputeTime;
                         o.start = poseFromObject(start, "start");
                         return o;
                     }),
                     py::kw_only(), "strategy"_a = d.strategy, "planner"_a = d.planner, "optimize"_a = py::none(),
                     "seed"_a = static_cast<std::uint64_t>(d.seed), "robot"_a = d.robot, "laser"_a = d.laser,
                     "sensor_model"_a = d.sensorModel, "frontier_method"_a = d.frontierMethod,
                     "frontier"_a = d.frontier, "road_map"_a = d.roadMap, "planning_margin"_a = d.planningMargin,
                     "growth_margin"_a = d.growthMargin, "labeller"_a = d.labeller,
                     "misclassification_rate"_a = d.misclassificationRate, "planning_time"_a = d.planningTime,
                     "planner_iterations"_a = d.plannerIterations, "cem_iterations"_a = d.cemIterations,
                     "cem_samples"_a = d.cemSamples, "optimization_time"_a = d.optimizationTime,
                     "lambda_"_a = d.lambda, "decision_lambda"_a = d.decisionLambda, "blacklist_radius"_a = d.blacklistRadius,
                     "max_attempts"_a = d.maxAttempts, "stuck_decisions"_a = d.stuckDecisions,
                     "mission_time_limit"_a = d.missionTimeLimit, "max_decisions"_a = d.maxDecisions,
                     "count_compute_time"_a = d.countComputeTime, "start"_a = py::none())
                .def_readwrite("strategy", &ExplorationOptions::strategy,
                               "'srm', 'nearest', 'maxent' or 'combined' (strategy_names()).")
                .def_readwrite("planner", &ExplorationOptions::planner,
                               "'srm', 'grid' or an OMPL planner ('rrtstar', 'rrtconnect', 'rrt', 'prmstar'); '' = the strategy's default.")
                .def_readwrite("optimize", &ExplorationOptions::optimize,
                               "Refine paths with CEM; None = the strategy's default (on for srm).")
                .def_property(
                    "seed", [](const ExplorationOptions &o) { return static_cast<std::uint64_t>(o.seed); },
                    [](ExplorationOptions &o, std::uint64_t seed) { o.seed = static_cast<std::uint_fast32_t>(seed); },
                    "Seed of everything random.")
                .def_readwrite("robot", &ExplorationOptions::robot)
                .def_readwrite("laser", &ExplorationOptions::laser)
                .def_readwrite("sensor_model", &ExplorationOptions::sensorModel)
                .def_property(
                    "frontier_method", [](const ExplorationOptions &o) { return o.frontierMethod; },
                    [](ExplorationOptions &o, const py::object &v) { o.frontierMethod = frontierMethodFromObject(v); },
                    "FrontierMethod or its name ('srm', 'srm-unpruned', 'wfd', 'naive').")
                .def_readwrite("frontier", &ExplorationOptions::frontier)
                .def_readwrite("road_map", &ExplorationOptions::roadMap)
                .def_readwrite("planning_margin", &ExplorationOptions::planningMargin, "[m], >= 0.")
                .def_readwrite("growth_margin", &ExplorationOptions::growthMargin, "[m], >= 0.")
                .def_readwrite("labeller", &ExplorationOptions::labeller,
                               "'ground-truth', 'geometric' or '' (ground truth when the world has labels).")
                .def_readwrite("misclassification_rate", &ExplorationOptions::misclassificationRate, "In [0, 1].")
                .def_readwrite("planning_time", &ExplorationOptions::planningTime, "Cap of one query [s], > 0.")
                .def_readwrite("planner_iterations", &ExplorationOptions::plannerIterations, ">= 1.")
                .def_readwrite("cem_iterations", &ExplorationOptions::cemIterations, ">= 1.")
                .def_readwrite("cem_samples", &ExplorationOptions::cemSamples, ">= 2.")
                .def_readwrite("optimization_time", &ExplorationOptions::optimizationTime, "Cap [s], > 0.")
                .def_readwrite("lambda_", &ExplorationOptions::lambda, "lambda of the path reward CEM maximises [1/m], >= 0.")
                .def_readwrite("decision_lambda", &ExplorationOptions::decisionLambda,
                               "lambda of the srm strategy's Case 2 decision [1/m], >= 0.")
                .def_readwrite("blacklist_radius", &ExplorationOptions::blacklistRadius, "[m], >= 0.")
                .def_readwrite("max_attempts", &ExplorationOptions::maxAttempts, ">= 1.")
                .def_readwrite("stuck_decisions", &ExplorationOptions::stuckDecisions, ">= 1.")
                .def_readwrite("mission_time_limit", &ExplorationOptions::missionTimeLimit, "[s], > 0.")
                .def_readwrite("max_decisions", &ExplorationOptions::maxDecisions, ">= 1.")
                .def_readwrite("count_compute_time", &ExplorationOptions::countComputeTime,
                               "Add the measured decision time to the mission time.")
                .def_property(
                    "start", [](const ExplorationOptions &o) { return o.start; },
                    [](ExplorationOptions &o, const py::object &v) { o.start = poseFromObject(v, "start"); },
                    "Start pose (Pose2D or (x, y[, yaw])); None = the world's start, else default_start().")
                .def(
                    "validate",
                    [](const ExplorationOptions &o) { withPythonFieldNames(true, [&] { o.validate(); }); },
                    "Raise InvalidArgument (a ValueError) naming the first invalid field (C++ and Python name).")
                .def("copy", [](const ExplorationOptions &o) { return o; })
                .def("__copy__", [](const ExplorationOptions &o) { return o; })
                .def("__deepcopy__", [](const ExplorationOptions &o, const py::dict &) { return o; }, "memo"_a);
        }

        void initResults(py::module_ &m)
        {
            py::class_<ExplorationMetrics>(m, "ExplorationMetrics", "Final figures of a run (final once done).")
                .def_readonly("strategy", &ExplorationMetrics::strategy)
                .def_readonly("planner", &ExplorationMetrics::planner)
                .def_readonly("labeller", &ExplorationMetrics::labeller)
                .def_readonly("map", &ExplorationMetrics::map)
                .def_property_readonly("seed",
                                       [](const ExplorationMetrics &x) { return static_cast<std::uint64_t>(x.seed); })
                .def_readonly("optimize", &ExplorationMetrics::optimize)
                .def_readonly("path_length", &ExplorationMetrics::pathLength, "Executed [m].")
                .def_readonly("travel_time", &ExplorationMetrics::travelTime, "[s]")
                .def_readonly("compute_time", &ExplorationMetrics::computeTime, "Measured decision time [s].")
                .def_readonly("mission_time", &ExplorationMetrics::missionTime, "Travel + compute [s].")
                .def_readonly("mapping_time", &ExplorationMetrics::mappingTime, "[s]")
                .def_readonly("wall_time", &ExplorationMetrics::wallTime, "[s]")
                .def_readonly("coverage", &ExplorationMetrics::coverage, "In [0, 1].")
                .def_readonly("final_entropy", &ExplorationMetrics::finalEntropy, "[bits]")
                .def_readonly("explored_area", &ExplorationMetrics::exploredArea, "[m^2]")
                .def_readonly("reachable_free_area", &ExplorationMetrics::reachableFreeArea, "[m^2]")
                .def_readonly("decisions", &ExplorationMetrics::decisions)
                .def_readonly("replans", &ExplorationMetrics::replans)
                .def_readonly("replans_blocked", &ExplorationMetrics::replansBlocked)
                .def_readonly("replans_explored", &ExplorationMetrics::replansExplored)
                .def_readonly("replans_new_room", &ExplorationMetrics::replansNewRoom)
                .def_readonly("blacklisted", &ExplorationMetrics::blacklisted)
                .def_readonly("planning_failures", &ExplorationMetrics::planningFailures)
                .def_readonly("collisions", &ExplorationMetrics::collisions)
                .def_readonly("edges_invalidated", &ExplorationMetrics::edgesInvalidated)
                .def_readonly("clusters_blocked", &ExplorationMetrics::clustersBlocked)
                .def_readonly("clusters_left", &ExplorationMetrics::clustersLeft,
                              "Frontier clusters of the last detection when the run ended.")
                .def_readonly("reachable_clusters_left", &ExplorationMetrics::reachableClustersLeft,
                              "Of clusters_left, those the robot could reach (unknown counted as free).")
                .def_readonly("clusters_left_by_reason", &ExplorationMetrics::clustersLeftByReason,
                              "The clusters left by why: 'unreachable', 'unobservable', 'low_information', "
                              "'blacklisted', 'no_goal'.")
                .def_readonly("fallback_decisions", &ExplorationMetrics::fallbackDecisions,
                              "Decisions whose candidates came from a fallback (the grid) when the planner offered none.")
                .def_readonly("fallback_plans", &ExplorationMetrics::fallbackPlans,
                              "Paths a fallback planned after the run's planner failed.")
                .def_readonly("scans", &ExplorationMetrics::scans)
                .def_readonly("road_map_vertices", &ExplorationMetrics::roadMapVertices)
                .def_readonly("finished", &ExplorationMetrics::finished)
                .def_readonly("stop_reason", &ExplorationMetrics::stopReason,
                              "'explored', 'time_limit', 'decision_limit' or 'stuck' ('' while running).")
                .def(
                    "as_dict",
                    [](const py::object &self) {
                        py::dict out;
                        for (const char *name :
                             {"strategy", "planner", "labeller", "map", "seed", "optimize", "path_length",
                              "travel_time", "compute_time", "mission_time", "mapping_time", "wall_time", "coverage",
                              "final_entropy", "explored_area", "reachable_free_area", "decisions", "replans",
                              "replans_blocked", "replans_explored", "replans_new_room", "blacklisted",
                              "planning_failures", "collisions", "edges_invalidated", "clusters_blocked", "clusters_left",
                              "reachable_clusters_left", "clusters_left_by_reason", "fallback_decisions",
                              "fallback_plans", "scans",
                              "road_map_vertices", "finished", "stop_reason"})
                            out[name] = self.attr(name);
                        return out;
                    },
                    "The metrics as a dict.")
                .def("__repr__", [](const ExplorationMetrics &x) {
                    return "ExplorationMetrics(strategy='" + x.strategy + "', map='" + x.map +
                           "', path_length=" + std::to_string(x.pathLength) + ", mission_time=" +
                           std::to_string(x.missionTime) + ", coverage=" + std::to_string(x.coverage) +
                           ", decisions=" + std::to_string(x.decisions) + ", stop_reason='" + x.stopReason + "')";
                });

            py::class_<DecisionRecord>(m, "DecisionRecord", "One decision and its timings [s].")
                .def_readonly("mission_time", &DecisionRecord::missionTime)
                .def_readonly("robot", &DecisionRecord::robot)
                .def_readonly("goal", &DecisionRecord::goal)
                .def_readonly("candidates", &DecisionRecord::candidates)
                .def_readonly("clusters", &DecisionRecord::clusters)
                .def_readonly("reason", &DecisionRecord::reason)
                .def_readonly("planned", &DecisionRecord::planned)
                .def_readonly("planned_length", &DecisionRecord::plannedLength)
                .def_readonly("detection_time", &DecisionRecord::detectionTime)
                .def_readonly("decision_time", &DecisionRecord::decisionTime)
                .def_readonly("planning_time", &DecisionRecord::planningTime)
                .def_readonly("optimization_time", &DecisionRecord::optimizationTime)
                .def_readonly("outcome", &DecisionRecord::outcome)
                .def_readonly("driven", &DecisionRecord::driven)
                .def_readonly("entropy_reduced", &DecisionRecord::entropyReduced)
                .def("__repr__", [](const DecisionRecord &r) {
                    return "DecisionRecord(mission_time=" + std::to_string(r.missionTime) + ", goal=(" +
                           std::to_string(r.goal.x()) + ", " + std::to_string(r.goal.y()) + "), reason='" + r.reason +
                           "', planned=" + (r.planned ? "True" : "False") + ")";
                });

            // dynamic_attr: srm.explore() attaches the exploration it ran.
            py::class_<ExplorationResult>(m, "ExplorationResult", py::dynamic_attr(),
                                          "Everything a run records (a snapshot copy).")
                .def_readonly("metrics", &ExplorationResult::metrics)
                .def_property_readonly(
                    "time_series", [](const ExplorationResult &r) { return timeSeriesArray(r.timeSeries); },
                    "Structured float64 array, one row per scan, fields mission_time [s], travel_time [s], "
                    "path_length [m], entropy [bits], explored_area [m^2], coverage (e.g. ts['coverage']).")
                .def_property_readonly(
                    "trajectory", [](const ExplorationResult &r) { return trajectoryArray(r.trajectory); },
                    "float64 (n, 4): travel_time [s], x [m], y [m], yaw [rad], at each scan and path vertex.")
                .def_readonly("decisions", &ExplorationResult::decisions, "List of DecisionRecord.")
                .def(
                    "write_metrics_json",
                    [](const ExplorationResult &r, const std::string &path, std::optional<double> referenceLength) {
                        writeMetricsJson(path, r, referenceLength);
                    },
                    "path"_a, "reference_length"_a = py::none(), "Write metrics.json (atomic). Raises FileError.")
                .def(
                    "write_time_series_csv",
                    [](const ExplorationResult &r, const std::string &path) { writeTimeSeriesCsv(path, r); }, "path"_a)
                .def(
                    "write_trajectory_csv",
                    [](const ExplorationResult &r, const std::string &path) { writeTrajectoryCsv(path, r); }, "path"_a)
                .def(
                    "write_decisions_csv",
                    [](const ExplorationResult &r, const std::string &path) { writeDecisionsCsv(path, r); }, "path"_a)
                .def("__repr__", [](const ExplorationResult &r) {
                    return "ExplorationResult(map='" + r.metrics.map + "', strategy='" + r.metrics.strategy +
                           "', samples=" + std::to_string(r.timeSeries.size()) + ", decisions=" +
                           std::to_string(r.decisions.size()) + ", coverage=" + std::to_string(r.metrics.coverage) +
                           ")";
                });

            m.def("write_metrics_json", &writeMetricsJson, "path"_a, "result"_a, "reference_length"_a = py::none());
            m.def("write_time_series_csv", &writeTimeSeriesCsv, "path"_a, "result"_a);
            m.def("write_trajectory_csv", &writeTrajectoryCsv, "path"_a, "result"_a);
            m.def("write_decisions_csv", &writeDecisionsCsv, "path"_a, "result"_a);

            m.def(
                "count_trajectory_collisions",
                [](const World &world, const ExplorationResult &result, double radius, double step) {
                    return countTrajectoryCollisions(world, result.trajectory, radius, step);
                },
                "world"_a, "result"_a, "radius"_a = RobotModel().radius, "step"_a = 0.01,
                py::call_guard<py::gil_scoped_release>());
            m.def(
                "count_trajectory_collisions",
                [](const World &world, const py::array_t<double, py::array::c_style | py::array::forcecast> &traj,
                   double radius, double step) {
                    const std::vector<TrajectoryPoint> points = trajectoryFromArray(traj);
                    py::gil_scoped_release release;
                    return countTrajectoryCollisions(world, points, radius, step);
                },
                "world"_a, "trajectory"_a, "radius"_a = RobotModel().radius, "step"_a = 0.01,
                "Motions of a trajectory ((n, 4) array or ExplorationResult) overlapping obstacles of the world, "
                "checked every `step` m with a disc of `radius` m.");

            m.def("default_start", &defaultStart, "world"_a, "robot_radius"_a = RobotModel().radius,
                  "Free cell nearest the centre of the largest region where the robot fits, yaw 0.");
            m.def(
                "exploration_start",
                [](const World &world, const ExplorationOptions &options)
                { return withPythonFieldNames(true, [&] { return explorationStart(world, options); }); },
                "world"_a, "options"_a = ExplorationOptions(),
                "The start of a run with these options: options.start, else the world's start, else default_start() for "
                "the road map's growth radius (what srm explore starts from).");
        }

        void initExploration(py::module_ &m)
        {
            // The exploration refers to the world: keep it alive as long as the exploration (keep_alive<1, 2>).
            py::class_<Exploration>(m, "_Exploration")
                .def(py::init([](const World &world, const ExplorationOptions &options) {
                         return withPythonFieldNames(true, [&] {
                             py::gil_scoped_release release;
                             return new Exploration(world, options);
                         });
                     }),
                     "world"_a, "options"_a = ExplorationOptions(), py::keep_alive<1, 2>())
                .def("step", &Exploration::step, py::call_guard<py::gil_scoped_release>(),
                     "One decision and the execution of its path; False once the run has ended.")
                .def(
                    "run",
                    [](Exploration &e, const std::optional<py::function> &onDecision) {
                        // step() until the end, as Exploration::run(), with the GIL released while stepping and
                        // Ctrl-C checked between decisions.
                        while (true)
                        {
                            bool more = false;
                            {
                                py::gil_scoped_release release;
                                more = e.step();
                            }
                            if (!more)
                                break;
                            if (onDecision)
                                (*onDecision)();
                            if (PyErr_CheckSignals() != 0)
                                throw py::error_already_set();
                        }
                        return e.result();
                    },
                    "on_decision"_a = py::none(),
                    "step() until the end; on_decision() (no arguments) is called after every decision. Returns "
                    "the result (a copy).")
                .def_property_readonly("done", &Exploration::done)
                .def_property_readonly(
                    "result", [](const Exploration &e) { return e.result(); }, "What was recorded so far (a copy).")
                .def(
                    "grid", [](const Exploration &e) { return e.grid(); }, "The partial map M_o (a copy).")
                .def(
                    "road_map", [](const Exploration &e) { return e.roadMap(); }, "The road map G (a copy).")
                .def_property_readonly(
                    "pose", [](const Exploration &e) { return e.pose(); }, "The robot's pose (a copy).")
                .def_property_readonly(
                    "options", [](const Exploration &e) { return e.options(); }, "The options (a copy).")
                .def(
                    "frontiers", [](const Exploration &e) { return e.frontiers(); },
                    "Frontier clusters of the last detection (a copy).")
                .def(
                    "current_path", [](const Exploration &e) { return positionsArray(e.currentPath()); },
                    "The path being (or last) followed, float64 (k, 2) [m].")
                .def(
                    "reachable_cells",
                    [](const Exploration &e) { return flagGrid(e.world().geometry(), e.reachableCells()); },
                    "The coverage's denominator: reachable free cells of the ground truth, bool (height, width).")
                .def(
                    "trajectory", [](const Exploration &e) { return trajectoryArray(e.result().trajectory); },
                    "float64 (n, 4): travel_time [s], x, y [m], yaw [rad].")
                .def(
                    "time_series", [](const Exploration &e) { return timeSeriesArray(e.result().timeSeries); },
                    "The time series so far (see ExplorationResult.time_series).")
                .def(
                    "label_at",
                    [](const Exploration &e, const Position &p) { return e.semanticMap().labelAt(p); },
                    "position"_a, "Semantic label of a position in M_s (None when it has none yet).")
                .def_property_readonly("labeller_name",
                                       [](const Exploration &e) { return e.semanticMap().labeller().name(); })
                .def(
                    "render",
                    [](const Exploration &e, int scale) {
                        const MapCanvas canvas = renderExploration(e, scale);
                        const auto &img = canvas.image();
                        py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(img.height),
                                                       static_cast<py::ssize_t>(img.width),
                                                       static_cast<py::ssize_t>(img.channels)});
                        std::memcpy(out.mutable_data(), img.pixels.data(), img.pixels.size());
                        return out;
                    },
                    "scale"_a = 2,
                    "The C++ picture of the run state as uint8 (rows, cols, 3), row 0 = top (the map's top).")
                .def(
                    "save_render",
                    [](const Exploration &e, const std::string &path, int scale) {
                        renderExploration(e, scale).save(path);
                    },
                    "path"_a, "scale"_a = 2, "Write the C++ picture of the run state as PNG. Raises FileError.");
        }


    }  // namespace

    void initExplorationModule(py::module_ &m)
    {
        // As the srm program: OMPL's informational messages only when SRM_OMPL_LOG is set.
        ompl::msg::setLogLevel(std::getenv("SRM_OMPL_LOG") != nullptr ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
        initRobotAndOptions(m);
        initResults(m);
        initExploration(m);
    }
}  // namespace srm::python
