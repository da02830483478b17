/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Exploration benchmark (issue 6 section 6; the paper's Fig. 8 / Table II and Table I).
//
// Default mode: for every map x seed x strategy one full exploration (evaluation::Exploration, each strategy with its
// default planner and optimization: srm/srm+CEM, nearest/grid, maxent/grid, combined/rrtstar). Printed per map and
// strategy: median and spread (interquartile range, q1..q3, over the seeds) of path length, mission time, travel
// time, compute time, coverage, the ratio of the path length to the reference tour (ReferenceTour.h, full-knowledge reference),
// decisions, and how many runs finished. Then per map the ratio SRM / best baseline by median path length (and by
// median mission time), its average over the maps, a Table II-style block (SRM vs combined: path mean +- sd and mean
// speed = path / mission time), and the simulation speed (mission time / wall time) of the map3 runs.
//
// Table-I mode (--table-i): the strategy is fixed to nearest frontier and the planner varied (srm, rrtstar, grid,
// rrtconnect by default, --planners), no path optimization: path length, mission time, and the per-query planning
// time (DecisionRecord::planningTime; with nearest and no optimization one decision = one planning query), median
// over all the queries of all seeds, with its IQR, plus the final road-map size (the paper's "Nodes").
//
// Runs are sequential (measured compute times enter the mission time; parallel runs on a shared machine would
// inflate them). --csv FILE: one row per run, written to FILE.partial as the runs finish and renamed to FILE at the
// end. Exit status: 0, 2 for bad options (with a message), 1 for a failed run, 3 when an executed
// trajectory collided with the ground truth. Options: --help (CLI11).

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <ompl/tools/benchmark/MachineSpecs.h>
#include <ompl/util/Console.h>

#include "srm/Exceptions.h"
#include "srm/Image.h"
#include "srm/detail/Format.h"
#include "srm/evaluation/BenchmarkLog.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ExplorationStart.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/World.h"
#include "srm/planners/ExplorationStrategy.h"

#include "CliChecks.h"

namespace ev = srm::evaluation;

namespace
{
    struct Options
    {
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::vector<std::string> strategies{"srm", "nearest", "maxent", "combined"};
        std::vector<std::string> planners{"srm", "rrtstar", "grid", "rrtconnect"};
        unsigned int seeds{5};
        unsigned int firstSeed{1};
        double resolution{0.05};
        double timeLimit{3600.0};
        std::string csv;
        std::string omplLog;
        std::string shard;             // "I/N" as given
        unsigned int shardIndex{0};    // I - 1
        unsigned int shardCount{1};    // N
        bool tableI{false};
        bool quiet{false};
        bool strategiesGiven{false};
        bool plannersGiven{false};
    };

    /** \brief CLI11 check of a strategy name: one createStrategy() knows. */
    const CLI::Validator strategyName(
        [](std::string &s)
        {
            try
            {
                srm::planners::createStrategy(s);
            }
            catch (const srm::Exception &e)
            {
                return std::string(e.what());
            }
            return std::string();
        },
        "STRATEGY");

    const std::set<std::string> tableIPlanners{"srm", "grid", "rrtstar", "rrtconnect", "prmstar"};

    /** \brief CLI11 check of a --table-i planner name. */
    const CLI::Validator plannerName(
        [](std::string &p)
        {
            return tableIPlanners.count(p) > 0
                       ? std::string()
                       : "unknown planner '" + p + "' (known: srm, grid, rrtstar, rrtconnect, prmstar)";
        },
        "PLANNER");

    /** \brief The options of the command line (CLI11). \return the exit code when the program is to stop now (0 after
        --help, 2 for bad options, with a message on stderr), std::nullopt otherwise. */
    std::optional<int> parseOptions(int argc, char **argv, Options &o)
    {
        CLI::App app{"Exploration benchmark: one full exploration per map x seed x strategy (the paper's Fig. 8 / "
                     "Table II); --table-i: strategy nearest frontier, planner varied (Table I)"};
        app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // the last value counts
        app.footer("Exit status: 0; 2 for bad options; 1 for a failed run; 3 when an executed trajectory collided with "
                   "the ground truth.");
        app.add_option("--maps", o.maps,
                       "Maps: embedded test maps (map1..map4), tilings of one (tiled:MAP:CxR) or map_server YAMLs")
            ->delimiter(',')
            ->check(CLI::Validator(
                [](std::string &m) { return ev::isMapArgument(m) ? std::string() : "unknown map '" + m + "'"; },
                "MAP"))
            ->capture_default_str();
        app.add_option("--seeds", o.seeds, "Runs per map and strategy (planner), seeds FIRST..FIRST+N-1")
            ->transform(srm::benchmarks::integerIn(1, 1000))
            ->capture_default_str();
        app.add_option("--seed", o.firstSeed, "First seed (FIRST)")
            ->transform(srm::benchmarks::integerIn(0, 100000000))
            ->capture_default_str();
        app.add_option("--strategies", o.strategies, "Strategies: srm, nearest, maxent, combined (not with --table-i)")
            ->delimiter(',')
            ->check(strategyName)
            ->capture_default_str();
        app.add_option("--planners", o.planners, "With --table-i: planners, of srm, grid, rrtstar, rrtconnect, prmstar")
            ->delimiter(',')
            ->check(plannerName)
            ->capture_default_str();
        app.add_flag("--table-i", o.tableI,
                     "The paper's Table I: strategy nearest, planner varied, per-query planning time");
        app.add_option("--resolution", o.resolution, "Rendering resolution of the maps [m/cell]")
            ->transform(srm::benchmarks::finiteNumber(0.02, 0.5))
            ->capture_default_str();
        app.add_option("--time-limit", o.timeLimit, "Mission time limit of a run [s]")
            ->transform(srm::benchmarks::finiteNumber(1.0, 1e6))
            ->capture_default_str();
        app.add_option("--csv", o.csv, "One row per run (FILE.partial as the runs finish, renamed to FILE at the end)")
            ->check(srm::benchmarks::nonEmpty);
        app.add_option("--ompl-log", o.omplLog,
                       "Also write each map's runs as one experiment in OMPL's benchmark log format, DIR/MAP.log "
                       "(ompl_benchmark_statistics, Planner Arena; scripts/ompl_benchmark_db.sh DIR OUT.db)")
            ->check(srm::benchmarks::nonEmpty);
        app.add_option("--shard", o.shard,
                       "Run only shard I of N (1 <= I <= N): the runs k = I-1, I-1+N, ... of the map x seed x "
                       "strategy (planner) grid in its fixed order; logs are named MAP.shardIofN.log "
                       "(scripts/merge_benchmark_logs.py merges them)")
            ->check(srm::benchmarks::nonEmpty);
        app.add_flag("--quiet", o.quiet, "No line per run on stderr");
        try
        {
            app.parse(argc, argv);
        }
        catch (const CLI::ParseError &e)
        {
            return app.exit(e) == 0 ? 0 : 2;
        }

        const auto bad = [](const std::string &why)
        {
            std::fprintf(stderr, "bench_exploration: %s\nRun with --help for more information.\n", why.c_str());
            return 2;
        };
        o.strategiesGiven = app.count("--strategies") > 0;
        o.plannersGiven = app.count("--planners") > 0;
        const std::pair<const char *, const std::vector<std::string> *> lists[] = {
            {"--maps", &o.maps}, {"--strategies", &o.strategies}, {"--planners", &o.planners}};
        for (const auto &[option, list] : lists)
        {
            if (list->empty())
                return bad(std::string(option) + ": no names");
            std::set<std::string> seen;
            for (const auto &name : *list)
                if (!seen.insert(name).second)
                    return bad(std::string(option) + ": '" + name + "' given twice");
        }
        if (o.tableI && o.strategiesGiven)
            return bad("--strategies: --table-i fixes the strategy to nearest frontier (vary --planners instead)");
        if (!o.tableI && o.plannersGiven)
            return bad("--planners needs --table-i (the default mode runs each strategy with its own planner)");
        if (!o.csv.empty())
        {
            const std::filesystem::path p(o.csv);
            const std::filesystem::path parent = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
            if (!std::filesystem::is_directory(parent))
                return bad("--csv: folder '" + parent.string() + "' does not exist");
            if (std::filesystem::is_directory(p))
                return bad("--csv: '" + o.csv + "' is a folder");
        }
        if (!o.omplLog.empty() && std::filesystem::exists(o.omplLog) && !std::filesystem::is_directory(o.omplLog))
            return bad("--ompl-log: '" + o.omplLog + "' is not a folder");
        if (!o.shard.empty())
        {
            unsigned int i = 0, n = 0;
            char rest = 0;
            if (std::sscanf(o.shard.c_str(), "%u/%u%c", &i, &n, &rest) != 2 || o.shard.find_first_of("+- ") != std::string::npos ||
                n < 1 || n > 100000 || i < 1 || i > n)
                return bad("--shard: expected I/N with 1 <= I <= N <= 100000, got '" + o.shard + "'");
            o.shardIndex = i - 1;
            o.shardCount = n;
        }
        return std::nullopt;
    }

    // ---- statistics ------------------------------------------------------------------------------------------

    struct Stats
    {
        double median{std::nan("")}, q1{std::nan("")}, q3{std::nan("")}, min{std::nan("")}, max{std::nan("")};
        double mean{std::nan("")}, sd{std::nan("")};
        std::size_t n{0};
    };

    /** Quantile with linear interpolation between order statistics (R type 7) of sorted \a x. */
    double quantile(const std::vector<double> &x, double q)
    {
        if (x.empty())
            return std::nan("");
        const double h = q * static_cast<double>(x.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(h));
        const std::size_t hi = std::min(lo + 1, x.size() - 1);
        return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
    }

    Stats stats(std::vector<double> x)
    {
        Stats s;
        x.erase(std::remove_if(x.begin(), x.end(), [](double v) { return !std::isfinite(v); }), x.end());
        s.n = x.size();
        if (x.empty())
            return s;
        std::sort(x.begin(), x.end());
        s.median = quantile(x, 0.5);
        s.q1 = quantile(x, 0.25);
        s.q3 = quantile(x, 0.75);
        s.min = x.front();
        s.max = x.back();
        double sum = 0.0;
        for (double v : x)
            sum += v;
        s.mean = sum / static_cast<double>(x.size());
        double ss = 0.0;
        for (double v : x)
            ss += (v - s.mean) * (v - s.mean);
        s.sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
        return s;
    }

    /** "median [q1-q3]" with \a digits decimals, scaled by \a scale. */
    std::string cell(const Stats &s, int digits, double scale = 1.0)
    {
        char buf[96];
        if (s.n == 0)
            return "-";
        std::snprintf(buf, sizeof buf, "%.*f [%.*f-%.*f]", digits, s.median * scale, digits, s.q1 * scale, digits,
                      s.q3 * scale);
        return buf;
    }

    // ---- runs ------------------------------------------------------------------------------------------------

    struct Run
    {
        std::string map, strategy, planner;
        bool optimize{false};
        unsigned int seed{0};
        ev::ExplorationMetrics metrics;
        double reference{std::nan("")};
        std::size_t collisions{0};
        std::vector<double> planningTimes;  // per decision [s]
        std::vector<double> detectionTimes; // per decision [s]
        std::vector<ev::ExplorationSample> timeSeries;
        std::map<std::string, std::string> parameters;  // the options, as an OMPL planner's common properties
        double ratio() const
        {
            return reference > 0.0 ? metrics.pathLength / reference : std::nan("");
        }
        double simSpeed() const
        {
            return metrics.wallTime > 0.0 ? metrics.missionTime / metrics.wallTime : std::nan("");
        }
    };

    std::string csvHeader()
    {
        return "mode,map,resolution_m,strategy,planner,optimize,seed,path_length_m,mission_time_s,travel_time_s,"
               "compute_time_s,mapping_time_s,wall_time_s,sim_speed,coverage,reference_path_length_m,path_over_reference,"
               "decisions,finished,stop_reason,collisions,planning_failures,blacklisted,replans,road_map_vertices,"
               "planning_time_median_ms,planning_time_max_ms,detection_time_median_ms\n";
    }

    std::string csvRow(const std::string &mode, double resolution, const Run &r)
    {
        const auto &m = r.metrics;
        const Stats p = stats(r.planningTimes), d = stats(r.detectionTimes);
        std::ostringstream s;
        s.precision(10);
        s << mode << ',' << r.map << ',' << resolution << ',' << r.strategy << ',' << r.planner << ','
          << (r.optimize ? "true" : "false") << ',' << r.seed << ',' << m.pathLength << ',' << m.missionTime << ','
          << m.travelTime << ',' << m.computeTime << ',' << m.mappingTime << ',' << m.wallTime << ',' << r.simSpeed()
          << ',' << m.coverage << ',' << r.reference << ',' << r.ratio() << ',' << m.decisions << ','
          << (m.finished ? "true" : "false") << ',' << m.stopReason << ',' << r.collisions << ','
          << m.planningFailures << ',' << m.blacklisted << ',' << m.replans << ',' << m.roadMapVertices << ','
          << 1e3 * p.median << ',' << 1e3 * p.max << ',' << 1e3 * d.median << '\n';
        return s.str();
    }

    struct MapWorld
    {
        std::string name;
        ev::World world;
        srm::Pose2D start;
        double reference{std::nan("")};
        double reachableArea{std::nan("")};
    };

    MapWorld makeWorld(const std::string &name, double resolution)
    {
        ev::World world = ev::loadMapArgument(name, resolution);
        const ev::ExplorationOptions e;  // the robot and laser of every run
        const srm::Pose2D start = ev::explorationStart(world, e);  // where every run starts
        MapWorld w{name, std::move(world), start, std::nan(""), std::nan("")};
        const ev::ReferenceTour reference = ev::computeReferenceTour(w.world, srm::Position(start.x, start.y),
                                                              ev::ReferenceTourOptions::fromLaser(e.laser, e.robot.radius));
        w.reference = reference.tourLength;
        w.reachableArea = reference.reachableArea;
        return w;
    }

    Run runOne(const MapWorld &w, const std::string &strategy, const std::string &planner, std::optional<bool> optimize,
               unsigned int seed, const Options &o)
    {
        ev::ExplorationOptions e;
        e.strategy = strategy;
        e.planner = planner;
        e.optimize = optimize;
        e.seed = seed;
        e.missionTimeLimit = o.timeLimit;
        ev::Exploration exploration(w.world, e);
        const ev::ExplorationResult &result = exploration.run();
        Run r;
        r.map = w.name;
        r.metrics = result.metrics;
        r.strategy = result.metrics.strategy;
        r.planner = result.metrics.planner;
        r.optimize = result.metrics.optimize;
        r.seed = seed;
        r.reference = w.reference;
        r.collisions = ev::countTrajectoryCollisions(w.world, result.trajectory, e.robot.radius);
        for (const auto &d : result.decisions)
        {
            r.planningTimes.push_back(d.planningTime);
            r.detectionTimes.push_back(d.detectionTime);
        }
        r.timeSeries = result.timeSeries;
        r.parameters = ev::explorationParameters(e, result.metrics);
        if (!o.quiet)
        {
            const auto &m = r.metrics;
            std::fprintf(stderr,
                         "[%s %s/%s seed %u] path %6.1f m  mission %6.1f s  coverage %5.1f %%  decisions %3zu  %s  "
                         "(wall %.1f s)%s\n",
                         r.map.c_str(), r.strategy.c_str(), r.planner.c_str(), seed, m.pathLength, m.missionTime,
                         100.0 * m.coverage, m.decisions, m.stopReason.c_str(), m.wallTime,
                         r.collisions > 0 ? "  COLLISIONS" : "");
        }
        return r;
    }

    template <class F>
    Stats statsOf(const std::vector<const Run *> &runs, F f)
    {
        std::vector<double> x;
        for (const Run *r : runs)
            x.push_back(f(*r));
        return stats(x);
    }

    std::vector<const Run *> select(const std::vector<Run> &runs, const std::string &map, const std::string &strategy,
                                    const std::string &planner = {})
    {
        std::vector<const Run *> out;
        for (const auto &r : runs)
            if (r.map == map && r.strategy == strategy && (planner.empty() || r.planner == planner))
                out.push_back(&r);
        return out;
    }

    std::size_t countFinished(const std::vector<const Run *> &runs)
    {
        return static_cast<std::size_t>(
            std::count_if(runs.begin(), runs.end(), [](const Run *r) { return r->metrics.finished; }));
    }

    /** Stop reasons other than "explored", e.g. "stuck x2". */
    std::string otherStops(const std::vector<const Run *> &runs)
    {
        std::map<std::string, int> n;
        for (const Run *r : runs)
            if (r->metrics.stopReason != "explored")
                ++n[r->metrics.stopReason];
        std::string s;
        for (const auto &[k, v] : n)
            s += (s.empty() ? "" : ", ") + k + " x" + std::to_string(v);
        return s;
    }

    // ---- default mode report ---------------------------------------------------------------------------------

    void reportDefault(const std::vector<Run> &runs, const std::vector<MapWorld> &worlds, const Options &o)
    {
        std::printf("\nExploration benchmark: %zu maps x %u seeds (%u..%u) x %zu strategies at %.3f m/cell; "
                    "median [q1-q3] over the seeds\n",
                    worlds.size(), o.seeds, o.firstSeed, o.firstSeed + o.seeds - 1, o.strategies.size(), o.resolution);
        for (const auto &w : worlds)
        {
            std::printf("\n%s: reference tour %.1f m, reachable free area %.1f m2\n", w.name.c_str(), w.reference,
                        w.reachableArea);
            std::printf("%-9s %-10s %-20s %-20s %-20s %-17s %-17s %-17s %-14s %s\n", "strategy", "planner", "path[m]",
                        "mission[s]", "travel[s]", "compute[s]", "coverage[%]", "path/ref", "decisions",
                        "finished");
            for (const auto &s : o.strategies)
            {
                const auto sel = select(runs, w.name, s);
                if (sel.empty())
                    continue;
                const std::string stops = otherStops(sel);
                std::printf("%-9s %-10s %-20s %-20s %-20s %-17s %-17s %-17s %-14s %zu/%zu%s%s%s\n", s.c_str(),
                            sel.front()->planner.c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.pathLength; }), 1).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.missionTime; }), 1).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.travelTime; }), 1).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.computeTime; }), 2).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.coverage; }), 1, 100.0).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.ratio(); }), 2).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return static_cast<double>(r.metrics.decisions); }), 0)
                                .c_str(),
                            countFinished(sel), sel.size(), stops.empty() ? "" : " (", stops.c_str(),
                            stops.empty() ? "" : ")");
            }
        }

        // SRM against the best baseline, per map.
        const bool haveSrm = std::find(o.strategies.begin(), o.strategies.end(), "srm") != o.strategies.end();
        if (haveSrm && o.strategies.size() > 1)
        {
            std::printf("\nSRM / best baseline (the baseline with the smallest median; aim: path ratio <= 0.85 on "
                        "average)\n");
            std::printf("%-6s %-10s %9s %9s %8s   %-10s %9s %9s %8s\n", "map", "best(path)", "srm[m]", "base[m]",
                        "ratio", "best(time)", "srm[s]", "base[s]", "ratio");
            double sumPath = 0.0, sumTime = 0.0, logPath = 0.0;
            int n = 0;
            for (const auto &w : worlds)
            {
                const double srmPath = statsOf(select(runs, w.name, "srm"),
                                               [](const Run &r) { return r.metrics.pathLength; }).median;
                const double srmTime = statsOf(select(runs, w.name, "srm"),
                                               [](const Run &r) { return r.metrics.missionTime; }).median;
                std::string bestP, bestT;
                double bp = std::numeric_limits<double>::infinity(), bt = bp;
                for (const auto &s : o.strategies)
                {
                    if (s == "srm")
                        continue;
                    const auto sel = select(runs, w.name, s);
                    const double p = statsOf(sel, [](const Run &r) { return r.metrics.pathLength; }).median;
                    const double t = statsOf(sel, [](const Run &r) { return r.metrics.missionTime; }).median;
                    if (p < bp)
                    {
                        bp = p;
                        bestP = s;
                    }
                    if (t < bt)
                    {
                        bt = t;
                        bestT = s;
                    }
                }
                std::printf("%-6s %-10s %9.1f %9.1f %8.3f   %-10s %9.1f %9.1f %8.3f\n", w.name.c_str(), bestP.c_str(),
                            srmPath, bp, srmPath / bp, bestT.c_str(), srmTime, bt, srmTime / bt);
                sumPath += srmPath / bp;
                sumTime += srmTime / bt;
                logPath += std::log(srmPath / bp);
                ++n;
            }
            if (n > 0)
                std::printf("%-6s %-10s %9s %9s %8.3f   %-10s %9s %9s %8.3f   (arithmetic mean; geometric mean of "
                            "the path ratios %.3f)\n",
                            "mean", "", "", "", sumPath / n, "", "", "", sumTime / n, std::exp(logPath / n));
        }

        // Table II style: SRM against the combined method.
        const bool haveCombined =
            std::find(o.strategies.begin(), o.strategies.end(), "combined") != o.strategies.end();
        if (haveSrm && haveCombined)
        {
            std::printf("\nTable II style: SRM vs combined (gamma1 I - gamma2 cost, RRT*), mean +- sd over the seeds; "
                        "speed = path / mission time\n");
            std::printf("%-6s %16s %10s   %16s %10s\n", "map", "srm path[m]", "speed[m/s]", "combined path[m]",
                        "speed[m/s]");
            for (const auto &w : worlds)
            {
                const auto a = select(runs, w.name, "srm"), b = select(runs, w.name, "combined");
                const Stats pa = statsOf(a, [](const Run &r) { return r.metrics.pathLength; });
                const Stats pb = statsOf(b, [](const Run &r) { return r.metrics.pathLength; });
                const Stats va = statsOf(a, [](const Run &r) { return r.metrics.pathLength / r.metrics.missionTime; });
                const Stats vb = statsOf(b, [](const Run &r) { return r.metrics.pathLength / r.metrics.missionTime; });
                std::printf("%-6s %9.1f +- %4.1f %10.3f   %9.1f +- %4.1f %10.3f\n", w.name.c_str(), pa.mean, pa.sd,
                            va.mean, pb.mean, pb.sd, vb.mean);
            }
        }

        // Simulation speed on map3.
        bool map3 = false;
        for (const auto &w : worlds)
            map3 = map3 || w.name == "map3";
        if (map3)
        {
            std::printf("\nSimulation speed on map3 (mission time / wall time of the whole run, aim >= 100x), median "
                        "[min-max] over the seeds\n");
            std::printf("%-9s %12s %12s %22s\n", "strategy", "mission[s]", "wall[s]", "speed");
            for (const auto &s : o.strategies)
            {
                const auto sel = select(runs, "map3", s);
                if (sel.empty())
                    continue;
                const Stats sp = statsOf(sel, [](const Run &r) { return r.simSpeed(); });
                char speed[64];
                std::snprintf(speed, sizeof speed, "%.0fx [%.0f-%.0f]", sp.median, sp.min, sp.max);
                std::printf("%-9s %12.1f %12.2f %22s\n", s.c_str(),
                            statsOf(sel, [](const Run &r) { return r.metrics.missionTime; }).median,
                            statsOf(sel, [](const Run &r) { return r.metrics.wallTime; }).median, speed);
            }
        }
    }

    // ---- Table-I mode report ---------------------------------------------------------------------------------

    void reportTableI(const std::vector<Run> &runs, const std::vector<MapWorld> &worlds, const Options &o)
    {
        std::printf("\nTable I: strategy nearest frontier, planner varied, no path optimization; %zu maps x %u seeds "
                    "(%u..%u) at %.3f m/cell\n",
                    worlds.size(), o.seeds, o.firstSeed, o.firstSeed + o.seeds - 1, o.resolution);
        std::printf("path, mission, nodes: median [q1-q3] over the seeds; query: per planning query, median [q1-q3] "
                    "over all queries of all seeds\n");
        for (const auto &w : worlds)
        {
            std::printf("\n%s: reference tour %.1f m, reachable free area %.1f m2\n", w.name.c_str(), w.reference,
                        w.reachableArea);
            std::printf("%-10s %-20s %-20s %-22s %8s %8s %-17s %s\n", "planner", "path[m]", "mission[s]", "query[ms]",
                        "queries", "failed", "nodes(G)", "finished");
            double srmQuery = std::nan("");
            std::vector<std::pair<std::string, double>> queries;
            for (const auto &p : o.planners)
            {
                const auto sel = select(runs, w.name, "nearest", p);
                if (sel.empty())
                    continue;
                std::vector<double> q;
                std::size_t failed = 0;
                for (const Run *r : sel)
                {
                    q.insert(q.end(), r->planningTimes.begin(), r->planningTimes.end());
                    failed += r->metrics.planningFailures;
                }
                const Stats qs = stats(q);
                char query[96];
                std::snprintf(query, sizeof query, "%.3f [%.3f-%.3f]", 1e3 * qs.median, 1e3 * qs.q1, 1e3 * qs.q3);
                const std::string stops = otherStops(sel);
                std::printf("%-10s %-20s %-20s %-22s %8zu %8zu %-17s %zu/%zu%s%s%s\n", p.c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.pathLength; }), 1).c_str(),
                            cell(statsOf(sel, [](const Run &r) { return r.metrics.missionTime; }), 1).c_str(), query,
                            q.size(), failed,
                            cell(statsOf(sel, [](const Run &r) { return static_cast<double>(r.metrics.roadMapVertices); }),
                                 0)
                                .c_str(),
                            countFinished(sel), sel.size(), stops.empty() ? "" : " (", stops.c_str(),
                            stops.empty() ? "" : ")");
                if (p == "srm")
                    srmQuery = qs.median;
                queries.emplace_back(p, qs.median);
            }
            if (std::isfinite(srmQuery) && srmQuery > 0.0)
            {
                std::printf("query time / srm:");
                for (const auto &[p, t] : queries)
                    if (p != "srm")
                        std::printf("  %s %.3gx", p.c_str(), t / srmQuery);
                std::printf("\n");
            }
        }
    }
    // ---- OMPL benchmark log ----------------------------------------------------------------------------------

    std::string isoTime(std::time_t t)
    {
        char buf[32];
        std::tm tm{};
        gmtime_r(&t, &tm);
        std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
        return buf;
    }

    /** The map's name as a file name: letters, digits, '-', '_' and '.'; anything else becomes '_'. */
    std::string fileStem(const std::string &map)
    {
        std::string stem = std::filesystem::path(map).filename().string();
        if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".yaml") == 0)
            stem.resize(stem.size() - 5);
        for (char &c : stem)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
                c = '_';
        return stem;
    }

    /** One map's runs as one experiment: its geometry, rooms and start as experiment properties, one planner per
        strategy (per strategy and planner with --table-i) with the options as common properties. */
    ev::BenchmarkLog benchmarkLog(const MapWorld &w, const std::vector<Run> &runs, const std::string &mode,
                                  const Options &o, std::time_t started, double seconds)
    {
        ev::BenchmarkLog log;
        log.name = fileStem(w.name) + "_exploration";
        const auto &g = w.world.geometry();
        std::size_t rooms = 0, connections = 0;
        if (w.world.labels())
            for (const auto &r : w.world.labels()->regions)
                ++(r.type == srm::PlaceType::Room ? rooms : connections);
        log.properties["map VARCHAR(128)"] = w.name;
        log.properties["resolution REAL"] = srm::detail::formatNumber(g.resolution);
        log.properties["width REAL"] = srm::detail::formatNumber(g.resolution * g.width);
        log.properties["height REAL"] = srm::detail::formatNumber(g.resolution * g.height);
        log.properties["reachable_area REAL"] = srm::detail::formatNumber(w.reachableArea);
        log.properties["rooms INTEGER"] = std::to_string(rooms);
        log.properties["connections INTEGER"] = std::to_string(connections);
        log.properties["start_x REAL"] = srm::detail::formatNumber(w.start.x);
        log.properties["start_y REAL"] = srm::detail::formatNumber(w.start.y);
        log.properties["start_yaw REAL"] = srm::detail::formatNumber(w.start.yaw);
        log.properties["reference_path_length REAL"] = srm::detail::formatNumber(w.reference);
        log.host = ompl::machine::getHostname();  // as ompl::tools::Benchmark records its machine
        log.startTime = isoTime(started);
        // What the runs are, not how this process was called: shards of one sweep write the same setup.
        std::string what = o.tableI ? "planners" : "strategies";
        for (std::size_t i = 0; i < (o.tableI ? o.planners : o.strategies).size(); ++i)
            what += (i == 0 ? " " : ",") + (o.tableI ? o.planners : o.strategies)[i];
        log.setup = "bench_exploration, mode " + mode + ", map " + w.name + ", seeds " + std::to_string(o.firstSeed) +
                    ".." + std::to_string(o.firstSeed + o.seeds - 1) + ", " + what + ", resolution " +
                    srm::detail::formatNumber(o.resolution) + " m, mission time limit " +
                    srm::detail::formatNumber(o.timeLimit) + " s\n";
        log.cpuInfo = ompl::machine::getCPUInfo();
        log.seed = std::to_string(o.firstSeed);
        log.timeLimit = o.timeLimit;
        log.runCount = o.seeds;
        log.totalDuration = seconds;
        log.enums.emplace_back("stop_reason", ev::explorationStopReasons());
        std::map<std::string, std::size_t> index;
        for (const auto &r : runs)
        {
            if (r.map != w.name)
                continue;
            const std::string name = o.tableI ? r.strategy + "+" + r.planner : r.strategy;
            auto it = index.find(name);
            if (it == index.end())
            {
                it = index.emplace(name, log.planners.size()).first;
                log.planners.emplace_back();
                log.planners.back().name = name;
                log.planners.back().common = r.parameters;
                log.planners.back().progressProperties = ev::explorationProgressProperties();
            }
            auto &p = log.planners[it->second];
            p.runs.push_back(ev::explorationRunProperties(r.metrics, r.collisions, r.reference));
            p.progress.push_back(ev::explorationProgress(r.timeSeries));
        }
        return log;
    }

}  // namespace

int main(int argc, char **argv)
{
    Options o;
    if (const std::optional<int> rc = parseOptions(argc, argv, o))
        return *rc;

    try
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        const std::string mode = o.tableI ? "table-i" : "default";
        const std::string partial = o.csv.empty() ? std::string() : o.csv + ".partial";
        std::string csv = csvHeader();
        std::vector<MapWorld> worlds;
        std::vector<Run> runs;
        const auto t0 = std::chrono::steady_clock::now();
        if (!o.omplLog.empty())
            std::filesystem::create_directories(o.omplLog);
        std::size_t gridIndex = 0;  // position in the map x seed x configuration grid (--shard)
        for (const auto &name : o.maps)
        {
            const std::time_t mapStarted = std::time(nullptr);
            const auto mapT0 = std::chrono::steady_clock::now();
            worlds.push_back(makeWorld(name, o.resolution));
            const MapWorld &w = worlds.back();
            // One configuration: (strategy, planner, optimize); default mode: each strategy's own planner.
            std::vector<std::tuple<std::string, std::string, std::optional<bool>>> configs;
            if (o.tableI)
                for (const auto &p : o.planners)
                    configs.emplace_back("nearest", p, false);
            else
                for (const auto &s : o.strategies)
                    configs.emplace_back(s, "", std::nullopt);
            std::size_t mapRuns = 0;
            for (unsigned int k = 0; k < o.seeds; ++k)
                for (const auto &[s, p, opt] : configs)
                {
                    if (gridIndex++ % o.shardCount != o.shardIndex)
                        continue;  // another shard's run
                    ++mapRuns;
                    runs.push_back(runOne(w, s, p, opt, o.firstSeed + k, o));
                    csv += csvRow(mode, o.resolution, runs.back());
                    if (!partial.empty())
                        srm::writeFileAtomically(partial, csv);
                }
            if (!o.omplLog.empty() && mapRuns > 0)
            {
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - mapT0).count();
                const std::string shard = o.shard.empty() ? std::string()
                                                          : ".shard" + std::to_string(o.shardIndex + 1) + "of" +
                                                                std::to_string(o.shardCount);
                const std::string path =
                    (std::filesystem::path(o.omplLog) / (fileStem(w.name) + shard + ".log")).string();
                ev::writeBenchmarkLog(path, benchmarkLog(w, runs, mode, o, mapStarted, seconds));
            }
        }
        if (!o.csv.empty())
            std::filesystem::rename(partial, o.csv);
        if (o.tableI)
            reportTableI(runs, worlds, o);
        else
            reportDefault(runs, worlds, o);

        std::size_t collided = 0;
        for (const auto &r : runs)
            collided += r.collisions > 0 ? 1 : 0;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("\n%zu runs in %.0f s wall%s%s\n", runs.size(), wall, o.csv.empty() ? "" : "; CSV: ",
                    o.csv.c_str());
        if (collided > 0)
        {
            std::printf("WARNING: %zu runs executed trajectories that collide with the ground truth (see the CSV's "
                        "collisions column)\n",
                        collided);
            return 3;
        }
        return 0;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "bench_exploration: %s\n", e.what());
        return 1;
    }
}
