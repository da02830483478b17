/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// OMPL's benchmark log format for explorations (BenchmarkLog.h). The layout is the one of
// ompl::tools::Benchmark::saveResultsToStream() in OMPL 1.5.2, read back by ompl_benchmark_statistics.

#include "srm/evaluation/BenchmarkLog.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>

#include "srm/Exceptions.h"
#include "srm/Image.h"
#include "srm/detail/Format.h"

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            using detail::formatNumber;

            const char *const kTypes[] = {"REAL", "INTEGER", "BOOLEAN", "ENUM", "VARCHAR(128)", "TEXT"};

            /** A name or value that the reader would split or cut: line breaks always; "; " (the run separator) and
                ',' / ';' (the progress separators) where \a strict. */
            void checkText(const std::string &text, const std::string &what, bool strict)
            {
                const bool bad = text.find_first_of("\r\n") != std::string::npos ||
                                 (strict && (text.find(';') != std::string::npos || text.find(',') != std::string::npos));
                if (bad)
                    throw InvalidArgument("benchmark log: " + what + " '" + text + "' contains a line break" +
                                          (strict ? ", ';' or ','" : ""));
            }

            /** "path length REAL": words, then one of OMPL's types. */
            void checkTypedName(const std::string &name, const std::string &what)
            {
                checkText(name, what, true);
                const auto blank = name.rfind(' ');
                const std::string type = blank == std::string::npos ? std::string() : name.substr(blank + 1);
                if (blank == 0 || blank == std::string::npos ||
                    std::find(std::begin(kTypes), std::end(kTypes), type) == std::end(kTypes))
                    throw InvalidArgument("benchmark log: " + what + " '" + name +
                                          "' must be a name followed by its type (REAL, INTEGER, BOOLEAN, ENUM, "
                                          "VARCHAR(128) or TEXT)");
                if (name.find(" = ") != std::string::npos)
                    throw InvalidArgument("benchmark log: " + what + " '" + name + "' contains ' = '");
            }

            std::string flag(bool v)
            {
                return v ? "1" : "0";
            }

            std::string count(std::size_t v)
            {
                return std::to_string(v);
            }
        }  // namespace

        void writeBenchmarkLog(std::ostream &out, const BenchmarkLog &log)
        {
            checkText(log.name, "experiment name", false);
            if (log.name.find_first_of(" \t") != std::string::npos)
                throw InvalidArgument("benchmark log: experiment name '" + log.name +
                                      "' contains a blank (the reader keeps only its last word)");
            checkText(log.host, "host", false);
            checkText(log.startTime, "start time", false);
            checkText(log.seed, "seed", false);
            for (const auto *text : {&log.setup, &log.cpuInfo})
                if (text->find("|>>>") != std::string::npos)
                    throw InvalidArgument("benchmark log: the setup and CPU texts must not contain '|>>>'");

            out << "OMPL version 1.5.2\n";
            out << "Experiment " << (log.name.empty() ? "NO_NAME" : log.name) << '\n';
            out << log.properties.size() << " experiment properties\n";
            for (const auto &[name, value] : log.properties)
            {
                checkTypedName(name, "experiment property");
                if (name.find(' ') != name.rfind(' '))
                    throw InvalidArgument("benchmark log: experiment property '" + name +
                                          "' must be one word and its type (the reader drops its blanks)");
                checkText(value, "value of experiment property '" + name + "'", false);
                out << name << " = " << value << '\n';
            }
            out << "Running on " << (log.host.empty() ? "UNKNOWN" : log.host) << '\n';
            out << "Starting at " << log.startTime << '\n';
            auto block = [&](const std::string &text)
            {
                out << "<<<|\n" << text;
                if (!text.empty() && text.back() != '\n')
                    out << '\n';
                out << "|>>>\n";
            };
            block(log.setup);
            block(log.cpuInfo);
            out << (log.seed.empty() ? "0" : log.seed) << " is the random seed\n";
            out << formatNumber(log.timeLimit) << " seconds per run\n";
            out << formatNumber(log.memoryLimit) << " MB per run\n";
            out << log.runCount << " runs per planner\n";
            out << formatNumber(log.totalDuration) << " seconds spent to collect the data\n";
            out << log.enums.size() << (log.enums.size() == 1 ? " enum type\n" : " enum types\n");
            for (const auto &[name, values] : log.enums)
            {
                checkText(name, "enum name", true);
                if (name.find_first_of(" |") != std::string::npos || values.empty())
                    throw InvalidArgument("benchmark log: enum '" + name +
                                          "' must be one word with at least one value");
                out << name;
                for (const auto &v : values)
                {
                    checkText(v, "value of enum '" + name + "'", true);
                    if (v.find('|') != std::string::npos)
                        throw InvalidArgument("benchmark log: value '" + v + "' of enum '" + name + "' contains '|'");
                    out << '|' << v;
                }
                out << '\n';
            }
            out << log.planners.size() << " planners\n";
            for (const auto &p : log.planners)
            {
                checkText(p.name, "planner name", false);
                if (p.name.empty())
                    throw InvalidArgument("benchmark log: a planner without a name");
                out << p.name << '\n';
                out << p.common.size() << " common properties\n";
                for (const auto &[name, value] : p.common)
                {
                    checkText(name, "common property of planner '" + p.name + "'", false);
                    checkText(value, "value of common property '" + name + "'", false);
                    out << name << " = " << value << '\n';
                }
                std::vector<std::string> names;
                for (const auto &run : p.runs)
                    for (const auto &entry : run)
                        names.push_back(entry.first);
                std::sort(names.begin(), names.end());
                names.erase(std::unique(names.begin(), names.end()), names.end());
                out << names.size() << " properties for each run\n";
                for (const auto &name : names)
                {
                    checkTypedName(name, "run property of planner '" + p.name + "'");
                    out << name << '\n';
                }
                out << p.runs.size() << " runs\n";
                for (const auto &run : p.runs)
                {
                    for (const auto &name : names)
                    {
                        const auto it = run.find(name);
                        if (it != run.end())
                        {
                            checkText(it->second, "value of run property '" + name + "'", true);
                            out << it->second;
                        }
                        out << "; ";
                    }
                    out << '\n';
                }
                if (!p.progressProperties.empty())
                {
                    if (p.progressProperties.front() != "time REAL")
                        throw InvalidArgument("benchmark log: the first progress property of planner '" + p.name +
                                              "' must be 'time REAL', got '" + p.progressProperties.front() + "'");
                    if (p.progress.size() != p.runs.size())
                        throw InvalidArgument("benchmark log: planner '" + p.name + "' has " +
                                              count(p.progress.size()) + " progress series for " +
                                              count(p.runs.size()) + " runs");
                    out << p.progressProperties.size() << " progress properties for each run\n";
                    for (const auto &name : p.progressProperties)
                    {
                        checkTypedName(name, "progress property of planner '" + p.name + "'");
                        out << name << '\n';
                    }
                    out << p.progress.size() << " runs\n";
                    for (const auto &series : p.progress)
                    {
                        for (const auto &sample : series)
                        {
                            if (sample.size() != p.progressProperties.size())
                                throw InvalidArgument("benchmark log: a progress sample of planner '" + p.name +
                                                      "' has " + count(sample.size()) + " values for " +
                                                      count(p.progressProperties.size()) + " properties");
                            for (const auto &v : sample)
                            {
                                checkText(v, "progress value", true);
                                out << v << ',';
                            }
                            out << ';';
                        }
                        out << '\n';
                    }
                }
                out << ".\n";
            }
        }

        void writeBenchmarkLog(const std::string &path, const BenchmarkLog &log)
        {
            std::ostringstream s;
            writeBenchmarkLog(s, log);
            writeFileAtomically(path, s.str());
        }

        const std::vector<std::string> &explorationStopReasons()
        {
            static const std::vector<std::string> reasons{"explored", "stuck", "time_limit", "decision_limit"};
            return reasons;
        }

        std::map<std::string, std::string> explorationRunProperties(const ExplorationMetrics &m, std::size_t collisions,
                                                                    std::optional<double> reference)
        {
            const auto &reasons = explorationStopReasons();
            const auto reason = std::find(reasons.begin(), reasons.end(), m.stopReason);
            if (reason == reasons.end())
                throw InvalidArgument("explorationRunProperties: stop reason '" + m.stopReason +
                                      "' is none of: " + detail::joinNames(reasons));
            std::map<std::string, std::string> p;
            p["time REAL"] = formatNumber(m.missionTime);
            p["mission time REAL"] = formatNumber(m.missionTime);
            p["travel time REAL"] = formatNumber(m.travelTime);
            p["compute time REAL"] = formatNumber(m.computeTime);
            p["mapping time REAL"] = formatNumber(m.mappingTime);
            p["wall time REAL"] = formatNumber(m.wallTime);
            p["path length REAL"] = formatNumber(m.pathLength);
            p["coverage REAL"] = formatNumber(m.coverage);
            p["final entropy REAL"] = formatNumber(m.finalEntropy);
            p["explored area REAL"] = formatNumber(m.exploredArea);
            p["reachable free area REAL"] = formatNumber(m.reachableFreeArea);
            p["decisions INTEGER"] = count(m.decisions);
            p["replans INTEGER"] = count(m.replans);
            p["blacklisted INTEGER"] = count(m.blacklisted);
            p["planning failures INTEGER"] = count(m.planningFailures);
            p["fallback decisions INTEGER"] = count(m.fallbackDecisions);
            p["road map vertices INTEGER"] = count(m.roadMapVertices);
            p["clusters left INTEGER"] = count(m.clustersLeft);
            p["reachable clusters left INTEGER"] = count(m.reachableClustersLeft);
            p["scans INTEGER"] = count(m.scans);
            p["collisions INTEGER"] = count(collisions);
            p["seed INTEGER"] = std::to_string(m.seed);
            p["finished BOOLEAN"] = flag(m.finished);
            p["solved BOOLEAN"] = flag(m.finished);
            p["stop reason ENUM"] = count(static_cast<std::size_t>(reason - reasons.begin()));
            if (reference)
            {
                p["reference path length REAL"] = formatNumber(*reference);
                p["path over reference REAL"] =
                    formatNumber(*reference > 0.0 ? m.pathLength / *reference : std::nan(""));
            }
            return p;
        }

        const std::vector<std::string> &explorationProgressProperties()
        {
            static const std::vector<std::string> names{"time REAL", "coverage REAL", "entropy REAL",
                                                        "path length REAL", "explored area REAL"};
            return names;
        }

        std::vector<std::vector<std::string>> explorationProgress(const std::vector<ExplorationSample> &samples,
                                                                  double interval)
        {
            if (!(interval >= 0.0) || !std::isfinite(interval))
                throw InvalidArgument("explorationProgress: interval must be finite and >= 0 [s], got " +
                                      formatNumber(interval));
            std::vector<std::vector<std::string>> out;
            auto row = [](const ExplorationSample &s) -> std::vector<std::string>
            {
                return {formatNumber(s.missionTime), formatNumber(s.coverage), formatNumber(s.entropy),
                        formatNumber(s.pathLength), formatNumber(s.exploredArea)};
            };
            double last = -std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < samples.size(); ++i)
            {
                const double t = samples[i].missionTime;
                const bool isLast = i + 1 == samples.size();
                if (!(t > last) || (!isLast && t - last < interval && !out.empty()))
                    continue;
                out.push_back(row(samples[i]));
                last = t;
            }
            return out;
        }

        std::map<std::string, std::string> explorationParameters(const ExplorationOptions &o,
                                                                 const ExplorationMetrics &m)
        {
            std::map<std::string, std::string> p;
            p["strategy"] = m.strategy;
            p["planner"] = m.planner;
            p["labeller"] = m.labeller;
            p["optimize"] = m.optimize ? "true" : "false";
            p["decision_lambda"] = formatNumber(o.decisionLambda);
            p["cem_lambda"] = formatNumber(o.lambda);
            p["cem_iterations"] = std::to_string(o.cemIterations);
            p["cem_samples"] = std::to_string(o.cemSamples);
            p["planning_time"] = formatNumber(o.planningTime);
            p["planner_iterations"] = std::to_string(o.plannerIterations);
            p["optimization_time"] = formatNumber(o.optimizationTime);
            p["robot_radius"] = formatNumber(o.robot.radius);
            p["robot_max_speed"] = formatNumber(o.robot.maxSpeed);
            p["robot_max_turn_rate"] = formatNumber(o.robot.maxTurnRate);
            p["scan_rate"] = formatNumber(o.robot.scanRate);
            p["laser_beams"] = std::to_string(o.laser.beams);
            p["laser_max_range"] = formatNumber(o.laser.maxRange);
            p["laser_range_noise"] = formatNumber(o.laser.rangeNoiseStdDev);
            p["planning_margin"] = formatNumber(o.planningMargin);
            p["growth_margin"] = formatNumber(o.growthMargin);
            p["roadmap_neighbour_radius"] = formatNumber(o.roadMap.neighbourRadius);
            p["roadmap_neighbours"] = std::to_string(o.roadMap.maxNeighbours);
            p["min_cluster_size"] = std::to_string(o.frontier.minClusterSize);
            p["misclassification_rate"] = formatNumber(o.misclassificationRate);
            p["blacklist_radius"] = formatNumber(o.blacklistRadius);
            p["max_attempts"] = std::to_string(o.maxAttempts);
            p["stuck_decisions"] = std::to_string(o.stuckDecisions);
            p["mission_time_limit"] = formatNumber(o.missionTimeLimit);
            p["count_compute_time"] = o.countComputeTime ? "true" : "false";
            return p;
        }
    }  // namespace evaluation
}  // namespace srm
