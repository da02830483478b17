/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_BENCHMARKS_OMPL_BENCHMARK_H
#define SRM_BENCHMARKS_OMPL_BENCHMARK_H

// Private to the srm_ompl_benchmark program (see ompl_benchmark.cpp for what it measures): its options, the planners
// it benchmarks (OmplBenchmarkPlanners.cpp), the exploration-snapshot experiments (OmplBenchmarkExploration.cpp), the
// static problems (OmplBenchmarkStatic.cpp) and their summary (OmplBenchmarkSummary.cpp).

#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "srm/RoadMap.h"
#include "srm/evaluation/Exploration.h"

#ifndef SRM_SHARED_MAPS_DIR
#define SRM_SHARED_MAPS_DIR "../shared/maps/real"
#endif

namespace srm::benchmarks::omplbench
{
    // Defaults of the static mode (--static): runs per planner and query, queries per problem.
    constexpr unsigned int STATIC_GRID_WALLS_RUNS = 100;
    constexpr unsigned int STATIC_DEFAULT_RUNS = 10;
    constexpr int STATIC_CIRCLES_QUERIES = 50;
    constexpr int STATIC_MAP_QUERIES = 10;
    constexpr int STATIC_REAL_QUERIES = 5;
    constexpr unsigned int STATIC_REAL_RUNS = 5;
    /** \brief Benchmark runs Planner::solve(ptc, 0.1): its time limit is evaluated every 0.1 s, so a run may last
        that much longer [s]. A run solved later than the limit plus this period (LazyPRM's repair loop ignores the
        termination condition in OMPL 1.5.2) does not count as a success. */
    constexpr double TERMINATION_CHECK_PERIOD = 0.1;

    /** \brief Every planner the program knows, in the default order. */
    inline const std::vector<std::string> ALL_PLANNERS{"SRM",        "SRM-standalone", "RRTstar", "RRTConnect",
                                                       "PRMstar",    "LazyPRMstar",    "BITstar"};

    struct Options
    {
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::vector<std::string> planners{ALL_PLANNERS};
        int queries{5};
        unsigned int runs{10};
        double time{1.0};
        double memory{4096.0};
        double fraction{0.5};
        double minDistance{3.0};
        double threshold{1.0};
        std::string objective{"both"};
        std::string out{"ompl_benchmark_logs"};
        unsigned int seed{1};
        bool simplify{true};
        bool verbose{false};
        double robotRadius{0.2};
        double bridgeRadius{srm::evaluation::ExplorationOptions().roadMap.bridgeRadius};
        double growthMargin{0.1};

        // Static problems (--static, --problems; srm::evaluation::PlanningProblems).
        bool staticMode{false};
        std::vector<std::string> problems{"grid_walls", "circles", "map1", "map2", "map3", "map4", "real"};
        bool runsGiven{false};
        bool queriesGiven{false};
        std::size_t warmUp{20};
        std::string realMapsDir{SRM_SHARED_MAPS_DIR};
        std::string csv;
    };

    /** \brief The options of the command line (CLI11; ompl_benchmark.cpp). \return the exit code when the program
        is to stop now (0 after --help, 2 for bad options, with a message on stderr), std::nullopt otherwise. */
    std::optional<int> parseOptions(int argc, char **argv, Options &opt);

    // ---- helpers (OmplBenchmarkPlanners.cpp) ------------------------------------------------------------------------

    /** \brief \a v by "%.6g". */
    std::string fmt(double v);

    /** \brief Median of \a v (NaN when empty). */
    double median(std::vector<double> v);

    /** \brief Quantile \a q in [0, 1] of \a v, linear between order statistics (NaN when empty). */
    double quantile(std::vector<double> v, double q);

    /** \brief "<argv0>: <message>" on stderr (and a hint at --help for code 2), then exit with \a code. */
    [[noreturn]] void fail(const char *argv0, const std::string &message, int code = 2);

    /** \brief Create the output folder and check that a file can be written into it (else fail(..., 1)). */
    void prepareOutDir(const char *argv0, const std::string &dir);

    /** \brief What the post-run event needs from any planner: the time inside solve() alone, the raw (unsimplified)
        solution, and the first solution reported through the intermediate-solution callback. */
    class Measured
    {
    public:
        virtual ~Measured() = default;

        double solveTime{0.0};
        std::optional<ompl::geometric::PathGeometric> rawPath;
        std::optional<double> firstTime;
        std::optional<double> firstCost;
        /** \brief Duration of the last clear() and of the last getPlannerData() [s] (Benchmark calls both once per
            run: clear() before it, getPlannerData() after it). */
        double clearTime{0.0};
        mutable double plannerDataTime{0.0};
    };

    /** \brief A planner by name (one of ALL_PLANNERS, which are also Measured); SRM gets the road map \a rm, and may
        grow it when \a growGiven is set. nullptr for an unknown name. */
    ompl::base::PlannerPtr makePlanner(const std::string &name, const ompl::base::SpaceInformationPtr &si,
                                       const srm::RoadMap &rm, bool growGiven = false);

    /** \brief Benchmark that writes the real OMPL version into the log's first line (OMPL_VERSION is empty in
        Debian's build, so the database would say "OMPL version"). */
    class VersionedBenchmark : public ompl::tools::Benchmark
    {
    public:
        using ompl::tools::Benchmark::Benchmark;

        bool saveResultsToStream(std::ostream &out) const override;

        /** \brief Benchmark::benchmark() once per planner (in the order added), each call timed by the wall clock,
            with the results merged into this experiment as one call would have recorded them: the planners in order,
            the setup information listing every planner's properties, the total duration the sum of the calls'.
            \return the wall time of each call [s], one per planner.
            @throw std::runtime_error when a call recorded no experiment (Benchmark found no goal). */
        std::vector<double> benchmarkEachPlanner(const Request &req);

        static std::string versionString();
    };

    /** \brief The log of \a bench into \a path, through a temporary file. \return false when it cannot be written. */
    bool writeLogAtomically(const VersionedBenchmark &bench, const std::filesystem::path &path);

    // ---- the two modes ----------------------------------------------------------------------------------------------

    /** \brief The default mode: the planners on queries of the exploration snapshots (OmplBenchmarkExploration.cpp).
        \return the exit code. */
    int runExploration(const Options &opt, const char *argv0);

    /** \brief The --static mode: every problem, query and planner through Benchmark, logs, summary, CSV
        (OmplBenchmarkStatic.cpp). \return the exit code. */
    int runStatic(const Options &opt, const char *argv0);

    // ---- the static mode's summary (OmplBenchmarkSummary.cpp) -------------------------------------------------------

    /** \brief \a s as a column name of OMPL's benchmark database: every character but letters and digits becomes
        '_'. */
    std::string columnName(const std::string &s);

    /** \brief One planner's numbers over a problem's experiments. */
    struct PlannerStats
    {
        std::size_t runs{0};
        std::size_t solved{0};
        /** \brief "planner time" of the solved runs [s]. */
        std::vector<double> times;
        /** \brief "simplified solution length" (or "solution length" without simplification) of the solved runs. */
        std::vector<double> lengths;
        /** \brief Per experiment: Benchmark wall time per run / mean "planner time". */
        std::vector<double> wallRatios;
        /** \brief Sums over the experiments [s]: Benchmark wall time (without the post-run event), planner time. */
        double wallSum{0.0};
        double plannerSum{0.0};
        /** \brief Sums over the runs [s]: Benchmark's "time" (around solve()), "simplification time", clear(),
            getPlannerData(). */
        double benchTimeSum{0.0};
        double simplifySum{0.0};
        double clearSum{0.0};
        double plannerDataSum{0.0};
        /** \brief Runs with an invalid (simplified) solution by the problem's independent check. */
        std::size_t invalidSolutions{0};
        /** \brief Runs solved exactly only after the time limit (plus TERMINATION_CHECK_PERIOD): not successes. */
        std::size_t late{0};
        /** \brief Per query (in order): median planner time [s] and median length [m] of the successful runs, NaN
            when none succeeded. */
        std::vector<double> queryTimes;
        std::vector<double> queryLengths;
    };

    /** \brief A problem's setting and its planners' numbers. */
    struct ProblemSummary
    {
        std::string name;
        std::string description;
        std::size_t queries{0};
        unsigned int runs{0};
        bool warmedUp{false};
        std::size_t warmUpQueries{0};
        std::size_t warmUpSolved{0};
        double warmUpSeconds{0.0};
        std::size_t roadMapVertices{0};
        std::size_t roadMapEdges{0};
        std::map<std::string, PlannerStats> planners;
    };

    /** \brief printf-formatted \a v, or "-" when it is NaN. */
    std::string cell(const char *format, double v);

    /** \brief The summary table of one problem on stdout. */
    void printSummary(const ProblemSummary &summary, const Options &opt, bool simplify);

    /** \brief One row per problem and planner with the summary's numbers into \a path, through a temporary file.
        \return false when it cannot be written. */
    bool writeCsv(const std::string &path, const std::vector<ProblemSummary> &summaries, const Options &opt);
}  // namespace srm::benchmarks::omplbench

#endif
