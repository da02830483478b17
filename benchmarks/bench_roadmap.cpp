/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Road-map micro-benchmarks on Map3 (0.05 m cells, 720-beam 8 m laser, robot radius 0.2 m):
//  - BM_RoadMapQuery/N: A* with lazy edge validation (grid segment checker) between random vertex pairs of a road
//    map of about N vertices, grown by Alg. 1 from scans at random free poses of the fully scanned map (the minimum
//    vertex distance is chosen per size so that the map can hold N vertices);
//  - BM_RoadMapGrow: one Alg. 1 growth step (720 candidates) on a map that already holds a few hundred vertices;
//  - BM_SRMDecisionCopying/N and BM_SRMDecisionBorrowed/N: one exploration decision with the SRM planner on a road map
//    G of about N vertices (start and goal at vertices of G, lazy validation, the query vertices kept in G): copying
//    (setRoadMap(G); solve(); G = getRoadMap(), O(|G|) per decision) against borrowing (useRoadMap(G) once; clear();
//    solve(); commitToRoadMap(true), O(changes) per decision). Same queries, same resulting G.
//
//   build/bin/bench_roadmap --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/DistanceField.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/SRM.h"

namespace
{
    namespace ev = srm::evaluation;
    constexpr double robotRadius = 0.2;

    struct Scene
    {
        std::unique_ptr<ev::World> world;
        std::unique_ptr<srm::OccupancyGrid> grid;
        std::unique_ptr<srm::DistanceField> field;
        std::vector<srm::LaserScan> scans;
    };

    const Scene &scene()
    {
        static const Scene s = [] {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            Scene sc;
            const auto rendered = ev::renderEmbeddedMap("map3", 0.05);
            sc.world = std::make_unique<ev::World>(rendered.map, rendered.labels, rendered.name, rendered.start);
            sc.grid = std::make_unique<srm::OccupancyGrid>(sc.world->geometry());
            ev::Laser laser(ev::LaserConfig(), 3);
            ompl::RNG rng(11);
            const auto &g = sc.world->geometry();
            while (sc.scans.size() < 400)
            {
                const srm::Position p(rng.uniformReal(g.origin.x(), g.maxCorner().x()),
                                      rng.uniformReal(g.origin.y(), g.maxCorner().y()));
                if (!sc.world->discFits(p, robotRadius))
                    continue;
                sc.scans.push_back(laser.scan(*sc.world, {p.x(), p.y(), 0.0}));
                sc.grid->integrateScan(sc.scans.back());
            }
            sc.field = std::make_unique<srm::DistanceField>(g, 1.0);
            sc.field->compute([&](const srm::Index &c) { return sc.grid->state(c) == srm::CellState::Occupied; });
            return sc;
        }();
        return s;
    }

    srm::RoadMap buildRoadMap(std::size_t target, double minDistance)
    {
        const auto &sc = scene();
        const auto check = srm::makeGridSegmentChecker(*sc.grid, *sc.field, robotRadius);
        ompl::RNG rng(5);
        srm::RoadMapParams params;
        params.minVertexDistance = minDistance;
        params.maxEdgeLength = 3.0;
        srm::RoadMap rm;
        for (int pass = 0; pass < 20 && rm.vertexCount() < target; ++pass)
            for (const auto &scan : sc.scans)
            {
                // Unchecked edges: the queries pay for their lazy validation, as during an exploration.
                rm.grow(scan, check, [&rng] { return rng.uniform01(); }, params, srm::EdgeValidity::Unchecked);
                if (rm.vertexCount() >= target)
                    break;
            }
        return rm;
    }

    void BM_RoadMapQuery(benchmark::State &state)
    {
        static std::map<long, srm::RoadMap> cache;
        const long n = state.range(0);
        const double minDistance = n <= 300 ? 0.9 : (n <= 1000 ? 0.45 : 0.12);
        auto it = cache.find(n);
        if (it == cache.end())
            it = cache.emplace(n, buildRoadMap(static_cast<std::size_t>(n), minDistance)).first;
        srm::RoadMap rm = it->second;  // fresh copy with unchecked edges for every benchmark run
        const auto &sc = scene();
        const auto check = srm::makeGridSegmentChecker(*sc.grid, *sc.field, robotRadius);
        ompl::RNG rng(17);
        std::size_t repairs = 0, found = 0, queries = 0;
        const int last = static_cast<int>(rm.vertexCount()) - 1;
        for (auto _ : state)
        {
            const auto a = static_cast<std::size_t>(rng.uniformInt(0, last));
            const auto b = static_cast<std::size_t>(rng.uniformInt(0, last));
            const auto path = rm.findPath(a, b, check);
            ++queries;
            if (path)
            {
                ++found;
                repairs += path->repairs;
            }
        }
        state.counters["vertices"] = static_cast<double>(rm.vertexCount());
        state.counters["edges"] = static_cast<double>(rm.edgeCount());
        state.counters["found_fraction"] = static_cast<double>(found) / static_cast<double>(queries);
        state.counters["repairs_per_query"] = static_cast<double>(repairs) / static_cast<double>(queries);
    }

    void BM_RoadMapGrow(benchmark::State &state)
    {
        const auto &sc = scene();
        const auto check = srm::makeGridSegmentChecker(*sc.grid, *sc.field, robotRadius);
        const srm::RoadMap base = buildRoadMap(300, 0.5);
        srm::RoadMap rm = base;
        ompl::RNG rng(23);
        std::size_t k = 0, added = 0, steps = 0;
        for (auto _ : state)
        {
            const auto stats = rm.grow(sc.scans[k], check, [&rng] { return rng.uniform01(); });
            added += stats.added;
            ++steps;
            if (++k == sc.scans.size())
            {
                state.PauseTiming();
                rm = base;
                k = 0;
                state.ResumeTiming();
            }
        }
        state.counters["added_per_scan"] = static_cast<double>(added) / static_cast<double>(steps);
    }

    /** One SRM decision per iteration on a road map of about state.range(0) vertices (see the file comment). */
    void srmDecisions(benchmark::State &state, bool borrow)
    {
        static std::map<long, srm::RoadMap> cache;
        const long n = state.range(0);
        auto it = cache.find(n);
        if (it == cache.end())
            it = cache.emplace(n, buildRoadMap(static_cast<std::size_t>(n), n <= 1000 ? 0.45 : 0.2)).first;
        srm::RoadMap roadMap = it->second;  // G, Unchecked edges
        const auto &sc = scene();
        const auto ss = srm::planners::makeGridSetup(*sc.grid, *sc.field, robotRadius);
        const auto si = ss->getSpaceInformation();
        auto planner = std::make_shared<srm::planners::SRM>(si);
        planner->setQueryConnections(5);
        planner->setReconnectRadius(2.0);  // as the exploration
        if (borrow)
            planner->useRoadMap(roadMap);
        ompl::RNG rng(29);
        std::size_t exact = 0, decisions = 0;
        const std::size_t vertices = roadMap.vertexCount();
        for (auto _ : state)
        {
            if (decisions % 50 == 49)
            {
                // G keeps the query vertices (2 per decision): back to the original size now and then, untimed.
                state.PauseTiming();
                roadMap = it->second;
                if (borrow)
                    planner->clear();  // the replaced G is mirrored again
                state.ResumeTiming();
            }
            const int last = static_cast<int>(vertices) - 1;
            const srm::Position start = roadMap.vertex(static_cast<std::size_t>(rng.uniformInt(0, last))).position;
            const srm::Position goal = roadMap.vertex(static_cast<std::size_t>(rng.uniformInt(0, last))).position;
            auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
            pdef->setStartAndGoalStates(srm::planners::toState(si->getStateSpace(), start),
                                        srm::planners::toState(si->getStateSpace(), goal));
            if (borrow)
                planner->clear();
            else
                planner->setRoadMap(roadMap);
            planner->setProblemDefinition(pdef);
            const auto status = planner->solve(ompl::base::plannerNonTerminatingCondition());
            if (borrow)
                planner->commitToRoadMap(true);
            else
                roadMap = planner->getRoadMap();
            exact += status == ompl::base::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
            ++decisions;
        }
        state.counters["vertices"] = static_cast<double>(vertices);
        state.counters["exact_fraction"] = static_cast<double>(exact) / static_cast<double>(decisions);
    }

    void BM_SRMDecisionCopying(benchmark::State &state)
    {
        srmDecisions(state, false);
    }

    void BM_SRMDecisionBorrowed(benchmark::State &state)
    {
        srmDecisions(state, true);
    }
}  // namespace

BENCHMARK(BM_RoadMapQuery)->Arg(300)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RoadMapGrow)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SRMDecisionCopying)->Arg(1000)->Arg(3000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SRMDecisionBorrowed)->Arg(1000)->Arg(3000)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
