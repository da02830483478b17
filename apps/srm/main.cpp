/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The `srm` command-line program. Subcommands:
//   srm maps [--resolution R] [--render DIR] [--export DIR]   the embedded test maps and their statistics
//   srm explore --map NAME_OR_YAML --strategy S --seed N --out DIR   one exploration run, its metrics and pictures
//   srm compare --map NAME_OR_YAML --strategies a,b,.. --seeds N --out DIR   strategies side by side, a table

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include <CLI/CLI.hpp>

#include "srm/detail/Format.h"
#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/Types.h"
#include "srm/Image.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/TiledMaps.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/MapSpec.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/Render.h"
#include "srm/evaluation/World.h"
#include "srm/planners/ExplorationStrategy.h"

namespace
{
    struct MapsOptions
    {
        double resolution{0.05};
        std::string renderDir;
        std::string exportDir;
        int scale{2};
    };

    int runMaps(const MapsOptions &options)
    {
        namespace ev = srm::evaluation;
        if (!options.renderDir.empty())
            std::filesystem::create_directories(options.renderDir);
        if (!options.exportDir.empty())
            std::filesystem::create_directories(options.exportDir);
        std::printf("%-6s %-10s %8s %10s %10s %6s %12s  %s\n", "map", "cells", "res[m]", "footprint", "free[m2]",
                    "rooms", "connections", "description");
        for (const auto &name : ev::embeddedMapNames())
        {
            const ev::RenderedMap rendered = ev::renderEmbeddedMap(name, options.resolution);
            const ev::MapStatistics stats = ev::computeStatistics(rendered);
            const auto &g = rendered.map.geometry;
            const std::string cells = std::to_string(g.width) + "x" + std::to_string(g.height);
            std::printf("%-6s %-10s %8.3f %10.1f %10.1f %6zu %12zu  %s\n", name.c_str(), cells.c_str(), g.resolution,
                        rendered.footprintArea, stats.freeArea, stats.roomCount, stats.connectionCount,
                        rendered.description.c_str());
            if (!options.renderDir.empty())
            {
                ev::PreviewOptions preview;
                preview.scale = options.scale;
                const auto path = (std::filesystem::path(options.renderDir) / (name + ".png")).string();
                ev::previewCanvas(rendered, preview).save(path);
            }
            if (!options.exportDir.empty())
            {
                const std::filesystem::path dir(options.exportDir);
                srm::saveMap((dir / (name + ".yaml")).string(), rendered.map);
                srm::saveLabelMap((dir / (name + "_labels.yaml")).string(), rendered.labels);
            }
        }
        if (!options.renderDir.empty())
            std::printf("previews written to %s\n", options.renderDir.c_str());
        if (!options.exportDir.empty())
            std::printf("map_server maps and label layers written to %s\n", options.exportDir.c_str());
        return 0;
    }

    namespace ev = srm::evaluation;

    /** Options shared by `explore` and `compare`. */
    struct ExploreOptions
    {
        std::string map{"map3"};
        std::string labels;
        double resolution{0.05};
        std::string strategy{"srm"};
        std::string strategies{"srm,nearest,maxent,combined"};
        std::string planner;
        std::string labeller;
        std::string start;
        unsigned int seed{1};
        unsigned int seeds{1};
        std::string out;
        double timeLimit{3600.0};
        int frames{12};
        int scale{2};
        bool noOptimize{false};
        bool optimize{false};
        bool noCompute{false};
        bool quiet{false};
        bool noReference{false};
        double lambda{0.2};
        double decisionLambda{1.0};
        double planningTime{-1.0};     // < 0: ExplorationOptions' default
        double neighbourRadius{-1.0};  // < 0: the default of ExplorationOptions::roadMap
        int maxNeighbours{-1};
    };

    /** The world of --map: an embedded map by name (rendered at --resolution, with its label layer and start), or
        a map_server YAML (with --labels, its label layer). */
    ev::World loadWorld(const ExploreOptions &o)
    {
        try
        {
            return ev::loadMapArgument(o.map, o.resolution, o.labels);
        }
        catch (const srm::InvalidArgument &e)
        {
            throw srm::InvalidArgument(std::string("--map: ") + e.what());
        }
    }

    std::optional<srm::Pose2D> parseStart(const std::string &text)
    {
        if (text.empty())
            return std::nullopt;
        std::vector<double> v;
        std::stringstream in(text);
        std::string item;
        while (std::getline(in, item, ','))
        {
            std::size_t used = 0;
            double x = 0.0;
            try
            {
                x = std::stod(item, &used);
            }
            catch (const std::exception &)
            {
                used = 0;
            }
            if (used == 0 || used != item.size() || !std::isfinite(x))
                throw srm::InvalidArgument("--start: '" + text + "' is not X,Y or X,Y,YAW (numbers in m and rad)");
            v.push_back(x);
        }
        if (v.size() != 2 && v.size() != 3)
            throw srm::InvalidArgument("--start: '" + text + "' is not X,Y or X,Y,YAW (numbers in m and rad)");
        return srm::Pose2D{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
    }

    ev::ExplorationOptions explorationOptions(const ExploreOptions &o, const std::string &strategy, unsigned int seed)
    {
        ev::ExplorationOptions e;
        e.strategy = strategy;
        e.planner = o.planner;
        e.labeller = o.labeller;
        e.seed = seed;
        e.missionTimeLimit = o.timeLimit;
        e.lambda = o.lambda;
        e.decisionLambda = o.decisionLambda;
        e.start = parseStart(o.start);
        e.countComputeTime = !o.noCompute;
        if (o.planningTime > 0.0)
            e.planningTime = o.planningTime;
        if (o.neighbourRadius >= 0.0)
            e.roadMap.neighbourRadius = o.neighbourRadius;
        if (o.maxNeighbours >= 0)
            e.roadMap.maxNeighbours = o.maxNeighbours;
        if (o.noOptimize)
            e.optimize = false;
        if (o.optimize)
            e.optimize = true;
        srm::planners::createStrategy(strategy);  // unknown names fail here, naming the known ones
        e.validate();
        return e;
    }

    /** A fresh temporary folder next to \a dir; the caller renames it into place. */
    std::filesystem::path temporaryNextTo(const std::filesystem::path &dir)
    {
        namespace fs = std::filesystem;
        const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
        fs::create_directories(parent);
        for (int i = 0;; ++i)
        {
            const fs::path t = parent / ("." + dir.filename().string() + ".tmp" + std::to_string(i));
            if (!fs::exists(t))
            {
                fs::create_directories(t);
                return t;
            }
        }
    }

    /** True when \a dir may be replaced by an output: missing, an empty folder, or an earlier output (it holds
        metrics.json or summary.csv). */
    bool replaceable(const std::filesystem::path &dir)
    {
        namespace fs = std::filesystem;
        return !fs::exists(dir) || (fs::is_directory(dir) && (fs::is_empty(dir) || fs::exists(dir / "metrics.json") ||
                                                              fs::exists(dir / "summary.csv")));
    }

    /** Refuse an --out that exists and is neither an empty folder nor an earlier output, before any work. */
    void checkOutFolder(const std::filesystem::path &dir)
    {
        if (!replaceable(dir))
            throw srm::FileError(dir.string(), "",
                                 "the --out folder exists and is not empty nor an earlier srm output; not replaced");
    }

    /** Move \a tmp to \a dir. An existing \a dir is replaced only when it is empty or an earlier output (it holds
        metrics.json or summary.csv). */
    void commitFolder(const std::filesystem::path &tmp, const std::filesystem::path &dir)
    {
        namespace fs = std::filesystem;
        if (!replaceable(dir))
        {
            fs::remove_all(tmp);
            checkOutFolder(dir);  // throws, naming the folder
        }
        if (fs::exists(dir))
            fs::remove_all(dir);
        fs::rename(tmp, dir);
    }

    struct RunSummary
    {
        ev::ExplorationMetrics metrics;
        std::size_t trajectoryCollisions{0};
    };

    /** One run into \a dir (a folder that is then complete): metrics.json, timeseries.csv, trajectory.csv,
        decisions.csv, final.png and frames/. */
    RunSummary exploreInto(const ev::World &world, const ev::ExplorationOptions &options, const std::filesystem::path &dir,
                           const ExploreOptions &o, std::optional<double> reference, const std::string &prefix)
    {
        namespace fs = std::filesystem;
        ev::Exploration exploration(world, options);
        fs::create_directories(dir / "frames");
        int frame = 0;
        double nextFrame = 0.0;
        const double frameEvery = o.frames > 0 ? 1.0 / o.frames : 2.0;
        auto progress = [&](const ev::Exploration &e)
        {
            const auto &r = e.result();
            const auto &s = r.timeSeries.back();
            if (!o.quiet)
                std::fprintf(stderr, "\r%s t %7.1f s  path %6.1f m  coverage %5.1f %%  H %9.0f bits  decisions %4zu ",
                             prefix.c_str(), s.missionTime, s.pathLength, 100.0 * s.coverage, s.entropy,
                             r.decisions.size());
            if (o.frames > 0 && s.coverage >= nextFrame)
            {
                char name[64];
                std::snprintf(name, sizeof name, "frame_%03d.png", frame++);
                ev::renderExploration(e, o.scale).save((dir / "frames" / name).string());
                nextFrame = s.coverage + frameEvery;
            }
        };
        const ev::ExplorationResult &result = exploration.run(progress);
        if (!o.quiet)
            std::fprintf(stderr, "\n");
        if (o.frames > 0)
        {
            char name[64];
            std::snprintf(name, sizeof name, "frame_%03d.png", frame);
            ev::renderExploration(exploration, o.scale).save((dir / "frames" / name).string());
        }
        ev::renderExploration(exploration, o.scale).save((dir / "final.png").string());
        ev::writeMetricsJson((dir / "metrics.json").string(), result, reference);
        ev::writeTimeSeriesCsv((dir / "timeseries.csv").string(), result);
        ev::writeTrajectoryCsv((dir / "trajectory.csv").string(), result);
        ev::writeDecisionsCsv((dir / "decisions.csv").string(), result);
        RunSummary summary;
        summary.metrics = result.metrics;
        summary.trajectoryCollisions = ev::countTrajectoryCollisions(world, result.trajectory, options.robot.radius);
        return summary;
    }

    std::optional<double> referenceLength(const ev::World &world, const ev::ExplorationOptions &options,
                                       const ExploreOptions &o)
    {
        if (o.noReference)
            return std::nullopt;
        // The start exactly as the run resolves it, with the run's own check.
        const srm::Pose2D start = ev::explorationStart(world, options);
        if (!world.discFits(srm::Position(start.x, start.y), options.robot.radius))
            throw srm::InvalidArgument("--start (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                                       "): a robot of radius " + std::to_string(options.robot.radius) +
                                       " m does not fit there in map '" + world.name() +
                                       "' (inside or touching a wall, or outside the map)");
        const ev::ReferenceTour reference = ev::computeReferenceTour(
            world, srm::Position(start.x, start.y), ev::ReferenceTourOptions::fromLaser(options.laser, options.robot.radius));
        return reference.tourLength;
    }

    void printHeader()
    {
        std::printf("%-9s %-10s %5s %10s %10s %10s %9s %9s %8s %9s  %s\n", "strategy", "planner", "seed", "path[m]",
                    "mission[s]", "travel[s]", "compute[s]", "coverage", "/ref", "decisions", "stop");
    }

    void printRow(const RunSummary &r, std::optional<double> reference)
    {
        const auto &m = r.metrics;
        const double ratio = reference && *reference > 0.0 ? m.pathLength / *reference : std::nan("");
        std::printf("%-9s %-10s %5u %10.1f %10.1f %10.1f %9.2f %8.1f%% %8.2f %9zu  %s%s\n", m.strategy.c_str(),
                    m.planner.c_str(), static_cast<unsigned int>(m.seed), m.pathLength, m.missionTime, m.travelTime,
                    m.computeTime, 100.0 * m.coverage, ratio, m.decisions, m.stopReason.c_str(),
                    r.trajectoryCollisions > 0 ? " COLLISIONS" : "");
    }

    int runExplore(const ExploreOptions &o)
    {
        namespace fs = std::filesystem;
        if (o.out.empty())
            throw srm::InvalidArgument("--out is required");
        checkOutFolder(o.out);
        const ev::World world = loadWorld(o);
        const ev::ExplorationOptions options = explorationOptions(o, o.strategy, o.seed);
        const std::optional<double> reference = referenceLength(world, options, o);
        const fs::path dir(o.out);
        const fs::path tmp = temporaryNextTo(dir);
        try
        {
            const RunSummary r = exploreInto(world, options, tmp, o, reference, "[" + o.strategy + "]");
            commitFolder(tmp, dir);
            printHeader();
            printRow(r, reference);
            std::printf("results written to %s\n", dir.string().c_str());
            return r.trajectoryCollisions > 0 ? 3 : 0;
        }
        catch (...)
        {
            std::error_code ignored;
            fs::remove_all(tmp, ignored);
            throw;
        }
    }

    std::vector<std::string> splitList(const std::string &text)
    {
        std::vector<std::string> out;
        std::stringstream in(text);
        std::string item;
        while (std::getline(in, item, ','))
            if (!item.empty())
                out.push_back(item);
        if (out.empty())
            throw srm::InvalidArgument("--strategies: '" + text + "' names no strategy");
        return out;
    }

    int runCompare(const ExploreOptions &o)
    {
        namespace fs = std::filesystem;
        if (o.out.empty())
            throw srm::InvalidArgument("--out is required");
        if (o.seeds < 1)
            throw srm::InvalidArgument("--seeds must be >= 1, got 0");
        checkOutFolder(o.out);
        const ev::World world = loadWorld(o);
        const std::vector<std::string> strategies = splitList(o.strategies);
        for (const auto &s : strategies)
            explorationOptions(o, s, o.seed);  // check every name before the first run
        const std::optional<double> reference = referenceLength(world, explorationOptions(o, strategies.front(), o.seed), o);
        if (reference)
            std::printf("map %s: reference tour %.1f m (full-knowledge reference, see ReferenceTour.h)\n", world.name().c_str(),
                        *reference);
        const fs::path dir(o.out);
        const fs::path tmp = temporaryNextTo(dir);
        try
        {
            std::vector<RunSummary> runs;
            std::ostringstream csv;
            csv << "strategy,planner,seed,path_length_m,mission_time_s,travel_time_s,compute_time_s,coverage,"
                   "reference_path_length_m,path_over_reference,decisions,finished,stop_reason,collisions\n";
            for (const auto &s : strategies)
                for (unsigned int k = 0; k < o.seeds; ++k)
                {
                    const unsigned int seed = o.seed + k;
                    const auto options = explorationOptions(o, s, seed);
                    const fs::path runDir = tmp / (s + "_seed" + std::to_string(seed));
                    runs.push_back(exploreInto(world, options, runDir, o, reference, "[" + s + " seed " + std::to_string(seed) + "]"));
                    const auto &m = runs.back().metrics;
                    csv << m.strategy << ',' << m.planner << ',' << m.seed << ',' << m.pathLength << ','
                        << m.missionTime << ',' << m.travelTime << ',' << m.computeTime << ',' << m.coverage << ','
                        << (reference ? *reference : std::nan("")) << ','
                        << (reference && *reference > 0 ? m.pathLength / *reference : std::nan("")) << ',' << m.decisions
                        << ',' << (m.finished ? "true" : "false") << ',' << m.stopReason << ','
                        << runs.back().trajectoryCollisions << '\n';
                }
            srm::writeFileAtomically((tmp / "summary.csv").string(), csv.str());
            commitFolder(tmp, dir);
            std::printf("\n");
            printHeader();
            bool collided = false;
            for (const auto &r : runs)
            {
                printRow(r, reference);
                collided = collided || r.trajectoryCollisions > 0;
            }
            std::printf("results written to %s (summary.csv, one folder per run)\n", dir.string().c_str());
            return collided ? 3 : 0;
        }
        catch (...)
        {
            std::error_code ignored;
            fs::remove_all(tmp, ignored);
            throw;
        }
    }

    void addExploreOptions(CLI::App *cmd, ExploreOptions &o, bool compare)
    {
        cmd->add_option("--map", o.map,
                        "An embedded test map (map1..map4), a tiling of one joined by corridors (tiled:MAP:CxR, e.g. "
                        "tiled:map3:2x2) or a ROS map_server YAML (unknown cells of a map without a label layer count "
                        "as obstacles)")
            ->capture_default_str();
        cmd->add_option("--labels", o.labels, "Ground-truth label layer YAML for a map_server map (srm maps --export)");
        cmd->add_option("--resolution", o.resolution, "Resolution the embedded maps are rendered at [m/cell]")
            ->check(CLI::Range(0.02, 0.5))
            ->capture_default_str();
        if (compare)
        {
            cmd->add_option("--strategies", o.strategies, "Comma-separated strategies: srm, nearest, maxent, combined")
                ->capture_default_str();
            cmd->add_option("--seeds", o.seeds, "Runs per strategy, with seeds --seed, --seed + 1, ...")
                ->check(CLI::Range(1u, 1000u))
                ->capture_default_str();
        }
        else
            cmd->add_option("--strategy", o.strategy, "srm (hierarchical, the paper's), nearest (nearest frontier), "
                                                      "maxent (max entropy) or combined (gamma1 I - gamma2 cost)")
                ->capture_default_str();
        cmd->add_option("--planner", o.planner,
                        "Path planner: srm (SRM planner on the road map), grid (Dijkstra on the grid, shortcut), "
                        "rrtstar, rrtconnect, rrt or prmstar (OMPL on the grid); default: the strategy's own (srm for srm, "
                        "grid for nearest and maxent, rrtstar for combined)");
        cmd->add_option("--labeller", o.labeller,
                        "Semantic labeller: ground-truth or geometric; default ground-truth when the map has labels");
        cmd->add_option("--seed", o.seed, "Seed of the run (laser noise, sampling, planners, CEM)")->capture_default_str();
        cmd->add_option("--out", o.out, "Output folder (created; replaced when it holds an earlier output)")->required();
        cmd->add_option("--start", o.start,
                        "Start pose X,Y[,YAW] [m, rad]; default the map's start, or the free cell nearest the centre of "
                        "the largest region where the robot fits with its clearance margins");
        cmd->add_option("--time-limit", o.timeLimit, "Mission time limit [s]")
            ->check(CLI::Range(1.0, 1e6))
            ->capture_default_str();
        cmd->add_option("--frames", o.frames, "Frames to render over the run (0: none), into OUT/frames")
            ->check(CLI::Range(0, 200))
            ->capture_default_str();
        cmd->add_option("--scale", o.scale, "Pixels per cell of the pictures")->check(CLI::Range(1, 8))->capture_default_str();
        cmd->add_option("--lambda", o.lambda, "lambda of the path reward I exp(-lambda l) CEM maximises [1/m]")
            ->check(CLI::Range(0.0, 100.0))
            ->capture_default_str();
        cmd->add_option("--decision-lambda", o.decisionLambda,
                        "lambda of the srm strategy's Case 2 decision I(P_opt) exp(-lambda l(P_opt)) [1/m]")
            ->check(CLI::Range(0.0, 100.0))
            ->capture_default_str();
        cmd->add_option("--planning-time", o.planningTime,
                        "Wall-clock cap of one path query [s] (the sampling planners use all of it); default 1")
            ->check(CLI::Range(0.01, 60.0));
        cmd->add_option("--roadmap-neighbour-radius", o.neighbourRadius,
                        "Road-map growth: a new vertex also connects to up to --roadmap-neighbours vertices within this "
                        "distance [m] (0: Alg. 1's single edge only); default 6")
            ->check(CLI::Range(0.0, 100.0));
        cmd->add_option("--roadmap-neighbours", o.maxNeighbours,
                        "Road-map growth: at most this many neighbour edges per new vertex; default 12")
            ->check(CLI::Range(1, 64));
        cmd->add_flag("--no-optimize", o.noOptimize, "Do not refine paths with CEM (srm refines them by default)");
        cmd->add_flag("--optimize", o.optimize, "Refine every strategy's paths with CEM");
        cmd->add_flag("--no-compute-time", o.noCompute,
                      "Leave the measured computation time out of the mission time (travel time only)");
        cmd->add_flag("--no-reference,--no-oracle", o.noReference, "Skip the full-knowledge reference tour (--no-oracle: its former name)");
        cmd->add_flag("--quiet", o.quiet, "No progress line on stderr");
    }
}  // namespace

int main(int argc, char **argv)
{
    CLI::App app{"SRM toolkit: semantic road maps for autonomous exploration of indoor environments"};
    app.require_subcommand(1);

    MapsOptions maps;
    auto *mapsCmd = app.add_subcommand("maps", "List the embedded test maps (map1..map4) with their statistics: size "
                                               "in cells, resolution, footprint and free area [m^2], rooms and "
                                               "connections; optionally render PNG previews");
    mapsCmd->add_option("--resolution", maps.resolution, "Rendering resolution [m/cell]")
        ->check(CLI::Range(0.005, 1.0))
        ->capture_default_str();
    mapsCmd->add_option("--render", maps.renderDir, "Write one preview PNG per map into this folder");
    mapsCmd->add_option("--export", maps.exportDir,
                        "Write each map as a ROS map_server map (NAME.yaml + NAME.pgm) and its ground-truth label "
                        "layer (NAME_labels.yaml + NAME_labels.pgm) into this folder");
    mapsCmd->add_option("--scale", maps.scale, "Pixels per cell in the previews")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();

    ExploreOptions explore;
    auto *exploreCmd = app.add_subcommand(
        "explore", "Explore a map with one strategy: writes OUT/metrics.json, timeseries.csv, trajectory.csv, "
                   "decisions.csv, final.png and frames/ (a progress line goes to stderr)");
    addExploreOptions(exploreCmd, explore, false);
    ExploreOptions compare;
    compare.frames = 0;
    auto *compareCmd = app.add_subcommand(
        "compare", "Explore a map with several strategies and seeds side by side and print a table (path length, "
                   "mission time, coverage, ratio to the reference tour); writes OUT/summary.csv and one folder per run");
    addExploreOptions(compareCmd, compare, true);

    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        return app.exit(e);
    }

    try
    {
        ompl::msg::setLogLevel(std::getenv("SRM_OMPL_LOG") != nullptr ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
        if (mapsCmd->parsed())
            return runMaps(maps);
        if (exploreCmd->parsed())
            return runExplore(explore);
        if (compareCmd->parsed())
            return runCompare(compare);
    }
    catch (const srm::Exception &e)
    {
        std::cerr << "srm: " << e.what() << "\n";
        return 1;
    }
    catch (const std::exception &e)
    {
        std::cerr << "srm: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
