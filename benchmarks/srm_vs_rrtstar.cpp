/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Side-by-side run of the paper's planner comparison (Sec. V, Table I): on snapshots of each test map, partly
// explored along the fixed scripted tour (ScriptedTour + TourRecorder), SRM answers queries on the road map built
// during that exploration, and RRT* plans the same queries on the same partial map (unknown cells free, the same
// validity checker and motion validator, the same robot). The road map grows with the exploration's parameters
// (ExplorationOptions::roadMap: Alg. 1 with bridging and neighbour edges), and its Unchecked edges are settled on
// the snapshot (planners::settleKnownEdges()) before the queries, as the exploration does before each decision.
//
// A query is a pair of road-map vertices that are valid states, at least 3 m apart, that RRT* solves within its time
// limit. SRM's failures on them are counted (the 'solved' column), not replaced by other queries.
//
// Per query: SRM's query time (connect start and goal, A*, lazy edge checks) and RRT*'s time to its first solution,
// each the median of --runs runs (default 5; SRM cleared back to the exploration's road map before each), measured
// alternately in one run; SRM's path length raw and after OMPL's PathSimplifier::simplifyMax(), and RRT*'s
// length after a full 1 s run. Printed: medians and interquartile ranges over the queries, and the per-query ratios.
//
//   build/bin/srm_vs_rrtstar [--queries N] [--runs N] [--fraction F] [--seed S] [--maps map1,map2,...] [--bridge R]
//                            [--neighbours R] [--no-settle] [--csv FILE]
//
// --bridge R: the road map's RoadMapParams::bridgeRadius during the exploration [m] (default 2; 0 = no bridging).
// --neighbours R: its RoadMapParams::neighbourRadius [m] (default 2.5; 0 = none; 0 with --bridge 0 = Alg. 1 exactly,
// a tree that lazy deletions split for good). --no-settle: query the road map as grown, all edges through unknown
// space left to lazy validation (the paper's rule).

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "CliChecks.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ev = srm::evaluation;

namespace
{
    struct Options
    {
        int queries{20};
        double fraction{0.5};
        unsigned int seed{1};
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::string csv;
        double robotRadius{0.2};
        double rrtTime{1.0};
        srm::RoadMapParams roadMap{ev::ExplorationOptions().roadMap};
        bool settle{true};
        double growthMargin{0.1};
        int runs{5};
    };

    struct Stats
    {
        double median, q1, q3;
    };

    Stats stats(std::vector<double> v)
    {
        if (v.empty())
            return {0.0, 0.0, 0.0};
        std::sort(v.begin(), v.end());
        auto at = [&v](double q) {
            const double pos = q * static_cast<double>(v.size() - 1);
            const auto i = static_cast<std::size_t>(pos);
            const double f = pos - static_cast<double>(i);
            return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
        };
        return {at(0.5), at(0.25), at(0.75)};
    }

    double seconds(ompl::time::point start)
    {
        return ompl::time::seconds(ompl::time::now() - start);
    }

}  // namespace

int main(int argc, char **argv)
{
    Options opt;
    CLI::App app{"SRM query vs RRT* first solution on exploration snapshots (the paper's Table I)"};
    app.add_option("--queries", opt.queries, "Queries per map (pairs RRT* solves)")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    app.add_option("--runs", opt.runs, "Runs per query and planner; the median is kept")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--fraction", opt.fraction, "Tour fraction of the snapshot, in (0, 1]")
        ->check(CLI::Range(1e-9, 1.0))
        ->capture_default_str();
    app.add_option("--seed", opt.seed, "Seed of OMPL's RNG and of the query choice")
        ->check(srm::benchmarks::nonNegativeInteger)
        ->capture_default_str();
    app.add_option("--maps", opt.maps, "Embedded maps")
        ->delimiter(',')
        ->check(srm::benchmarks::embeddedMap)
        ->capture_default_str();
    app.add_option("--bridge", opt.roadMap.bridgeRadius, "Road map's bridge radius during the exploration [m]")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--neighbours", opt.roadMap.neighbourRadius, "Road map's neighbour radius [m] (0: none)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    bool noSettle = false;
    app.add_flag("--no-settle", noSettle, "Leave every edge through unknown space to lazy validation (the paper's rule)");
    app.add_option("--csv", opt.csv, "One row per query (written to FILE.tmp, then renamed)");
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        return app.exit(e) == 0 ? 0 : 2;
    }
    opt.settle = !noSettle;
    try
    {
        opt.roadMap.validate();
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
        return 2;
    }

    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(opt.seed);
    std::ofstream csv;
    if (!opt.csv.empty())
    {
        csv.open(opt.csv + ".tmp");  // renamed when complete: no half-written file
        if (!csv)
        {
            std::fprintf(stderr, "%s: cannot write %s\n", argv[0], opt.csv.c_str());
            return 1;
        }
        csv << "map,query,srm_time_s,rrtstar_first_time_s,srm_length_raw,srm_length_shortcut,rrtstar_length_1s,"
               "rrtstar_first_length,srm_repairs,srm_solved\n";
    }

    std::printf("SRM query vs RRT* first solution on partly explored snapshots (tour fraction %.2f, %d queries per "
                "map, robot radius %.2f m, road-map bridge radius %.2f m, neighbour radius %.2f m, edges %s)\n\n",
                opt.fraction, opt.queries, opt.robotRadius, opt.roadMap.bridgeRadius, opt.roadMap.neighbourRadius,
                opt.settle ? "settled on the snapshot" : "all lazy");
    std::printf("%-5s %6s %6s %8s | %12s %14s %10s | %10s %10s %11s %9s | %s\n", "map", "G |V|", "settled", "solved",
                "SRM [ms]", "RRT* 1st [ms]", "ratio", "SRM raw", "SRM short", "RRT* 1s [m]", "len ratio", "repairs");
    for (const auto &name : opt.maps)
    {
        const auto rendered = ev::renderEmbeddedMap(name, 0.05);
        const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        const ev::ScriptedTour tour(world);
        ev::TourRecorderOptions recorderOptions;
        recorderOptions.roadMap = opt.roadMap;
        // The road map grows with a 0.1 m safety margin on the robot radius: range noise later thickens walls by
        // about a cell, which would otherwise invalidate vertices placed at the end of beams.
        recorderOptions.robotRadius = opt.robotRadius;
        recorderOptions.growthMargin = opt.growthMargin;
        ev::TourRecorder recorder(world, tour, recorderOptions);
        recorder.runTo(opt.fraction);

        auto ss = srm::planners::makeGridSetup(srm::planners::GridMap::view(recorder.grid(), recorder.field()),
                                               opt.robotRadius);
        const auto si = ss->getSpaceInformation();
        const auto space = ss->getStateSpace();
        auto srmPlanner = std::make_shared<srm::planners::SRM>(si);
        srmPlanner->setReconnectRadius(2.0);  // as the exploration uses it
        srm::RoadMap roadMap = recorder.roadMap();
        srm::planners::SettledEdges settled;
        if (opt.settle)
            settled = srm::planners::settleKnownEdges(roadMap, recorder.grid(), *si);
        srmPlanner->setRoadMap(roadMap);
        auto rrt = std::make_shared<og::RRTstar>(si);
        og::PathSimplifier simplifier(si);
        auto firstObjective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
        auto fullObjective = std::make_shared<ob::PathLengthOptimizationObjective>(si);  // threshold 0: never met
        ss->setOptimizationObjective(fullObjective);

        // Queries: pairs of road-map vertices that are valid states, at least 3 m apart (as exploration targets).
        const auto &rm = roadMap;
        ompl::RNG rng(opt.seed * 7919u + 13u);
        std::vector<double> tSrm, tRrt, ratio, lenRaw, lenShort, lenRrt, lenRatio;
        std::size_t repairs = 0;
        int solved = 0, queries = 0, attempts = 0;
        while (queries < opt.queries && attempts < 50 * opt.queries)
        {
            ++attempts;
            const auto a = rm.vertex(static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(rm.vertexCount()) - 1))).position;
            const auto b = rm.vertex(static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(rm.vertexCount()) - 1))).position;
            if ((a - b).norm() < 3.0)
                continue;
            auto start = srm::planners::toState(space, a), goal = srm::planners::toState(space, b);
            if (!si->isValid(start.get()) || !si->isValid(goal.get()))
                continue;
            ss->setStartAndGoalStates(start, goal);

            // SRM on the exploration's road map (clear() restores it, so every run starts from the same graph): the
            // median over --runs runs, as for RRT* below (a single run would time cold caches after the other planner).
            ss->setPlanner(srmPlanner);
            ss->setup();  // setPlanner() un-configures the setup: configure outside the timing, for both planners
            std::vector<double> srmRuns;
            ob::PlannerStatus srmStatus;
            for (int r = 0; r < opt.runs; ++r)
            {
                srmPlanner->clear();
                ss->getProblemDefinition()->clearSolutionPaths();
                auto t0 = ompl::time::now();
                // SimpleSetup::solve(double) evaluates its time limit in a thread for limits >= 1 s, which costs about
                // a millisecond to start and join: give both planners the same thread-free condition.
                srmStatus = ss->solve(ob::timedPlannerTerminationCondition(1.0));
                srmRuns.push_back(seconds(t0));
                if (srmStatus != ob::PlannerStatus::EXACT_SOLUTION)
                    break;
            }
            const bool srmSolved = srmStatus == ob::PlannerStatus::EXACT_SOLUTION;
            const double srmTime = stats(srmRuns).median;
            og::PathGeometric srmPath(si);
            if (srmSolved)
                srmPath = ss->getSolutionPath();
            repairs += srmPlanner->getRepairCount();
            const std::size_t queryRepairs = srmPlanner->getRepairCount();
            const double raw = srmPath.length();
            simplifier.simplifyMax(srmPath);

            // RRT*: time to its first exact solution (median over --runs runs), then the length after a full run.
            ss->setPlanner(rrt);
            const auto pdef = ss->getProblemDefinition();
            // Time to the first solution: RRT* stops as soon as its best cost satisfies the objective's threshold,
            // so an infinite threshold stops it at its first solution.
            firstObjective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
            pdef->setOptimizationObjective(firstObjective);
            ss->setup();
            std::vector<double> rrtRuns;
            ob::PlannerStatus firstStatus;
            for (int r = 0; r < opt.runs; ++r)
            {
                rrt->clear();
                pdef->clearSolutionPaths();  // SimpleSetup::solve() keeps earlier solutions
                auto t0 = ompl::time::now();
                firstStatus = ss->solve(ob::timedPlannerTerminationCondition(opt.rrtTime));
                rrtRuns.push_back(seconds(t0));
                if (firstStatus != ob::PlannerStatus::EXACT_SOLUTION)
                    break;
            }
            const double rrtFirst = stats(rrtRuns).median;
            pdef->setOptimizationObjective(fullObjective);
            if (firstStatus != ob::PlannerStatus::EXACT_SOLUTION)
            {
                std::fprintf(stderr, "%s: RRT* found no path within %.1f s\n", name.c_str(), opt.rrtTime);
                continue;
            }
            const double rrtFirstLength = ss->getSolutionPath().length();
            rrt->clear();
            pdef->clearSolutionPaths();
            ss->solve(ob::timedPlannerTerminationCondition(opt.rrtTime));
            if (!ss->haveExactSolutionPath())
                continue;
            const double rrtLength = ss->getSolutionPath().length();

            // A query of the sample (RRT* solves it): SRM's failures count, they are not replaced.
            ++queries;
            if (!srmSolved)
            {
                std::fprintf(stderr, "%s: SRM found no path from (%.2f, %.2f) to (%.2f, %.2f): %s\n", name.c_str(),
                             a.x(), a.y(), b.x(), b.y(), srmStatus.asString().c_str());
                if (csv)
                    csv << name << ',' << queries << ",,," << rrtFirst << ",,," << rrtLength << ',' << rrtFirstLength
                        << ',' << queryRepairs << ",0\n";
                continue;
            }
            ++solved;
            tSrm.push_back(srmTime * 1e3);
            tRrt.push_back(rrtFirst * 1e3);
            ratio.push_back(rrtFirst / srmTime);
            lenRaw.push_back(raw);
            lenShort.push_back(srmPath.length());
            lenRrt.push_back(rrtLength);
            lenRatio.push_back(srmPath.length() / rrtLength);
            if (csv)
                csv << name << ',' << queries << ',' << srmTime << ',' << rrtFirst << ',' << raw << ','
                    << srmPath.length() << ',' << rrtLength << ',' << rrtFirstLength << ',' << queryRepairs << ",1\n";
        }
        const auto s1 = stats(tSrm), s2 = stats(tRrt), s3 = stats(ratio), s4 = stats(lenRaw), s5 = stats(lenShort),
                   s6 = stats(lenRrt), s7 = stats(lenRatio);
        std::printf("%-5s %6zu %3zu/%-3zu %4d/%-3d | %5.2f [%4.2f,%4.2f] %6.1f [%5.1f,%5.1f] %5.0fx [%3.0f,%3.0f] | %5.1f %10.1f %11.1f "
                    "%5.3f [%4.3f,%4.3f] | %zu\n",
                    name.c_str(), rm.vertexCount(), settled.invalid, settled.invalid + settled.valid + settled.unchecked,
                    solved, queries, s1.median, s1.q1, s1.q3,
                    s2.median, s2.q1, s2.q3, s3.median, s3.q1, s3.q3, s4.median, s5.median, s6.median, s7.median, s7.q1,
                    s7.q3, repairs);
    }
    if (csv)
    {
        csv.close();
        if (std::rename((opt.csv + ".tmp").c_str(), opt.csv.c_str()) != 0)
        {
            std::fprintf(stderr, "%s: cannot rename to %s\n", argv[0], opt.csv.c_str());
            return 1;
        }
    }
    std::printf("\nmedians [first quartile, third quartile]; 'ratio' is RRT* first-solution time / SRM query time per "
                "query SRM solved; 'len ratio' is SRM after shortcutting / RRT* after %.1f s; 'settled' is the Unchecked "
                "edges found blocked on the snapshot / all Unchecked; 'solved' is SRM's exact solutions / queries\n",
                opt.rrtTime);
    return 0;
}
