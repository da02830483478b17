/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// SRM against OMPL's planners with ompl::tools::Benchmark, so that the results land in OMPL's benchmark database
// (ompl_benchmark_statistics, Planner Arena). For each test map, the partial map and road map at a tour fraction
// (TourRecorder with the exploration's road-map parameters, Unchecked edges settled on the snapshot, as in
// srm_vs_rrtstar) give a set of planning problems: queries between road-map vertices at least
// --min-distance apart, which an 8-connected grid search on the partial map proves solvable. Each query is one
// Benchmark experiment per objective mode, with the planners
//   SRM             SRM on the exploration's road map (setRoadMap(); its clear(), which Benchmark calls before
//                   every run, returns to that road map, so every run starts from the same graph)
//   SRM-standalone  SRM growing its own road map from virtual scans (no exploration road map)
//   RRTstar, RRTConnect, PRMstar, LazyPRMstar, BITstar
// all on the same SimpleSetup (partial map, Unknown cells free, the same disc robot, validity checker and motion
// validator). One log per experiment goes to --out DIR (written through a temporary file, then renamed to NAME.log).
//
// What "time" means (fairness): SRM returns at its first path, RRTstar / PRMstar / LazyPRMstar / BITstar keep
// improving until their objective's cost threshold is met or the time runs out. So every query is run in two modes
// (--objective both, the default):
//   NAME_first    cost threshold +inf: every planner stops at its first exact solution; "time" is the time to the
//                 first solution, comparable across all planners;
//   NAME_anytime  cost threshold = --threshold x the reference length (the length of a feasible 8-connected grid
//                 path between the query's cells, an upper bound of the optimum); 0 means never satisfied. "time" is
//                 the time until a path that short was found or the time limit; compare "solution length" (and
//                 "reached threshold") there, and the "first solution time" that the optimizing planners report
//                 through the problem's intermediate-solution callback.
// The log's "time" is Benchmark's: wall time around Planner::solve(ptc, 0.1), including its termination-checking
// thread (up to about 1 ms to start and join); "planner time" (added below) is the time inside solve() alone, which
// matters for SRM's sub-millisecond queries. The simplification (Request::simplify) is timed apart by Benchmark. SRM
// given the road map does not pay for building it (the exploration did, scan by scan); SRM-standalone does.
//
// Run properties added by the post-run event: planner time REAL, reached threshold BOOLEAN (anytime), first solution
// time REAL / first solution length REAL (when known), raw solution invalid samples INTEGER and solution invalid
// samples INTEGER (countInvalidPathSamples() of the raw and the final, simplified path against the ground-truth map,
// every 1 cm: the planners see Unknown cells as free). SRM's progress properties (vertices, edges, lazy repairs,
// virtual scans, searches) are in every run too, final values, as Planner::getPlannerData() adds them; sampled
// progress (every 50 ms) exists only for runs that last that long. Experiment properties: map, query, mode, tour fraction, reference length, cost threshold, start and goal.
//
//   build/bin/srm_ompl_benchmark [--maps map1,...] [--queries N] [--runs N] [--time S] [--memory MB] [--out DIR] ...
//   (--help lists every option)
//
// Static problems (--static, or --problems grid_walls,circles,map1,...,real): the seeded problems of
// srm::evaluation::makePlanningProblem() (include/srm/evaluation/PlanningProblems.h): grid_walls (one query, 100 runs
// by default), circles, map1..map4 fully known, and the six public real maps of ../shared/maps/real (skipped when the
// folder is absent). One first-solution experiment (cost threshold +inf) per problem and query, NAME_qK_first.log.
// "SRM" answers on a road map built beforehand, per problem, by one SRM in standalone mode over the problem's
// warm-up queries (clearQuery() between them, never clear()); it may grow that road map (setGrowGivenRoadMap(true)),
// and its clear() returns to it before every run. Each planner is benchmarked by its own Benchmark::benchmark() call
// (the results merged into one experiment), so that the wall clock around the call, divided by the runs, gives the
// Benchmark wall time per run of that planner; the post-run event's own time (our path checks) is measured and left
// out. OMPL 1.5.2's Benchmark has no Request::useThreads: it runs the planner in the calling thread already (plus
// solve(ptc, 0.1)'s termination-checking thread and the progress-property thread).
// Run properties added: planner time, clear time, planner data time REAL (the planner's clear() before the run and
// getPlannerData() after it), first solution time / length, raw solution invalid samples and solution invalid
// samples (the problem's independent check, every 1 cm). Experiment properties: problem, query, start, goal,
// straight-line and grid reference length, robot radius, seed, the warm-up (queries, solved, time) and the road map
// (vertices, edges), and per planner wall_time_per_run_P, post_run_time_per_run_P and wall_time_ratio_P (wall time
// per run / mean planner time). The summary (stdout, and --csv FILE) gives per problem and planner the success rate
// (exact solutions within the time limit), the median and IQR of the planner time of the successful runs, the median
// simplified solution length, the wall-time ratio, SRM's and SRM-standalone's ratios to LazyPRMstar, RRTConnect and
// RRTstar, and a breakdown of Benchmark's time per run.
//
//   build/bin/srm_ompl_benchmark --static [--problems a,b,...] [--runs N] [--queries N] [--warmup N] [--csv FILE] ...

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/Image.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/PlanningProblems.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
namespace ev = srm::evaluation;
namespace fs = std::filesystem;

#ifndef SRM_SHARED_MAPS_DIR
#define SRM_SHARED_MAPS_DIR "../shared/maps/real"
#endif

namespace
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

    const std::vector<std::string> ALL_PLANNERS{"SRM",        "SRM-standalone", "RRTstar", "RRTConnect",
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
        double bridgeRadius{ev::ExplorationOptions().roadMap.bridgeRadius};
        double growthMargin{0.1};

        // Static problems (--static, --problems; srm::evaluation::PlanningProblems).
        bool staticMode{false};
        std::vector<std::string> problems{"grid_walls", "circles", "map1", "map2", "map3", "map4", "real"};
        bool runsGiven{false};
        bool queriesGiven{false};
        std::size_t warmUp{20};
        std::string realMapsDir{SRM_SHARED_MAPS_DIR};
        std::string csv;
        /** \brief Options of one mode given on the command line, to refuse them in the other mode. */
        std::vector<std::string> explorationOnly, staticOnly;
    };

    std::string fmt(double v)
    {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        return buf;
    }

    void printUsage(std::FILE *to, const char *argv0)
    {
        std::fprintf(
            to,
            "usage: %s [options]\n"
            "  --maps a,b,...      embedded maps (default map1,map2,map3,map4)\n"
            "  --queries N         queries per map, N >= 1 (default 5)\n"
            "  --runs N            runs per planner and experiment, N >= 1 (default 10)\n"
            "  --time S            time limit per run [s], > 0 (default 1)\n"
            "  --memory MB         memory limit per run [MB], > 0 (default 4096)\n"
            "  --fraction F        tour fraction of the partial map and road map, in (0, 1] (default 0.5)\n"
            "  --min-distance D    minimum start-goal distance [m], >= 0 (default 3)\n"
            "  --objective M       first | anytime | both (default both): cost threshold +inf (first solution),\n"
            "                      or --threshold x reference length, or one experiment of each per query\n"
            "  --threshold F       anytime cost threshold as a multiple of the grid reference length, >= 0;\n"
            "                      0 = never satisfied, planners use the whole time (default 1)\n"
            "  --planners a,b,...  subset of SRM,SRM-standalone,RRTstar,RRTConnect,PRMstar,LazyPRMstar,BITstar\n"
            "  --seed S            seed of OMPL's RNG and of the query choice (default 1)\n"
            "  --bridge R          road-map bridge radius during the exploration [m] (default 2)\n"
            "  --no-simplify       do not simplify solutions (Benchmark::Request::simplify)\n"
            "  --out DIR           folder of the .log files, created when missing (default ompl_benchmark_logs)\n"
            "  --verbose           OMPL's INFO messages outside the runs\n"
            "\n"
            "Static problems (instead of the exploration snapshots; --maps, --fraction, --objective, --threshold\n"
            "and --bridge do not apply): one first-solution experiment (cost threshold +inf) per problem and query;\n"
            "SRM answers on a road map that SRM-standalone built beforehand over warm-up queries (clearQuery()\n"
            "between them), which it may grow; a summary table per problem at the end.\n"
            "  --static            run the static problems (default list below)\n"
            "  --problems a,b,...  static problems, implies --static; default\n"
            "                      grid_walls,circles,map1,map2,map3,map4,real:\n"
            "                      grid_walls  10 m grid, 4 one-cell walls with one-cell gaps, point robot, one\n"
            "                                  left-to-right query\n"
            "                      circles     [0,10]^2 with 30 random circles, point robot\n"
            "                      map1..map4  embedded maps, fully known, robot radius 0.2 m\n"
            "                      real        the six maps of --real-maps (skipped when the folder is absent),\n"
            "                                  or one of them by its file stem: aws_small_house,\n"
            "                                  willow-full-0.05, Freiburg79_scan, lab_intel, lab_a_scan, office_d\n"
            "  --runs N            runs per planner and query (default %u for grid_walls, %u for the real maps,\n"
            "                      %u otherwise)\n"
            "  --queries N         queries of circles (default %d), of map1..map4 (default %d) and of each real\n"
            "                      map (default %d); grid_walls has one\n"
            "  --warmup N          warm-up queries of SRM's road map, N >= 0 (default 20)\n"
            "  --real-maps DIR     folder of the real maps (default %s)\n"
            "  --csv FILE          one row per problem and planner with the summary's numbers (written\n"
            "                      through a temporary file, then renamed)\n"
            "  --seed, --time, --memory, --min-distance, --planners, --no-simplify, --out, --verbose: as above\n",
            argv0, STATIC_GRID_WALLS_RUNS, STATIC_REAL_RUNS, STATIC_DEFAULT_RUNS, STATIC_CIRCLES_QUERIES,
            STATIC_MAP_QUERIES, STATIC_REAL_QUERIES, SRM_SHARED_MAPS_DIR);
    }

    [[noreturn]] void fail(const char *argv0, const std::string &message, int code = 2)
    {
        std::fprintf(stderr, "%s: %s\n", argv0, message.c_str());
        if (code == 2)
            std::fprintf(stderr, "(try %s --help)\n", argv0);
        std::exit(code);
    }

    std::vector<std::string> splitList(const std::string &v)
    {
        std::vector<std::string> out;
        std::stringstream ss(v);
        for (std::string item; std::getline(ss, item, ',');)
            if (!item.empty())
                out.push_back(item);
        return out;
    }

    double parseDouble(const char *argv0, const std::string &flag, const std::string &v)
    {
        std::size_t used = 0;
        double d = 0.0;
        try
        {
            d = std::stod(v, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (used != v.size() || v.empty() || !std::isfinite(d))
            fail(argv0, "bad value '" + v + "' for " + flag + " (a finite number)");
        return d;
    }

    long parseInt(const char *argv0, const std::string &flag, const std::string &v)
    {
        std::size_t used = 0;
        long n = 0;
        try
        {
            n = std::stol(v, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (used != v.size() || v.empty())
            fail(argv0, "bad value '" + v + "' for " + flag + " (an integer)");
        return n;
    }

    Options parseOptions(int argc, char **argv)
    {
        Options opt;
        const char *argv0 = argv[0];
        for (int i = 1; i < argc; ++i)
        {
            const std::string a = argv[i];
            if (a == "--help" || a == "-h")
            {
                printUsage(stdout, argv0);
                std::exit(0);
            }
            if (a == "--no-simplify")
            {
                opt.simplify = false;
                continue;
            }
            if (a == "--verbose")
            {
                opt.verbose = true;
                continue;
            }
            if (a == "--static")
            {
                opt.staticMode = true;
                continue;
            }
            if (a.rfind("--", 0) != 0)
                fail(argv0, "unexpected argument '" + a + "'");
            if (i + 1 >= argc)
                fail(argv0, "option " + a + " needs a value");
            const std::string v = argv[++i];
            if (a == "--maps" || a == "--fraction" || a == "--objective" || a == "--threshold" || a == "--bridge")
                opt.explorationOnly.push_back(a);
            if (a == "--warmup" || a == "--real-maps" || a == "--csv")
                opt.staticOnly.push_back(a);
            if (a == "--maps")
                opt.maps = splitList(v);
            else if (a == "--problems")
            {
                opt.problems = splitList(v);
                opt.staticMode = true;
            }
            else if (a == "--warmup")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 0 || n > 10000)
                    fail(argv0, "--warmup must be in [0, 10000], got " + v);
                opt.warmUp = static_cast<std::size_t>(n);
            }
            else if (a == "--real-maps")
                opt.realMapsDir = v;
            else if (a == "--csv")
                opt.csv = v;
            else if (a == "--planners")
                opt.planners = splitList(v);
            else if (a == "--queries")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 10000)
                    fail(argv0, "--queries must be in [1, 10000], got " + v);
                opt.queries = static_cast<int>(n);
                opt.queriesGiven = true;
            }
            else if (a == "--runs")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 100000)
                    fail(argv0, "--runs must be in [1, 100000], got " + v);
                opt.runs = static_cast<unsigned int>(n);
                opt.runsGiven = true;
            }
            else if (a == "--seed")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 4294967295L)
                    fail(argv0, "--seed must be in [1, 4294967295], got " + v);
                opt.seed = static_cast<unsigned int>(n);
            }
            else if (a == "--time")
                opt.time = parseDouble(argv0, a, v);
            else if (a == "--memory")
                opt.memory = parseDouble(argv0, a, v);
            else if (a == "--fraction")
                opt.fraction = parseDouble(argv0, a, v);
            else if (a == "--min-distance")
                opt.minDistance = parseDouble(argv0, a, v);
            else if (a == "--threshold")
                opt.threshold = parseDouble(argv0, a, v);
            else if (a == "--bridge")
                opt.bridgeRadius = parseDouble(argv0, a, v);
            else if (a == "--objective")
                opt.objective = v;
            else if (a == "--out")
                opt.out = v;
            else
                fail(argv0, "unknown option '" + a + "'");
        }

        if (!(opt.time > 0.0))
            fail(argv0, "--time must be positive, got " + fmt(opt.time));
        if (!(opt.memory > 0.0))
            fail(argv0, "--memory must be positive, got " + fmt(opt.memory));
        if (!(opt.fraction > 0.0 && opt.fraction <= 1.0))
            fail(argv0, "--fraction must be in (0, 1], got " + fmt(opt.fraction));
        if (opt.minDistance < 0.0)
            fail(argv0, "--min-distance must be >= 0, got " + fmt(opt.minDistance));
        if (opt.threshold < 0.0)
            fail(argv0, "--threshold must be >= 0, got " + fmt(opt.threshold));
        if (opt.bridgeRadius < 0.0)
            fail(argv0, "--bridge must be >= 0, got " + fmt(opt.bridgeRadius));
        if (opt.objective != "first" && opt.objective != "anytime" && opt.objective != "both")
            fail(argv0, "--objective must be first, anytime or both, got '" + opt.objective + "'");
        if (opt.out.empty())
            fail(argv0, "--out needs a folder");
        if (opt.maps.empty())
            fail(argv0, "--maps needs at least one map");
        for (const auto &m : opt.maps)
            if (!ev::isEmbeddedMap(m))
            {
                std::string known;
                for (const auto &n : ev::embeddedMapNames())
                    known += (known.empty() ? "" : ", ") + n;
                fail(argv0, "unknown map '" + m + "' (known: " + known + ")");
            }
        if (opt.staticMode && !opt.explorationOnly.empty())
            fail(argv0, opt.explorationOnly.front() + " applies to the exploration snapshots, not to --static");
        if (!opt.staticMode && !opt.staticOnly.empty())
            fail(argv0, opt.staticOnly.front() + " needs --static (or --problems)");
        if (opt.staticMode)
        {
            if (opt.problems.empty())
                fail(argv0, "--problems needs at least one problem");
            for (const auto &p : opt.problems)
                if (p != "real" && !ev::isPlanningProblemName(p))
                {
                    std::string known;
                    for (const auto &n : ev::builtInProblemNames())
                        known += n + ", ";
                    known += "real";
                    for (const auto &n : ev::realMapNames())
                        known += ", " + n;
                    fail(argv0, "unknown problem '" + p + "' (known: " + known + ")");
                }
            if (opt.realMapsDir.empty())
                fail(argv0, "--real-maps needs a folder");
        }
        if (opt.planners.empty())
            fail(argv0, "--planners needs at least one planner");
        for (const auto &p : opt.planners)
            if (std::find(ALL_PLANNERS.begin(), ALL_PLANNERS.end(), p) == ALL_PLANNERS.end())
                fail(argv0, "unknown planner '" + p +
                                "' (known: SRM, SRM-standalone, RRTstar, RRTConnect, PRMstar, LazyPRMstar, BITstar)");
        return opt;
    }

    /** \brief Create the output folder and check that a file can be written into it. */
    void prepareOutDir(const char *argv0, const std::string &dir)
    {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir))
            fail(argv0, "cannot create output folder '" + dir + "'" + (ec ? ": " + ec.message() : std::string()), 1);
        const fs::path probe = fs::path(dir) / (".write-test-" + std::to_string(::getpid()));
        {
            std::ofstream f(probe);
            if (!(f << "x") || !(f.flush()))
                fail(argv0, "output folder '" + dir + "' is not writable", 1);
        }
        fs::remove(probe, ec);
    }

    /** \brief What the post-run event needs from any planner: the time inside solve() alone, the raw (unsimplified)
        solution, and the first solution reported through the intermediate-solution callback. */
    class Measured
    {
    public:
        virtual ~Measured() = default;

        double solveTime{0.0};
        std::optional<og::PathGeometric> rawPath;
        std::optional<double> firstTime;
        std::optional<double> firstCost;
        /** \brief Duration of the last clear() and of the last getPlannerData() [s] (Benchmark calls both once per
            run: clear() before it, getPlannerData() after it). */
        double clearTime{0.0};
        mutable double plannerDataTime{0.0};
    };

    /** \brief A planner P whose solve() records Measured's fields; otherwise P itself (name, parameters, progress
        properties, planner data). */
    template <class P>
    class MeasuredPlanner final : public P, public Measured
    {
    public:
        template <class... Args>
        explicit MeasuredPlanner(Args &&...args) : P(std::forward<Args>(args)...)
        {
        }

        using P::solve;

        void clear() override
        {
            const auto t0 = ompl::time::now();
            P::clear();
            clearTime = ompl::time::seconds(ompl::time::now() - t0);
        }

        void getPlannerData(ob::PlannerData &data) const override
        {
            const auto t0 = ompl::time::now();
            P::getPlannerData(data);
            plannerDataTime = ompl::time::seconds(ompl::time::now() - t0);
        }

        ob::PlannerStatus solve(const ob::PlannerTerminationCondition &ptc) override
        {
            rawPath.reset();
            firstTime.reset();
            firstCost.reset();
            const ob::ProblemDefinitionPtr pdef = this->getProblemDefinition();
            const auto t0 = ompl::time::now();
            const ob::ReportIntermediateSolutionFn previous = pdef->getIntermediateSolutionCallback();
            pdef->setIntermediateSolutionCallback(
                [this, t0](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &cost)
                {
                    if (!firstTime)
                    {
                        firstTime = ompl::time::seconds(ompl::time::now() - t0);
                        firstCost = cost.value();
                    }
                });
            ob::PlannerStatus status;
            try
            {
                status = P::solve(ptc);
            }
            catch (...)
            {
                pdef->setIntermediateSolutionCallback(previous);
                solveTime = ompl::time::seconds(ompl::time::now() - t0);
                throw;
            }
            solveTime = ompl::time::seconds(ompl::time::now() - t0);
            pdef->setIntermediateSolutionCallback(previous);
            if (pdef->hasExactSolution())
                if (const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath()))
                    rawPath = *path;
            return status;
        }
    };

    /** \brief Benchmark that writes the real OMPL version into the log's first line (OMPL_VERSION is empty in
        Debian's build, so the database would say "OMPL version"). */
    class VersionedBenchmark : public ot::Benchmark
    {
    public:
        using ot::Benchmark::Benchmark;

        bool saveResultsToStream(std::ostream &out) const override
        {
            std::ostringstream text;
            if (!ot::Benchmark::saveResultsToStream(text))
                return false;
            std::string s = text.str();
            const std::string first = s.substr(0, s.find('\n'));
            if (first == "OMPL version " || first == "OMPL version")
                s.replace(0, first.size(), "OMPL version " + versionString());
            out << s;
            return static_cast<bool>(out);
        }

        /** \brief Benchmark::benchmark() once per planner (in the order added), each call timed by the wall clock,
            with the results merged into this experiment as one call would have recorded them: the planners in order,
            the setup information listing every planner's properties, the total duration the sum of the calls'.
            \return the wall time of each call [s], one per planner.
            @throw std::runtime_error when a call recorded no experiment (Benchmark found no goal). */
        std::vector<double> benchmarkEachPlanner(const Request &req)
        {
            static const std::string MARK = "Properties of benchmarked planners:\n";
            const std::vector<ob::PlannerPtr> all = planners_;
            std::vector<PlannerExperiment> merged;
            std::vector<double> wall;
            std::string setupInfo;
            double total = 0.0;
            ompl::time::point start = ompl::time::now();
            for (std::size_t i = 0; i < all.size(); ++i)
            {
                planners_.assign(1, all[i]);
                const auto t0 = ompl::time::now();
                benchmark(req);
                wall.push_back(ompl::time::seconds(ompl::time::now() - t0));
                if (exp_.planners.size() != 1)
                {
                    planners_ = all;
                    throw std::runtime_error("Benchmark::benchmark() recorded no runs of planner " + all[i]->getName());
                }
                if (i == 0)
                {
                    start = exp_.startTime;
                    setupInfo = exp_.setupInfo;
                }
                else
                {
                    const std::size_t k = exp_.setupInfo.find(MARK);
                    if (k != std::string::npos)
                        setupInfo += exp_.setupInfo.substr(k + MARK.size());
                }
                total += exp_.totalDuration;
                merged.push_back(exp_.planners.front());
            }
            planners_ = all;
            exp_.planners = merged;
            exp_.startTime = start;
            exp_.totalDuration = total;
            exp_.setupInfo = setupInfo;
            return wall;
        }

        static std::string versionString()
        {
            const std::string v = OMPL_VERSION;
            if (!v.empty())
                return v;
            return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                   std::to_string(OMPL_PATCH_VERSION);
        }
    };

    struct Query
    {
        srm::Position start, goal;
        double reference{0.0};
    };

    double median(std::vector<double> v)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const std::size_t m = v.size() / 2;
        return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    }

    /** \brief A planner by name; SRM gets the road map \a rm, and may grow it when \a growGiven is set. */
    ob::PlannerPtr makePlanner(const std::string &name, const ob::SpaceInformationPtr &si, const srm::RoadMap &rm,
                               bool growGiven = false)
    {
        if (name == "SRM")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM");
            p->setReconnectRadius(2.0);  // as the exploration uses it
            p->setRoadMap(rm);
            p->setGrowGivenRoadMap(growGiven);
            return p;
        }
        if (name == "SRM-standalone")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM-standalone");
            return p;
        }
        if (name == "RRTstar")
            return std::make_shared<MeasuredPlanner<og::RRTstar>>(si);
        if (name == "RRTConnect")
            return std::make_shared<MeasuredPlanner<og::RRTConnect>>(si);
        if (name == "PRMstar")
            return std::make_shared<MeasuredPlanner<og::PRMstar>>(si);
        if (name == "LazyPRMstar")
            return std::make_shared<MeasuredPlanner<og::LazyPRMstar>>(si);
        if (name == "BITstar")
            return std::make_shared<MeasuredPlanner<og::BITstar>>(si, "kBITstar");  // OMPL's default, k-nearest BIT*
        return nullptr;
    }

    bool writeLogAtomically(const VersionedBenchmark &bench, const fs::path &path)
    {
        // Benchmark::saveResultsToFile() would, on failure, write a log with a generated name into the current
        // folder instead: write the stream ourselves, through a temporary name that DIR/*.log does not match.
        std::ostringstream log;
        if (!bench.saveResultsToStream(log))
            return false;
        try
        {
            srm::writeFileAtomically(path.string(), log.str());
        }
        catch (const std::exception &)
        {
            return false;
        }
        return true;
    }

    // ---- static problems (--static) --------------------------------------------------------------------------------

    /** \brief \a s as a column name of OMPL's benchmark database: every character but letters and digits becomes
        '_'. */
    std::string columnName(const std::string &s)
    {
        std::string out = s;
        for (char &c : out)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return out;
    }

    /** \brief Quantile \a q in [0, 1] of \a v, linear between order statistics (NaN when empty). */
    double quantile(std::vector<double> v, double q)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const double pos = q * static_cast<double>(v.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, v.size() - 1);
        return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
    }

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

    /** \brief The numbers of one summary row. */
    struct SummaryRow
    {
        double success{std::numeric_limits<double>::quiet_NaN()};
        double median{std::numeric_limits<double>::quiet_NaN()};  // [s]
        double q1{std::numeric_limits<double>::quiet_NaN()};
        double q3{std::numeric_limits<double>::quiet_NaN()};
        double length{std::numeric_limits<double>::quiet_NaN()};
        double wallPerRun{std::numeric_limits<double>::quiet_NaN()};  // [s]
        double wallRatioMedian{std::numeric_limits<double>::quiet_NaN()};
        double wallRatioMax{std::numeric_limits<double>::quiet_NaN()};
        // SRM and SRM-standalone only: median time and length relative to the reference planners'.
        double timeVsLazyPRMstar{std::numeric_limits<double>::quiet_NaN()};
        double timeVsRRTConnect{std::numeric_limits<double>::quiet_NaN()};
        double timeVsRRTstar{std::numeric_limits<double>::quiet_NaN()};
        double lengthVsLazyPRMstar{std::numeric_limits<double>::quiet_NaN()};
    };

    SummaryRow summaryRow(const ProblemSummary &summary, const std::string &planner)
    {
        SummaryRow row;
        const auto it = summary.planners.find(planner);
        if (it == summary.planners.end())
            return row;
        const PlannerStats &st = it->second;
        if (st.runs > 0)
        {
            row.success = static_cast<double>(st.solved) / static_cast<double>(st.runs);
            row.wallPerRun = st.wallSum / static_cast<double>(st.runs);
        }
        row.median = median(st.times);
        row.q1 = quantile(st.times, 0.25);
        row.q3 = quantile(st.times, 0.75);
        row.length = median(st.lengths);
        if (!st.wallRatios.empty())
        {
            row.wallRatioMedian = median(st.wallRatios);
            row.wallRatioMax = *std::max_element(st.wallRatios.begin(), st.wallRatios.end());
        }
        if (planner == "SRM" || planner == "SRM-standalone")
        {
            // Per query, this planner's median over the other's (queries where both succeeded at least once), then
            // the median over the queries: pooled medians of queries of very different lengths would compare
            // different queries when the success rates differ.
            auto ratio = [&](const std::string &other, bool length)
            {
                const auto o = summary.planners.find(other);
                if (o == summary.planners.end())
                    return std::numeric_limits<double>::quiet_NaN();
                const std::vector<double> &mine = length ? st.queryLengths : st.queryTimes;
                const std::vector<double> &theirs = length ? o->second.queryLengths : o->second.queryTimes;
                std::vector<double> ratios;
                for (std::size_t q = 0; q < mine.size() && q < theirs.size(); ++q)
                    if (std::isfinite(mine[q]) && std::isfinite(theirs[q]) && theirs[q] > 0.0)
                        ratios.push_back(mine[q] / theirs[q]);
                return median(ratios);
            };
            row.timeVsLazyPRMstar = ratio("LazyPRMstar", false);
            row.timeVsRRTConnect = ratio("RRTConnect", false);
            row.timeVsRRTstar = ratio("RRTstar", false);
            row.lengthVsLazyPRMstar = ratio("LazyPRMstar", true);
        }
        return row;
    }

    /** \brief printf-formatted \a v, or "-" when it is NaN. */
    std::string cell(const char *format, double v)
    {
        if (std::isnan(v))
            return "-";
        char buf[64];
        std::snprintf(buf, sizeof buf, format, v);
        return buf;
    }

    void printSummary(const ProblemSummary &summary, const Options &opt, const bool simplify)
    {
        std::printf("\n== %s: %s\n", summary.name.c_str(), summary.description.c_str());
        std::printf("   %zu quer%s x %u runs per planner, time limit %.3g s", summary.queries,
                    summary.queries == 1 ? "y" : "ies", summary.runs, opt.time);
        if (summary.warmedUp)
            std::printf("; SRM's road map: %zu warm-up queries (%zu solved) in %.3g s, |V| = %zu, |E| = %zu",
                        summary.warmUpQueries, summary.warmUpSolved, summary.warmUpSeconds, summary.roadMapVertices,
                        summary.roadMapEdges);
        std::printf("\n");
        std::printf("   %-15s %8s %10s %21s %9s %10s %13s %10s %10s %8s %10s\n", "planner", "success", "t med[ms]",
                    "t IQR [ms]", simplify ? "slen[m]" : "len[m]", "wall/run", "wall/t (max)", "t/LazyPRM*",
                    "t/RRTConn", "t/RRT*", "len/LazyP*");
        for (const auto &planner : opt.planners)
        {
            const SummaryRow r = summaryRow(summary, planner);
            const std::string iqr = cell("%.3g", r.q1 * 1e3) + " .. " + cell("%.3g", r.q3 * 1e3);
            const std::string wall = cell("%.3g", r.wallRatioMedian) + " (" + cell("%.3g", r.wallRatioMax) + ")";
            std::printf("   %-15s %7s%% %10s %21s %9s %8sms %13s %10s %10s %8s %10s\n", planner.c_str(),
                        cell("%.1f", r.success * 100.0).c_str(), cell("%.3g", r.median * 1e3).c_str(), iqr.c_str(),
                        cell("%.2f", r.length).c_str(), cell("%.3g", r.wallPerRun * 1e3).c_str(), wall.c_str(),
                        cell("%.3g", r.timeVsLazyPRMstar).c_str(), cell("%.3g", r.timeVsRRTConnect).c_str(),
                        cell("%.3g", r.timeVsRRTstar).c_str(), cell("%.3g", r.lengthVsLazyPRMstar).c_str());
        }
        std::printf("   Benchmark's wall time per run [ms], means: planner time (inside solve()), solve() overhead "
                    "(Benchmark's \"time\" - planner time), simplification, clear(), getPlannerData(), rest; invalid "
                    "= solved runs whose solution fails the independent check; late = runs solved only after the time "
                    "limit (+0.1 s), not counted as successes\n");
        std::printf("   %-15s %10s %10s %10s %10s %10s %10s %10s %8s %6s\n", "planner", "wall/run", "planner",
                    "solve ovh", "simplify", "clear", "plan.data", "rest", "invalid", "late");
        for (const auto &planner : opt.planners)
        {
            const auto it = summary.planners.find(planner);
            if (it == summary.planners.end() || it->second.runs == 0)
                continue;
            const PlannerStats &st = it->second;
            const double n = static_cast<double>(st.runs);
            const double rest = st.wallSum - st.benchTimeSum - st.simplifySum - st.clearSum - st.plannerDataSum;
            std::printf("   %-15s %10s %10s %10s %10s %10s %10s %10s %8zu %6zu\n", planner.c_str(),
                        cell("%.3g", st.wallSum / n * 1e3).c_str(), cell("%.3g", st.plannerSum / n * 1e3).c_str(),
                        cell("%.3g", (st.benchTimeSum - st.plannerSum) / n * 1e3).c_str(),
                        cell("%.3g", st.simplifySum / n * 1e3).c_str(), cell("%.3g", st.clearSum / n * 1e3).c_str(),
                        cell("%.3g", st.plannerDataSum / n * 1e3).c_str(), cell("%.3g", rest / n * 1e3).c_str(),
                        st.invalidSolutions, st.late);
        }
    }

    bool writeCsv(const std::string &path, const std::vector<ProblemSummary> &summaries, const Options &opt)
    {
        {
            std::ostringstream f;
            auto num = [](double v) { return std::isnan(v) ? std::string() : fmt(v); };
            f << "problem,planner,queries,runs_per_query,runs,solved,success_rate,median_time_ms,q1_time_ms,"
                 "q3_time_ms,median_simplified_length_m,wall_time_per_run_ms,wall_ratio_median,wall_ratio_max,"
                 "time_ratio_lazyprmstar,time_ratio_rrtconnect,time_ratio_rrtstar,length_ratio_lazyprmstar,"
                 "warmup_queries,warmup_solved,warmup_time_s,roadmap_vertices,roadmap_edges,time_limit_s,"
                 "mean_planner_time_ms,mean_benchmark_time_ms,mean_simplification_time_ms,mean_clear_time_ms,"
                 "mean_planner_data_time_ms,invalid_solutions,late_solutions\n";
            for (const auto &s : summaries)
                for (const auto &planner : opt.planners)
                {
                    const SummaryRow r = summaryRow(s, planner);
                    const auto it = s.planners.find(planner);
                    const std::size_t runs = it == s.planners.end() ? 0 : it->second.runs;
                    const std::size_t solved = it == s.planners.end() ? 0 : it->second.solved;
                    f << s.name << ',' << planner << ',' << s.queries << ',' << s.runs << ',' << runs << ','
                      << solved << ',' << num(r.success) << ',' << num(r.median * 1e3) << ',' << num(r.q1 * 1e3)
                      << ',' << num(r.q3 * 1e3) << ',' << num(r.length) << ',' << num(r.wallPerRun * 1e3) << ','
                      << num(r.wallRatioMedian) << ',' << num(r.wallRatioMax) << ',' << num(r.timeVsLazyPRMstar)
                      << ',' << num(r.timeVsRRTConnect) << ',' << num(r.timeVsRRTstar) << ','
                      << num(r.lengthVsLazyPRMstar) << ',';
                    if (s.warmedUp)
                        f << s.warmUpQueries << ',' << s.warmUpSolved << ',' << fmt(s.warmUpSeconds) << ','
                          << s.roadMapVertices << ',' << s.roadMapEdges;
                    else
                        f << ",,,,";
                    f << ',' << fmt(opt.time);
                    if (it != s.planners.end() && it->second.runs > 0)
                    {
                        const PlannerStats &st = it->second;
                        const double n = static_cast<double>(st.runs) / 1e3;  // means in ms
                        f << ',' << fmt(st.plannerSum / n) << ',' << fmt(st.benchTimeSum / n) << ','
                          << fmt(st.simplifySum / n) << ',' << fmt(st.clearSum / n) << ',' << fmt(st.plannerDataSum / n)
                          << ',' << st.invalidSolutions << ',' << st.late;
                    }
                    else
                        f << ",,,,,,,";
                    f << '\n';
                }
            try
            {
                srm::writeFileAtomically(path, f.str());
            }
            catch (const std::exception &)
            {
                return false;
            }
        }
        return true;
    }

    /** \brief The --static mode: every problem, query and planner through Benchmark, logs, summary, CSV. */
    int runStatic(const Options &opt, const char *argv0)
    {
        prepareOutDir(argv0, opt.out);

        // Problem names: "real" stands for the six real maps, which are skipped when their folder is absent.
        std::error_code ec;
        const bool haveReal = fs::is_directory(opt.realMapsDir, ec);
        std::vector<std::string> names;
        bool skippedReal = false;
        auto add = [&](const std::string &n)
        {
            if (std::find(names.begin(), names.end(), n) == names.end())
                names.push_back(n);
        };
        const auto realNames = ev::realMapNames();
        for (const auto &p : opt.problems)
        {
            const bool real = p == "real" || std::find(realNames.begin(), realNames.end(), p) != realNames.end();
            if (real && !haveReal)
            {
                skippedReal = true;
                continue;
            }
            if (p == "real")
                for (const auto &n : realNames)
                    add(n);
            else
                add(p);
        }
        if (skippedReal)
            std::printf("real maps skipped: no folder %s (see --real-maps)\n", opt.realMapsDir.c_str());
        if (names.empty())
        {
            std::fprintf(stderr, "%s: no static problem to run\n", argv0);
            return 1;
        }

        const bool wantSRM = std::find(opt.planners.begin(), opt.planners.end(), "SRM") != opt.planners.end();
        std::printf("ompl::tools::Benchmark on static problems (first solution: cost threshold +inf): %.3g s, %.0f MB "
                    "per run, seed %u; OMPL %s; logs in %s\n",
                    opt.time, opt.memory, opt.seed, VersionedBenchmark::versionString().c_str(), opt.out.c_str());
        std::printf("per experiment: success, median planner time [ms] and median %s length [m] per planner\n",
                    opt.simplify ? "simplified" : "solution");
        std::fflush(stdout);

        // All problems and road maps first: the warm-ups then see the same sequence of RNG seeds in every run of the
        // program (time-limited planners before them would draw a varying number of seeds).
        struct Prepared
        {
            ev::PlanningProblem problem;
            ProblemSummary summary;
            srm::RoadMap roadMap;
        };
        std::vector<Prepared> prepared;
        for (const auto &name : names)
        {
            const bool isReal = std::find(realNames.begin(), realNames.end(), name) != realNames.end();
            ev::PlanningProblemOptions popt;
            popt.seed = opt.seed;
            popt.minDistance = opt.minDistance;
            popt.robotRadius = opt.robotRadius;
            popt.realMapsDir = opt.realMapsDir;
            popt.warmUpQueries = wantSRM ? opt.warmUp : 0;
            if (opt.queriesGiven)
                popt.queries = static_cast<std::size_t>(opt.queries);
            else if (name == "circles")
                popt.queries = STATIC_CIRCLES_QUERIES;
            else
                popt.queries = static_cast<std::size_t>(isReal ? STATIC_REAL_QUERIES : STATIC_MAP_QUERIES);

            const auto tBuild = ompl::time::now();
            ev::PlanningProblem problem;
            try
            {
                problem = ev::makePlanningProblem(name, popt);
            }
            catch (const std::exception &e)
            {
                fail(argv0, e.what(), 1);
            }
            const double buildSeconds = ompl::time::seconds(ompl::time::now() - tBuild);

            ProblemSummary summary;
            summary.name = name;
            summary.description = problem.description;
            summary.queries = problem.queries.size();
            summary.runs = opt.runsGiven           ? opt.runs
                           : name == "grid_walls" ? STATIC_GRID_WALLS_RUNS
                           : isReal               ? STATIC_REAL_RUNS
                                                  : STATIC_DEFAULT_RUNS;

            const ob::SpaceInformationPtr si = problem.ss->getSpaceInformation();
            auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
            objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));  // first solution
            problem.ss->setOptimizationObjective(objective);

            // SRM's road map: SRM-standalone over the warm-up queries, clearQuery() between them.
            srm::RoadMap roadMap;
            if (wantSRM)
            {
                ev::RoadMapWarmUp warm = ev::warmUpRoadMap(problem, opt.time);
                summary.warmedUp = true;
                summary.warmUpQueries = warm.queries;
                summary.warmUpSolved = warm.solved;
                summary.warmUpSeconds = warm.seconds;
                summary.roadMapVertices = warm.roadMap.vertexCount();
                summary.roadMapEdges = warm.roadMap.edgeCount();
                roadMap = std::move(warm.roadMap);
            }
            std::printf("%s (built in %.2f s): %zu queries x %u runs", name.c_str(), buildSeconds,
                        summary.queries, summary.runs);
            if (summary.warmedUp)
                std::printf(", road map |V| = %zu from %zu warm-up queries (%zu solved) in %.3g s",
                            summary.roadMapVertices, summary.warmUpQueries, summary.warmUpSolved,
                            summary.warmUpSeconds);
            std::printf("\n");
            std::fflush(stdout);
            prepared.push_back(Prepared{std::move(problem), std::move(summary), std::move(roadMap)});
        }

        std::vector<ProblemSummary> summaries;
        int written = 0, failedLogs = 0;
        for (Prepared &prep : prepared)
        {
            ev::PlanningProblem &problem = prep.problem;
            ProblemSummary &summary = prep.summary;
            const srm::RoadMap &roadMap = prep.roadMap;
            const std::string &name = summary.name;
            const ob::SpaceInformationPtr si = problem.ss->getSpaceInformation();
            std::printf("\n%s\n", name.c_str());
            for (std::size_t qi = 0; qi < problem.queries.size(); ++qi)
            {
                const ev::PlanningQuery &q = problem.queries[qi];
                ev::setQuery(problem, q);
                const std::string expName = name + "_q" + std::to_string(qi + 1) + "_first";

                VersionedBenchmark bench(*problem.ss, expName);
                std::vector<ob::PlannerPtr> planners;
                for (const auto &p : opt.planners)
                {
                    planners.push_back(makePlanner(p, si, roadMap, /*growGiven=*/true));
                    bench.addPlanner(planners.back());
                }
                bench.addExperimentParameter("problem", "TEXT", name);
                bench.addExperimentParameter("query_index", "INTEGER", std::to_string(qi + 1));
                bench.addExperimentParameter("objective_mode", "TEXT", "first");
                bench.addExperimentParameter("cost_threshold", "REAL", "inf");
                bench.addExperimentParameter("seed", "INTEGER", std::to_string(opt.seed));
                bench.addExperimentParameter("start_x", "REAL", fmt(q.start.x()));
                bench.addExperimentParameter("start_y", "REAL", fmt(q.start.y()));
                bench.addExperimentParameter("goal_x", "REAL", fmt(q.goal.x()));
                bench.addExperimentParameter("goal_y", "REAL", fmt(q.goal.y()));
                bench.addExperimentParameter("straight_line_distance", "REAL", fmt((q.goal - q.start).norm()));
                if (!std::isnan(q.referenceLength))
                    bench.addExperimentParameter("reference_length", "REAL", fmt(q.referenceLength));
                bench.addExperimentParameter("robot_radius", "REAL", fmt(problem.robotRadius));
                if (summary.warmedUp)
                {
                    bench.addExperimentParameter("warmup_queries", "INTEGER", std::to_string(summary.warmUpQueries));
                    bench.addExperimentParameter("warmup_solved", "INTEGER", std::to_string(summary.warmUpSolved));
                    bench.addExperimentParameter("warmup_time", "REAL", fmt(summary.warmUpSeconds));
                    bench.addExperimentParameter("roadmap_vertices", "INTEGER",
                                                 std::to_string(summary.roadMapVertices));
                    bench.addExperimentParameter("roadmap_edges", "INTEGER", std::to_string(summary.roadMapEdges));
                }

                // The post-run event's own time (path checks) is measured, to leave it out of Benchmark's wall time.
                std::map<const ob::Planner *, double> postRunSeconds;
                bench.setPostRunEvent(
                    [&](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
                    {
                        const auto t0 = ompl::time::now();
                        const auto *m = dynamic_cast<const Measured *>(planner.get());
                        if (m != nullptr)
                        {
                            run["planner time REAL"] = fmt(m->solveTime);
                            run["clear time REAL"] = fmt(m->clearTime);
                            run["planner data time REAL"] = fmt(m->plannerDataTime);
                            if (m->rawPath)
                            {
                                run["raw solution invalid samples INTEGER"] =
                                    std::to_string(problem.countInvalidSamples(*m->rawPath));
                                run["first solution time REAL"] = fmt(m->firstTime ? *m->firstTime : m->solveTime);
                                run["first solution length REAL"] =
                                    fmt(m->firstCost ? *m->firstCost : m->rawPath->length());
                            }
                        }
                        if (problem.ss->haveExactSolutionPath())
                            run["solution invalid samples INTEGER"] =
                                std::to_string(problem.countInvalidSamples(problem.ss->getSolutionPath()));
                        postRunSeconds[planner.get()] += ompl::time::seconds(ompl::time::now() - t0);
                    });

                ot::Benchmark::Request req(opt.time, opt.memory, summary.runs);
                req.displayProgress = false;
                req.saveConsoleOutput = false;  // would write ompl_<host>_<date>.console into the current folder
                req.simplify = opt.simplify;
                std::vector<double> wall;
                try
                {
                    wall = bench.benchmarkEachPlanner(req);
                }
                catch (const std::exception &e)
                {
                    fail(argv0, expName + ": " + e.what(), 1);
                }

                // Per planner: the numbers for the summary, the wall time per run and its ratio to the planner time.
                const auto &exp = bench.getRecordedExperimentData();
                std::printf("  %-26s |", expName.c_str());
                for (std::size_t pi = 0; pi < opt.planners.size() && pi < exp.planners.size(); ++pi)
                {
                    const std::string &pname = opt.planners[pi];
                    const auto &pe = exp.planners[pi];
                    PlannerStats &st = summary.planners[pname];
                    double plannerSum = 0.0;
                    std::size_t solved = 0;
                    std::vector<double> times, lengths;
                    auto value = [](const ot::Benchmark::RunProperties &r, const char *key)
                    {
                        const auto it = r.find(key);
                        return it != r.end() && !it->second.empty() ? std::stod(it->second) : 0.0;
                    };
                    for (const auto &r : pe.runs)
                    {
                        const double pt = value(r, "planner time REAL");
                        plannerSum += pt;
                        st.benchTimeSum += value(r, "time REAL");
                        st.simplifySum += value(r, "simplification time REAL");
                        st.clearSum += value(r, "clear time REAL");
                        st.plannerDataSum += value(r, "planner data time REAL");
                        st.invalidSolutions += value(r, "solution invalid samples INTEGER") > 0.0 ? 1 : 0;
                        const auto sv = r.find("solved BOOLEAN");
                        if (sv == r.end() || sv->second != "1")
                            continue;
                        if (pt > opt.time + TERMINATION_CHECK_PERIOD)
                        {
                            ++st.late;  // solved, but after the time limit
                            continue;
                        }
                        ++solved;
                        times.push_back(pt);
                        const auto l =
                            r.find(opt.simplify ? "simplified solution length REAL" : "solution length REAL");
                        if (l != r.end())
                            lengths.push_back(std::stod(l->second));
                    }
                    const std::size_t n = pe.runs.size();
                    const auto postIt = postRunSeconds.find(planners[pi].get());
                    const double post = postIt != postRunSeconds.end() ? postIt->second : 0.0;
                    const double wallRun = n > 0 ? std::max(0.0, wall[pi] - post) / static_cast<double>(n) : 0.0;
                    const double meanPlanner = n > 0 ? plannerSum / static_cast<double>(n) : 0.0;
                    const double ratio = meanPlanner > 0.0 ? wallRun / meanPlanner
                                                           : std::numeric_limits<double>::quiet_NaN();
                    const std::string col = columnName(pname);
                    bench.addExperimentParameter("wall_time_per_run_" + col, "REAL", fmt(wallRun));
                    bench.addExperimentParameter("post_run_time_per_run_" + col, "REAL",
                                                 fmt(n > 0 ? post / static_cast<double>(n) : 0.0));
                    if (!std::isnan(ratio))
                        bench.addExperimentParameter("wall_time_ratio_" + col, "REAL", fmt(ratio));

                    st.runs += n;
                    st.solved += solved;
                    st.queryTimes.push_back(median(times));
                    st.queryLengths.push_back(median(lengths));
                    st.times.insert(st.times.end(), times.begin(), times.end());
                    st.lengths.insert(st.lengths.end(), lengths.begin(), lengths.end());
                    if (!std::isnan(ratio))
                        st.wallRatios.push_back(ratio);
                    st.wallSum += wallRun * static_cast<double>(n);
                    st.plannerSum += plannerSum;
                    std::printf(" %s %zu/%zu %sms %sm |", pname.c_str(), solved, n,
                                cell("%.3g", median(times) * 1e3).c_str(), cell("%.1f", median(lengths)).c_str());
                }
                std::printf("\n");
                std::fflush(stdout);

                const fs::path logPath = fs::path(opt.out) / (expName + ".log");
                if (writeLogAtomically(bench, logPath))
                    ++written;
                else
                {
                    ++failedLogs;
                    std::fprintf(stderr, "%s: cannot write %s\n", argv0, logPath.c_str());
                }
            }
            summaries.push_back(summary);
        }

        std::printf("\n==== Summary per problem, over its queries and runs. success = exact solutions within the time "
                    "limit; t = \"planner time\" (inside solve()) of the successful runs: median and interquartile "
                    "range; slen = median simplified solution length; wall/run = Benchmark's wall time per run "
                    "(wall clock around Benchmark::benchmark() / runs, without the post-run event); wall/t = wall/run "
                    "/ mean planner time, median (max) over the queries; t/X and len/X (SRM, SRM-standalone) = median "
                    "over the queries of the ratio of the query's medians, queries where both succeeded\n");
        for (const auto &s : summaries)
            printSummary(s, opt, opt.simplify);
        std::printf("\n%d log(s) written to %s\n", written, opt.out.c_str());

        int rc = 0;
        if (!opt.csv.empty())
        {
            if (writeCsv(opt.csv, summaries, opt))
                std::printf("summary written to %s\n", opt.csv.c_str());
            else
            {
                std::fprintf(stderr, "%s: cannot write %s\n", argv0, opt.csv.c_str());
                rc = 1;
            }
        }
        if (failedLogs > 0)
        {
            std::fprintf(stderr, "%s: %d log(s) could not be written\n", argv0, failedLogs);
            rc = 1;
        }
        return rc;
    }
}  // namespace

int main(int argc, char **argv)
{
    const Options opt = parseOptions(argc, argv);
    if (opt.staticMode)
    {
        ompl::msg::setLogLevel(opt.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(opt.seed);
        return runStatic(opt, argv[0]);
    }
    prepareOutDir(argv[0], opt.out);

    ompl::msg::setLogLevel(opt.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(opt.seed);

    std::vector<std::pair<std::string, double>> modes;  // (suffix, cost threshold factor; inf = first solution)
    if (opt.objective == "first" || opt.objective == "both")
        modes.emplace_back("first", std::numeric_limits<double>::infinity());
    if (opt.objective == "anytime" || opt.objective == "both")
        modes.emplace_back("anytime", opt.threshold);

    std::printf("ompl::tools::Benchmark on the partial maps at tour fraction %.2f: %d queries per map, %u runs, %.3g s, "
                "%.0f MB per run; OMPL %s; logs in %s\n",
                opt.fraction, opt.queries, opt.runs, opt.time, opt.memory, VersionedBenchmark::versionString().c_str(),
                opt.out.c_str());
    std::printf("time = median Benchmark time [ms] (first: to the first solution; anytime: to the threshold or the "
                "limit), len = median solution length [m] (raw), ref = grid reference length [m]\n\n");

    int written = 0, failedLogs = 0;
    for (std::size_t mi = 0; mi < opt.maps.size(); ++mi)
    {
        const std::string &mapName = opt.maps[mi];
        const auto rendered = ev::renderEmbeddedMap(mapName, 0.05);
        const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        const ev::ScriptedTour tour(world);
        ev::TourRecorderOptions recorderOptions;
        recorderOptions.roadMap = ev::ExplorationOptions().roadMap;  // as the exploration grows it
        recorderOptions.roadMap.bridgeRadius = opt.bridgeRadius;
        recorderOptions.robotRadius = opt.robotRadius;
        recorderOptions.growthMargin = opt.growthMargin;
        ev::TourRecorder recorder(world, tour, recorderOptions);
        recorder.runTo(opt.fraction);
        const auto gridMap = srm::planners::GridMap::view(recorder.grid(), recorder.field());
        // The Unchecked edges the partial map decides are settled, as the exploration does before each decision.
        srm::RoadMap rm = recorder.roadMap();
        auto probe = srm::planners::makeGridSetup(gridMap, opt.robotRadius);
        srm::planners::settleKnownEdges(rm, recorder.grid(), *probe->getSpaceInformation());

        // Queries: pairs of distinct road-map vertices, valid states, at least minDistance apart, with a grid path.
        std::vector<Query> queries;
        {
            const auto si = probe->getSpaceInformation();
            const auto checker =
                std::dynamic_pointer_cast<srm::planners::GridValidityChecker>(si->getStateValidityChecker());
            ompl::RNG rng(opt.seed * 7919u + 13u + static_cast<unsigned int>(mi));
            const int nv = static_cast<int>(rm.vertexCount());
            for (int attempt = 0; nv >= 2 && checker && static_cast<int>(queries.size()) < opt.queries &&
                                  attempt < 200 * opt.queries;
                 ++attempt)
            {
                const auto a = rm.vertex(static_cast<std::size_t>(rng.uniformInt(0, nv - 1))).position;
                const auto b = rm.vertex(static_cast<std::size_t>(rng.uniformInt(0, nv - 1))).position;
                if ((a - b).norm() < std::max(opt.minDistance, 1e-6))
                    continue;
                if (!checker->isValidPosition(a) || !checker->isValidPosition(b))
                    continue;
                const auto ref = ev::gridReferenceLength(*checker, a, b);
                if (!ref)
                    continue;
                queries.push_back({a, b, *ref});
            }
        }
        if (static_cast<int>(queries.size()) < opt.queries)
            std::fprintf(stderr, "%s: found only %zu of %d queries (road map of %zu vertices)\n", mapName.c_str(),
                         queries.size(), opt.queries, rm.vertexCount());

        for (std::size_t qi = 0; qi < queries.size(); ++qi)
        {
            const Query &q = queries[qi];
            for (const auto &[modeName, factor] : modes)
            {
                const std::string expName = mapName + "_q" + std::to_string(qi + 1) + "_" + modeName;
                const bool first = std::isinf(factor);
                const double threshold = first ? std::numeric_limits<double>::infinity() : factor * q.reference;

                auto ss = srm::planners::makeGridSetup(gridMap, opt.robotRadius);
                const auto si = ss->getSpaceInformation();
                const auto space = ss->getStateSpace();
                ss->setStartAndGoalStates(srm::planners::toState(space, q.start), srm::planners::toState(space, q.goal));
                auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
                objective->setCostThreshold(ob::Cost(threshold));  // 0 is never satisfied by a positive length
                ss->setOptimizationObjective(objective);
                ss->setup();

                VersionedBenchmark bench(*ss, expName);
                for (const auto &p : opt.planners)
                    bench.addPlanner(makePlanner(p, si, rm));
                bench.addExperimentParameter("map", "TEXT", mapName);
                bench.addExperimentParameter("query_index", "INTEGER", std::to_string(qi + 1));
                bench.addExperimentParameter("objective_mode", "TEXT", modeName);
                bench.addExperimentParameter("tour_fraction", "REAL", fmt(opt.fraction));
                bench.addExperimentParameter("reference_length", "REAL", fmt(q.reference));
                bench.addExperimentParameter("cost_threshold", "REAL", first ? "inf" : fmt(threshold));
                bench.addExperimentParameter("start_x", "REAL", fmt(q.start.x()));
                bench.addExperimentParameter("start_y", "REAL", fmt(q.start.y()));
                bench.addExperimentParameter("goal_x", "REAL", fmt(q.goal.x()));
                bench.addExperimentParameter("goal_y", "REAL", fmt(q.goal.y()));
                bench.addExperimentParameter("roadmap_vertices", "INTEGER", std::to_string(rm.vertexCount()));
                bench.addExperimentParameter("robot_radius", "REAL", fmt(opt.robotRadius));

                const double tolerance = srm::planners::gridCheckerTolerance(rendered.map.geometry.resolution);
                bench.setPostRunEvent(
                    [&, first, threshold, tolerance](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
                    {
                        const auto *m = dynamic_cast<const Measured *>(planner.get());
                        if (m != nullptr)
                        {
                            run["planner time REAL"] = fmt(m->solveTime);
                            if (m->rawPath)
                            {
                                const double rawLength = m->rawPath->length();
                                run["raw solution invalid samples INTEGER"] = std::to_string(
                                    srm::planners::countInvalidPathSamples(*m->rawPath, rendered.map,
                                                                           opt.robotRadius, tolerance));
                                if (!first)
                                    run["reached threshold BOOLEAN"] = rawLength <= threshold ? "1" : "0";
                                if (m->firstTime)
                                {
                                    run["first solution time REAL"] = fmt(*m->firstTime);
                                    run["first solution length REAL"] = fmt(*m->firstCost);
                                }
                                else if (!planner->getSpecs().optimizingPaths || first)
                                {
                                    // The planner returned at its first solution.
                                    run["first solution time REAL"] = fmt(m->solveTime);
                                    run["first solution length REAL"] = fmt(rawLength);
                                }
                            }
                            else if (!first)
                                run["reached threshold BOOLEAN"] = "0";
                        }
                        if (ss->haveExactSolutionPath())
                            run["solution invalid samples INTEGER"] = std::to_string(
                                srm::planners::countInvalidPathSamples(ss->getSolutionPath(), rendered.map,
                                                                       opt.robotRadius, tolerance));
                    });

                ot::Benchmark::Request req(opt.time, opt.memory, opt.runs);
                req.displayProgress = false;
                req.saveConsoleOutput = false;  // would write ompl_<host>_<date>.console into the current folder
                req.simplify = opt.simplify;
                bench.benchmark(req);

                const fs::path logPath = fs::path(opt.out) / (expName + ".log");
                if (writeLogAtomically(bench, logPath))
                    ++written;
                else
                {
                    ++failedLogs;
                    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], logPath.c_str());
                }

                // One line per experiment: solved runs, median time and raw length per planner.
                std::printf("%-18s ref %5.1f m |", expName.c_str(), q.reference);
                for (const auto &pe : bench.getRecordedExperimentData().planners)
                {
                    std::vector<double> times, lengths;
                    int solved = 0;
                    for (const auto &r : pe.runs)
                    {
                        const auto t = r.find("time REAL");
                        if (t != r.end())
                            times.push_back(std::stod(t->second) * 1e3);
                        const auto s = r.find("solved BOOLEAN");
                        if (s != r.end() && s->second == "1")
                        {
                            ++solved;
                            const auto l = r.find("solution length REAL");
                            if (l != r.end())
                                lengths.push_back(std::stod(l->second));
                        }
                    }
                    std::string name = pe.name;
                    if (name.rfind("geometric_", 0) == 0)
                        name = name.substr(10);
                    std::printf(" %s %d/%zu %.3gms %.1fm |", name.c_str(), solved, pe.runs.size(), median(times),
                                median(lengths));
                }
                std::printf("\n");
                std::fflush(stdout);
            }
        }
    }
    std::printf("\n%d log(s) written to %s\n", written, opt.out.c_str());
    if (failedLogs > 0)
    {
        std::fprintf(stderr, "%s: %d log(s) could not be written\n", argv[0], failedLogs);
        return 1;
    }
    if (written == 0)
    {
        std::fprintf(stderr, "%s: no experiment was run (no query found)\n", argv[0]);
        return 1;
    }
    return 0;
}
