/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm_ompl_benchmark --static: the seeded problems of srm::evaluation::makePlanningProblem(), SRM's road map warmed up
// per problem, one first-solution experiment per problem and query with each planner benchmarked apart, the logs, the
// summary and the CSV.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Time.h>

#include "srm/evaluation/PlanningProblems.h"

#include "OmplBenchmark.h"

namespace ob = ompl::base;
namespace ot = ompl::tools;
namespace ev = srm::evaluation;
namespace fs = std::filesystem;

namespace srm::benchmarks::omplbench
{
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
}  // namespace srm::benchmarks::omplbench
