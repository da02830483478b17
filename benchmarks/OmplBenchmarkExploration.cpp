/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm_ompl_benchmark, default mode: per test map, the partial map and road map at a tour fraction (TourRecorder, the
// road map's Unchecked edges settled on the snapshot), queries between road-map vertices that a grid search proves
// solvable, and per query and objective mode one Benchmark experiment with every planner.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/PlanningProblems.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

#include "OmplBenchmark.h"

namespace ob = ompl::base;
namespace ot = ompl::tools;
namespace ev = srm::evaluation;
namespace fs = std::filesystem;

namespace srm::benchmarks::omplbench
{
    namespace
    {
        struct Query
        {
            srm::Position start, goal;
            double reference{0.0};
        };
    }  // namespace

    int runExploration(const Options &opt, const char *argv0)
    {
        prepareOutDir(argv0, opt.out);

        ompl::msg::setLogLevel(opt.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(opt.seed);

        std::vector<std::pair<std::string, double>> modes;  // (suffix, cost threshold factor; inf = first solution)
        if (opt.objective == "first" || opt.objective == "both")
            modes.emplace_back("first", std::numeric_limits<double>::infinity());
        if (opt.objective == "anytime" || opt.objective == "both")
            modes.emplace_back("anytime", opt.threshold);

        std::printf("ompl::tools::Benchmark on the partial maps at tour fraction %.2f: %d queries per map, %u runs, "
                    "%.3g s, %.0f MB per run; OMPL %s; logs in %s\n",
                    opt.fraction, opt.queries, opt.runs, opt.time, opt.memory,
                    VersionedBenchmark::versionString().c_str(), opt.out.c_str());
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
                    ss->setStartAndGoalStates(srm::planners::toState(space, q.start),
                                              srm::planners::toState(space, q.goal));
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
                        [&, first, threshold, tolerance](const ob::PlannerPtr &planner,
                                                         ot::Benchmark::RunProperties &run)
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
                        std::fprintf(stderr, "%s: cannot write %s\n", argv0, logPath.c_str());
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
            std::fprintf(stderr, "%s: %d log(s) could not be written\n", argv0, failedLogs);
            return 1;
        }
        if (written == 0)
        {
            std::fprintf(stderr, "%s: no experiment was run (no query found)\n", argv0);
            return 1;
        }
        return 0;
    }
}  // namespace srm::benchmarks::omplbench
