/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Scan integration into the occupancy grid on Map3 (0.05 m cells, 720 beams, 8 m): the incremental entropy update
// that OccupancyGrid does on every cell change, against the same scan followed by a full entropy recomputation,
// which is what a map without incremental bookkeeping would pay to know H(M_o) after each scan.
//
//   build/bin/bench_occupancy_grid --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/OccupancyGrid.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"

namespace
{
    namespace ev = srm::evaluation;

    struct Scenario
    {
        ev::World world;
        std::vector<srm::LaserScan> scans;
    };

    // 200 scans from random free poses of Map3 (fixed seeds), made once.
    const Scenario &scenario()
    {
        static const Scenario s = [] {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            const auto rendered = ev::renderEmbeddedMap("map3", 0.05);
            Scenario sc{ev::World(rendered.map, rendered.labels, rendered.name, rendered.start), {}};
            ev::LaserConfig config;  // 720 beams, 8 m
            ev::Laser laser(config, 1);
            ompl::RNG rng(7);
            const auto &g = sc.world.geometry();
            while (sc.scans.size() < 200)
            {
                const srm::Position p(rng.uniformReal(g.origin.x(), g.maxCorner().x()),
                                      rng.uniformReal(g.origin.y(), g.maxCorner().y()));
                if (!sc.world.discFits(p, 0.2))
                    continue;
                sc.scans.push_back(laser.scan(sc.world, {p.x(), p.y(), rng.uniformReal(-M_PI, M_PI)}));
            }
            return sc;
        }();
        return s;
    }

    template <bool FullRecompute>
    void integrateScan(benchmark::State &state)
    {
        const auto &sc = scenario();
        srm::OccupancyGrid grid(sc.world.geometry());
        std::size_t k = 0, cells = 0;
        double h = 0.0;
        for (auto _ : state)
        {
            const auto update = grid.integrateScan(sc.scans[k]);
            h = FullRecompute ? grid.recomputeEntropy() : grid.entropy();
            benchmark::DoNotOptimize(h);
            cells += update.cellsUpdated;
            if (++k == sc.scans.size())
            {
                // Start again from an unknown map, outside the timing, so every pass sees the same updates.
                state.PauseTiming();
                grid = srm::OccupancyGrid(sc.world.geometry());
                k = 0;
                state.ResumeTiming();
            }
        }
        state.counters["cells_per_scan"] =
            benchmark::Counter(static_cast<double>(cells) / static_cast<double>(state.iterations()));
        state.counters["cells_updated"] = benchmark::Counter(static_cast<double>(cells), benchmark::Counter::kIsRate);
        state.counters["grid_cells"] = static_cast<double>(sc.world.geometry().cellCount());
    }

    void BM_ScanIncrementalEntropy(benchmark::State &state)
    {
        integrateScan<false>(state);
    }
    void BM_ScanThenFullEntropy(benchmark::State &state)
    {
        integrateScan<true>(state);
    }

    void BM_InformationGain(benchmark::State &state)
    {
        const auto &sc = scenario();
        srm::OccupancyGrid grid(sc.world.geometry());
        for (std::size_t k = 0; k < 20; ++k)
            grid.integrateScan(sc.scans[k]);
        srm::GainRays rays;
        rays.beams = static_cast<int>(state.range(0));
        std::size_t k = 0;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(grid.informationGain(sc.scans[k].pose.position(), rays));
            k = (k + 1) % sc.scans.size();
        }
    }
}  // namespace

BENCHMARK(BM_ScanIncrementalEntropy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ScanThenFullEntropy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_InformationGain)->Arg(90)->Arg(360)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
