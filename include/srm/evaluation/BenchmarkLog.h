/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_BENCHMARK_LOG_H
#define SRM_EVALUATION_BENCHMARK_LOG_H

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "srm/evaluation/ExplorationOptions.h"
#include "srm/evaluation/ExplorationResult.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief One experiment in OMPL's benchmark log format, the text ompl::tools::Benchmark::saveResultsToStream()
            writes (OMPL 1.5.2) and ompl_benchmark_statistics (Debian's ompl-demos) loads into its SQLite database for
            Planner Arena. Used for explorations: one experiment per map, one "planner" per strategy (its options as
            the planner's common properties), one run per exploration, the time series as progress properties.

            Names carry OMPL's type suffix: "path length REAL", "decisions INTEGER", "solved BOOLEAN", "stop reason
            ENUM" (the database column is the name with '_' for blanks: path_length). Values are text as the log
            holds them; "nan" and "inf" become NULL in the database. */
        struct BenchmarkLog
        {
            struct Planner
            {
                /** \brief The planner's name (plannerConfigs.name). */
                std::string name;
                /** \brief Its settings, "name = value" lines (plannerConfigs.settings); written sorted by name. */
                std::map<std::string, std::string> common;
                /** \brief One map per run, property name (with type) -> value. A run without a property leaves it
                    empty (NULL). */
                std::vector<std::map<std::string, std::string>> runs;
                /** \brief Progress property names (with type); the first must be "time REAL". Empty: no progress. */
                std::vector<std::string> progressProperties;
                /** \brief Per run (the same order as runs), per sample, one value per progress property. */
                std::vector<std::vector<std::vector<std::string>>> progress;
            };

            /** \brief The experiment's name (experiments.name), one word. */
            std::string name;
            /** \brief Experiment properties, "name TYPE" -> value (extra columns of experiments; one word each, '-'
                becomes '_'). */
            std::map<std::string, std::string> properties;
            std::string host{"UNKNOWN"};
            /** \brief ISO 8601 start time (experiments.date). */
            std::string startTime;
            /** \brief Multi-line texts: how the experiment was set up, and the machine's CPU. */
            std::string setup, cpuInfo;
            std::string seed{"0"};
            /** \brief Limits of one run: time [s] and memory [MB]. */
            double timeLimit{0.0}, memoryLimit{0.0};
            /** \brief Runs per planner (experiments.runcount). */
            unsigned int runCount{0};
            /** \brief Seconds spent collecting the data (experiments.totaltime). */
            double totalDuration{0.0};
            /** \brief Enumerations: name (the property's column, e.g. "stop_reason") -> value names (value k is the
                k-th). */
            std::vector<std::pair<std::string, std::vector<std::string>>> enums;
            std::vector<Planner> planners;
        };

        /** \brief Write \a log in OMPL's format. \throw InvalidArgument naming the field and the value when a name or
            value could not be read back (a line break, "; " or ',' inside it, a blank in the experiment's name, a name
            without a type, progress rows of the wrong width, a first progress property other than "time REAL"). */
        void writeBenchmarkLog(std::ostream &out, const BenchmarkLog &log);
        /** \brief Write \a log to \a path, atomically (writeFileAtomically(): the file appears whole or not at all).
            \throw InvalidArgument as above; FileError when it cannot be written. */
        void writeBenchmarkLog(const std::string &path, const BenchmarkLog &log);

        /** \brief The values of ExplorationMetrics::stopReason, in the order of the "stop_reason" enum. */
        const std::vector<std::string> &explorationStopReasons();

        /** \brief The run properties of one exploration: path length, mission / travel / compute / mapping / wall
            time [s], coverage, final entropy [bits], explored area [m^2], decisions, replans, blacklisted, planning
            failures, fallback decisions, road-map vertices, clusters left (and reachable), collisions, seed,
            finished and solved (the same: the run ended "explored"), stop reason (enum explorationStopReasons()),
            and "time REAL" = the mission time (what Planner Arena plots by default), and with \a reference the
            reference tour's length and the ratio to it. \throw InvalidArgument for a stop reason not in
            explorationStopReasons(). */
        std::map<std::string, std::string> explorationRunProperties(const ExplorationMetrics &metrics,
                                                                    std::size_t collisions = 0,
                                                                    std::optional<double> reference = {});

        /** \brief The progress property names of explorationProgress(): time (mission time) [s], coverage, entropy
            [bits], path length [m], explored area [m^2]. */
        const std::vector<std::string> &explorationProgressProperties();

        /** \brief The time series of a run as progress samples: the first sample, then one whenever the mission time
            has advanced by at least \a interval [s] since the last one kept, and the last sample (strictly
            increasing times, as the progress table's key requires). \throw InvalidArgument unless interval >= 0. */
        std::vector<std::vector<std::string>> explorationProgress(const std::vector<ExplorationSample> &samples,
                                                                  double interval = 1.0);

        /** \brief The options that make a strategy's runs what they are, as a planner's common properties: strategy,
            planner and optimize as the run resolved them (\a metrics), the decision and CEM lambdas, the planning
            and optimization time caps, the robot, the laser, the clearances and the stopping rules of \a options. */
        std::map<std::string, std::string> explorationParameters(const ExplorationOptions &options,
                                                                 const ExplorationMetrics &metrics);
    }  // namespace evaluation
}  // namespace srm

#endif
