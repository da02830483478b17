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
// progress (every 50 ms) exists only for runs that last that long. Experiment properties: map, query, mode, tour
// fraction, reference length, cost threshold, start and goal.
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
//
// The program's parts: OmplBenchmark.h (options, shared declarations), OmplBenchmarkPlanners.cpp (the measured
// planners, the Benchmark subclass, logs), OmplBenchmarkExploration.cpp (the default mode), OmplBenchmarkStatic.cpp and
// OmplBenchmarkSummary.cpp (--static); this file: the command line (CLI11) and main().

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/detail/Format.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/PlanningProblems.h"

#include "CliChecks.h"
#include "OmplBenchmark.h"

namespace ev = srm::evaluation;

namespace srm::benchmarks::omplbench
{
    namespace
    {
        using srm::detail::joinNames;

        /** \brief CLI11 check of a planner name: one of ALL_PLANNERS. */
        const CLI::Validator plannerName(
            [](std::string &p)
            {
                if (std::find(ALL_PLANNERS.begin(), ALL_PLANNERS.end(), p) != ALL_PLANNERS.end())
                    return std::string();
                return "unknown planner '" + p + "' (known: " + joinNames(ALL_PLANNERS) + ")";
            },
            "PLANNER");

        /** \brief CLI11 check of a static problem name: a built-in problem, "real" or one real map's file stem. */
        const CLI::Validator problemName(
            [](std::string &p)
            {
                if (p == "real" || ev::isPlanningProblemName(p))
                    return std::string();
                std::string known;
                for (const auto &n : ev::builtInProblemNames())
                    known += n + ", ";
                known += "real";
                for (const auto &n : ev::realMapNames())
                    known += ", " + n;
                return "unknown problem '" + p + "' (known: " + known + ")";
            },
            "PROBLEM");
    }  // namespace

    std::optional<int> parseOptions(int argc, char **argv, Options &opt)
    {
        const std::string staticGroup = "Static problems (--static or --problems; --maps, --fraction, --objective, "
                                        "--threshold and --bridge do not apply)";
        CLI::App app{"SRM against OMPL's planners with ompl::tools::Benchmark: one OMPL benchmark log per experiment "
                     "(ompl_benchmark_statistics, Planner Arena). Default: queries on the exploration snapshots of the "
                     "embedded maps, a first-solution and an anytime experiment each; --static: the seeded static "
                     "problems, first solution only."};
        app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // the last value counts
        app.footer(
            "Static problems: one first-solution experiment (cost threshold +inf) per problem and query; SRM answers "
            "on a road map that SRM-standalone built beforehand over warm-up queries (clearQuery() between them), "
            "which it may grow; a summary table per problem at the end.\n"
            "  grid_walls  10 m grid, 4 one-cell walls with one-cell gaps, point robot, one left-to-right query\n"
            "  circles     [0,10]^2 with 30 random circles, point robot\n"
            "  map1..map4  embedded maps, fully known, robot radius 0.2 m\n"
            "  real        the six maps of --real-maps (skipped when the folder is absent), or one of them by its file "
            "stem: aws_small_house, willow-full-0.05, Freiburg79_scan, lab_intel, lab_a_scan, office_d\n"
            "--runs defaults there to " + std::to_string(STATIC_GRID_WALLS_RUNS) + " for grid_walls, " +
            std::to_string(STATIC_REAL_RUNS) + " for the real maps and " + std::to_string(STATIC_DEFAULT_RUNS) +
            " otherwise; --queries to " + std::to_string(STATIC_CIRCLES_QUERIES) + " for circles, " +
            std::to_string(STATIC_MAP_QUERIES) + " for map1..map4 and " + std::to_string(STATIC_REAL_QUERIES) +
            " for each real map (grid_walls has one).");

        // Both modes.
        const std::string both = "Both modes";
        app.add_option("--queries", opt.queries, "Queries per map (per static problem: see below)")
            ->transform(integerIn(1, 10000))
            ->capture_default_str()
            ->group(both);
        app.add_option("--runs", opt.runs, "Runs per planner and experiment (static problems: see below)")
            ->transform(integerIn(1, 100000))
            ->capture_default_str()
            ->group(both);
        app.add_option("--time", opt.time, "Time limit per run [s]")
            ->transform(finiteNumber(0.0, std::numeric_limits<double>::infinity(), true))
            ->capture_default_str()
            ->group(both);
        app.add_option("--memory", opt.memory, "Memory limit per run [MB]")
            ->transform(finiteNumber(0.0, std::numeric_limits<double>::infinity(), true))
            ->capture_default_str()
            ->group(both);
        app.add_option("--min-distance", opt.minDistance, "Minimum start-goal distance [m]")
            ->transform(finiteNumber(0.0))
            ->capture_default_str()
            ->group(both);
        app.add_option("--planners", opt.planners, "Planners, a subset of " + joinNames(ALL_PLANNERS))
            ->delimiter(',')
            ->check(plannerName)
            ->capture_default_str()
            ->group(both);
        app.add_option("--seed", opt.seed, "Seed of OMPL's RNG and of the query choice")
            ->transform(integerIn(1, 4294967295ULL))
            ->capture_default_str()
            ->group(both);
        bool noSimplify = false;
        app.add_flag("--no-simplify", noSimplify, "Do not simplify solutions (Benchmark::Request::simplify)")
            ->group(both);
        app.add_option("--out", opt.out, "Folder of the .log files, created when missing")
            ->check(nonEmpty)
            ->capture_default_str()
            ->group(both);
        app.add_flag("--verbose", opt.verbose, "OMPL's INFO messages outside the runs")->group(both);

        // Exploration snapshots (the default mode).
        const std::string exploration = "Exploration snapshots (the default mode)";
        app.add_option("--maps", opt.maps, "Embedded maps")
            ->delimiter(',')
            ->check(embeddedMap)
            ->capture_default_str()
            ->group(exploration);
        app.add_option("--fraction", opt.fraction, "Tour fraction of the partial map and road map")
            ->transform(finiteNumber(0.0, 1.0, true, false))
            ->capture_default_str()
            ->group(exploration);
        app.add_option("--objective", opt.objective,
                       "first: cost threshold +inf (first solution); anytime: --threshold x the reference length; "
                       "both: one experiment of each per query")
            ->check(CLI::IsMember({"first", "anytime", "both"}))
            ->capture_default_str()
            ->group(exploration);
        app.add_option("--threshold", opt.threshold,
                       "Anytime cost threshold as a multiple of the grid reference length; 0 = never satisfied, the "
                       "planners use the whole time")
            ->transform(finiteNumber(0.0))
            ->capture_default_str()
            ->group(exploration);
        app.add_option("--bridge", opt.bridgeRadius, "Road-map bridge radius during the exploration [m]")
            ->transform(finiteNumber(0.0))
            ->capture_default_str()
            ->group(exploration);

        // Static problems.
        app.add_flag("--static", opt.staticMode, "Run the static problems (the default list of --problems)")
            ->group(staticGroup);
        app.add_option("--problems", opt.problems, "Static problems; implies --static")
            ->delimiter(',')
            ->check(problemName)
            ->capture_default_str()
            ->group(staticGroup);
        app.add_option("--warmup", opt.warmUp, "Warm-up queries of SRM's road map")
            ->transform(integerIn(0, 10000))
            ->capture_default_str()
            ->group(staticGroup);
        app.add_option("--real-maps", opt.realMapsDir, "Folder of the real maps")
            ->check(nonEmpty)
            ->capture_default_str()
            ->group(staticGroup);
        app.add_option("--csv", opt.csv,
                       "One row per problem and planner with the summary's numbers (written through a temporary "
                       "file, then renamed)")
            ->group(staticGroup);

        try
        {
            app.parse(argc, argv);
        }
        catch (const CLI::ParseError &e)
        {
            return app.exit(e) == 0 ? 0 : 2;
        }

        const char *argv0 = argv[0];
        opt.simplify = !noSimplify;
        opt.queriesGiven = app.count("--queries") > 0;
        opt.runsGiven = app.count("--runs") > 0;
        opt.staticMode = opt.staticMode || app.count("--problems") > 0;
        if (opt.maps.empty())
            fail(argv0, "--maps needs at least one map");
        if (opt.planners.empty())
            fail(argv0, "--planners needs at least one planner");
        if (opt.staticMode && opt.problems.empty())
            fail(argv0, "--problems needs at least one problem");
        // Options of one mode given in the other.
        if (opt.staticMode)
            for (const char *o : {"--maps", "--fraction", "--objective", "--threshold", "--bridge"})
                if (app.count(o) > 0)
                    fail(argv0, std::string(o) + " applies to the exploration snapshots, not to --static");
        if (!opt.staticMode)
            for (const char *o : {"--warmup", "--real-maps", "--csv"})
                if (app.count(o) > 0)
                    fail(argv0, std::string(o) + " needs --static (or --problems)");
        return std::nullopt;
    }
}  // namespace srm::benchmarks::omplbench

int main(int argc, char **argv)
{
    using namespace srm::benchmarks::omplbench;
    Options opt;
    if (const std::optional<int> rc = parseOptions(argc, argv, opt))
        return *rc;
    if (opt.staticMode)
    {
        ompl::msg::setLogLevel(opt.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(opt.seed);
        return runStatic(opt, argv[0]);
    }
    return runExploration(opt, argv[0]);
}
