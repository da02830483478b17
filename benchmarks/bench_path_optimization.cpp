/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Informative path optimization side by side (the paper's Sec. IV-C and Fig. 9): sparse paths P_hat are A* paths on
// the road maps of the four test maps, partly explored along the fixed scripted tour (ScriptedTour + TourRecorder) to
// a few tour fractions; from the robot's vertex to vertices that see a frontier cluster, and between random vertices
// some metres apart. On each, in one run and on the same partial map, the same robot and the same reward C(P):
//   input     P_hat itself;
//   shortcut  OMPL's PathSimplifier::simplifyMax() (shortcutting + B-spline smoothing): the shortest path satisfying
//             the constraints, the black line of Fig. 9(a);
//   nlopt     NLoptPathOptimizer (COBYLA), CEM's baseline;
//   cem       CEMPathOptimizer.
// Reported per method: information gathered I(P, t) [bits] (exact evaluation), length [m], reward C [bits] and
// computation time [ms] (the optimizers' time includes building the PathReward on the map of that moment, as a robot
// would); median and interquartile range over the paths, the ratio of every method's information to the shortest
// path's on the same query, and the optimizers' time against the travel time of their path at the robot's speed.
//
//   build/bin/bench_path_optimization [--paths N] [--maps map1,...] [--fractions 0.2,0.45,0.7] [--seed S]
//       [--lambda L] [--speed V] [--time-limit T] [--cem-samples K] [--cem-iterations K] [--cem-stddev S]
//       [--cem-elite R] [--cem-relax SWEEPS] [--max-segment D] [--max-turn A] [--min-distance D] [--csv FILE]
//       [--figure-dir DIR] [--figure-case K]         (--help lists them with their ranges and defaults)
//
// --figure-dir DIR writes, for one case (by default the one whose CEM information ratio is the median one; or
// --figure-case K, the path index of the CSV), the partial map (case_grid.txt, case_meta.txt), the four paths
// (case_paths.csv) and the optimizers' best reward after every iteration (case_convergence.csv), which
// scripts/plot_path_optimization.py turns into the Fig. 9 PNGs.//
// The program's parts: PathOptimizationBench.h (options, cases), PathOptimizationReport.cpp (the summary table and the
// figure case's files); this file: the command line (CLI11) and the cases.

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/optimization/CEMPathOptimizer.h"
#include "srm/optimization/NLoptPathOptimizer.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

#include "CliChecks.h"
#include "PathOptimizationBench.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ev = srm::evaluation;
namespace so = srm::optimization;
using srm::Position;
using namespace srm::benchmarks::pathopt;

namespace
{
    double seconds(ompl::time::point start)
    {
        return ompl::time::seconds(ompl::time::now() - start);
    }

    /** \brief Every state valid and every segment valid under the setup's checkers. */
    bool pathValid(const ob::SpaceInformationPtr &si, const og::PathGeometric &p)
    {
        for (unsigned int i = 0; i < p.getStateCount(); ++i)
            if (!si->isValid(p.getState(i)))
                return false;
        for (unsigned int i = 0; i + 1 < p.getStateCount(); ++i)
            if (!si->checkMotion(p.getState(i), p.getState(i + 1)))
                return false;
        return true;
    }

    og::PathGeometric toPath(const ob::SpaceInformationPtr &si, const std::vector<Position> &points)
    {
        og::PathGeometric p(si);
        for (const Position &x : points)
            p.append(srm::planners::toState(si->getStateSpace(), x).get());
        return p;
    }

    /** \brief "%g" of \a v, for the defaults --help shows. */
    std::string text(double v)
    {
        std::ostringstream s;
        s << v;
        return s.str();
    }

    /** \brief The options of the command line (CLI11). \return the exit code when the program is to stop now (0 after
        --help, 2 for bad options, with a message on stderr), std::nullopt otherwise. */
    std::optional<int> parseOptions(int argc, char **argv, Options &opt)
    {
        using srm::benchmarks::finiteNumber;
        using srm::benchmarks::integerIn;
        constexpr double inf = std::numeric_limits<double>::infinity();
        const so::CEMOptions cem;
        CLI::App app{"Informative path optimization side by side (the paper's Fig. 9): the input road-map path, OMPL's "
                     "PathSimplifier, NLopt (COBYLA) and CEM on the same partial maps and reward"};
        app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // the last value counts
        app.add_option("--paths", opt.paths, "Paths in all (spread over the maps and tour fractions)")
            ->transform(integerIn(1, INT_MAX))
            ->capture_default_str();
        app.add_option("--maps", opt.maps, "Embedded maps")
            ->delimiter(',')
            ->check(srm::benchmarks::embeddedMap)
            ->capture_default_str();
        app.add_option("--fractions", opt.fractions, "Tour fractions of the partial maps")
            ->delimiter(',')
            ->transform(finiteNumber(0.0, 1.0, true, false))
            ->capture_default_str();
        app.add_option("--seed", opt.seed, "Seed of the laser noise, the query choice, CEM and OMPL's RNG")
            ->transform(integerIn(0, INT_MAX))
            ->capture_default_str();
        app.add_option("--lambda", opt.lambda, "Reward's weight of the path length [bits/m]")
            ->transform(finiteNumber(0.0))
            ->capture_default_str();
        app.add_option("--speed", opt.speed, "Robot speed for the travel time [m/s]")
            ->transform(finiteNumber(0.0, inf, true))
            ->capture_default_str();
        app.add_option("--time-limit", opt.timeLimit, "Time limit per optimizer and path [s]")
            ->transform(finiteNumber(0.0, inf, true))
            ->capture_default_str();
        app.add_option("--cem-samples", opt.cemSamples, "CEM's samples per iteration")
            ->transform(integerIn(2, INT_MAX))
            ->default_str(std::to_string(cem.samplesPerIteration));
        app.add_option("--cem-iterations", opt.cemIterations, "CEM's iterations")
            ->transform(integerIn(1, INT_MAX))
            ->default_str(std::to_string(cem.iterations));
        app.add_option("--cem-stddev", opt.cemStdDev, "CEM's initial standard deviation [m]")
            ->transform(finiteNumber(0.0, inf, true))
            ->default_str(text(cem.initialStdDev));
        app.add_option("--cem-elite", opt.cemElite, "CEM's elite fraction")
            ->transform(finiteNumber(0.0, 1.0, true, false))
            ->default_str(text(cem.eliteFraction));
        app.add_option("--cem-relax", opt.cemRelax, "CEM's relaxation sweeps")
            ->transform(integerIn(0, INT_MAX))
            ->default_str(std::to_string(cem.relaxationSweeps));
        app.add_option("--max-segment", opt.maxSegment, "Segment subdivision of CEM and NLopt [m]")
            ->transform(finiteNumber(0.0))
            ->default_str(text(cem.maxSegmentLength));
        app.add_option("--max-turn", opt.maxTurn, "Turning limit of CEM and NLopt [rad]")
            ->transform(finiteNumber(0.0, M_PI))
            ->default_str(text(cem.maxTurningAngle));
        app.add_option("--min-distance", opt.minDistance, "Least distance between a path's ends [m]")
            ->transform(finiteNumber(0.0, opt.maxDistance, false, true))
            ->capture_default_str();
        app.add_option("--csv", opt.csv, "One row per path (written to FILE.tmp, then renamed)")
            ->check(srm::benchmarks::nonEmpty);
        app.add_option("--figure-dir", opt.figureDir, "Folder of the figure case's files")
            ->check(srm::benchmarks::nonEmpty);
        app.add_option("--figure-case", opt.figureCase,
                       "Path index (of the CSV) of the figure case (default: the typical one)")
            ->transform(integerIn(0, INT_MAX));
        try
        {
            app.parse(argc, argv);
        }
        catch (const CLI::ParseError &e)
        {
            return app.exit(e) == 0 ? 0 : 2;
        }
        if (opt.maps.empty() || opt.fractions.empty())
        {
            std::fprintf(stderr, "%s: --maps and --fractions need at least one value\n", argv[0]);
            return 2;
        }
        std::sort(opt.fractions.begin(), opt.fractions.end());
        return std::nullopt;
    }
}  // namespace

int main(int argc, char **argv)
{
    Options opt;
    if (const std::optional<int> rc = parseOptions(argc, argv, opt))
        return *rc;

    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(opt.seed);  // PathSimplifier's own RNG

    so::PathRewardOptions rewardOptions;
    rewardOptions.lambda = opt.lambda;
    // The reward's sensor is the tour's laser: full circle, 8 m (LaserConfig's defaults).
    const ev::LaserConfig laser;
    rewardOptions.rays.fov = laser.fov;
    rewardOptions.rays.maxRange = laser.maxRange;
    so::CEMOptions cemOptions;
    if (opt.cemSamples > 0)
        cemOptions.samplesPerIteration = static_cast<unsigned int>(opt.cemSamples);
    if (opt.cemIterations > 0)
        cemOptions.iterations = static_cast<unsigned int>(opt.cemIterations);
    if (opt.cemStdDev > 0.0)
        cemOptions.initialStdDev = opt.cemStdDev;
    if (opt.cemElite > 0.0)
        cemOptions.eliteFraction = opt.cemElite;
    so::NLoptOptions nloptOptions;
    if (opt.maxSegment >= 0.0)
    {
        cemOptions.maxSegmentLength = opt.maxSegment;
        nloptOptions.maxSegmentLength = opt.maxSegment;
    }
    if (opt.cemRelax >= 0)
        cemOptions.relaxationSweeps = static_cast<unsigned int>(opt.cemRelax);
    if (opt.maxTurn >= 0.0)
    {
        cemOptions.maxTurningAngle = opt.maxTurn;
        nloptOptions.maxTurningAngle = opt.maxTurn;
    }
    cemOptions.seed = opt.seed;
    try
    {
        rewardOptions.validate();
        cemOptions.validate();
        nloptOptions.validate();
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
        return 2;
    }

    std::ofstream csv;
    if (!opt.csv.empty())
    {
        csv.open(opt.csv + ".tmp");  // renamed when complete: no half-written file
        if (!csv)
        {
            std::fprintf(stderr, "%s: cannot write %s\n", argv[0], opt.csv.c_str());
            return 1;
        }
        csv << "path,map,fraction,kind,vertices";
        for (const char *m : kMethodNames)
            csv << ',' << m << "_information," << m << "_length," << m << "_reward," << m << "_time_ms," << m
                << "_max_turn";
        csv << ",cem_iterations,cem_accepted,cem_rejected,cem_rejected_length,cem_rejected_turning,"
               "cem_rejected_state,cem_rejected_motion,cem_converged,cem_improved,nlopt_evaluations,nlopt_improved\n";
    }

    const std::size_t snapshotsTotal = opt.maps.size() * opt.fractions.size();
    const auto perSnapshot = static_cast<int>((static_cast<std::size_t>(opt.paths) + snapshotsTotal - 1) / snapshotsTotal);
    std::printf("Informative path optimization on road-map paths of partly explored test maps (%zu maps x %zu tour "
                "fractions, up to %d paths each; lambda %.3g /m, scans every %.2g m, %.0f m full-circle sensor, robot "
                "radius %.2f m, time limit %.3g s per optimizer; CEM %u samples x %u iterations, rho %.2g, sigma0 "
                "%.2g m, %u relaxation sweeps, segment subdivision %.2g m; turning limit %.3g rad)\n\n",
                opt.maps.size(), opt.fractions.size(), perSnapshot, opt.lambda, rewardOptions.scanSpacing,
                rewardOptions.rays.maxRange, opt.robotRadius, opt.timeLimit, cemOptions.samplesPerIteration,
                cemOptions.iterations, cemOptions.eliteFraction, cemOptions.initialStdDev,
                cemOptions.relaxationSweeps, cemOptions.maxSegmentLength, cemOptions.maxTurningAngle);

    std::vector<Case> cases;
    std::vector<srm::OccupancyGrid> snapshotGrids;
    std::vector<std::size_t> snapshotMap;
    std::vector<ev::RenderedMap> truths;
    ompl::RNG rng(opt.seed * 7919u + 13u);
    std::mt19937 shuffleEngine(opt.seed);
    for (std::size_t mi = 0; mi < opt.maps.size(); ++mi)
    {
        const std::string &name = opt.maps[mi];
        truths.push_back(ev::renderEmbeddedMap(name, 0.05));
        const ev::RenderedMap &rendered = truths.back();
        const ev::World world(rendered.map, rendered.labels, rendered.name, rendered.start);
        const ev::ScriptedTour tour(world);
        ev::TourRecorderOptions recorderOptions;
        recorderOptions.laser = laser;
        recorderOptions.seed = opt.seed;
        recorderOptions.roadMap.bridgeRadius = opt.bridgeRadius;
        recorderOptions.robotRadius = opt.robotRadius;
        recorderOptions.growthMargin = opt.growthMargin;
        ev::TourRecorder recorder(world, tour, recorderOptions);
        for (const double fraction : opt.fractions)
        {
            recorder.runTo(fraction);
            const srm::OccupancyGrid &grid = recorder.grid();
            snapshotGrids.push_back(grid);
            snapshotMap.push_back(mi);
            const std::size_t snapshot = snapshotGrids.size() - 1;
            auto ss = srm::planners::makeGridSetup(srm::planners::GridMap::view(grid, recorder.field()),
                                                   opt.robotRadius);
            const ob::SpaceInformationPtr si = ss->getSpaceInformation();
            srm::RoadMap &rm = recorder.roadMap();
            const Position robot = recorder.pose().position();

            // Vertices that see a frontier cluster (the SRM detector's gains), as exploration targets.
            auto detector = srm::createFrontierDetector(srm::FrontierMethod::SrmUnpruned);
            const srm::FrontierResult frontiers = detector->detect(grid, rm, robot);
            // The robot's vertex: the nearest one in the largest connected component (lazy deletions split the road
            // map, and the vertex nearest the robot may lie in a small piece).
            if (rm.vertexCount() < 3)
                continue;
            std::vector<std::size_t> componentSize(rm.vertexCount(), 0);
            for (std::size_t v = 0; v < rm.vertexCount(); ++v)
                ++componentSize[rm.component(v)];
            const std::size_t mainComponent = static_cast<std::size_t>(
                std::max_element(componentSize.begin(), componentSize.end()) - componentSize.begin());
            std::optional<std::size_t> robotVertex;
            for (const std::size_t v : rm.nearestK(robot, rm.vertexCount()))
                if (rm.component(v) == mainComponent)
                {
                    robotVertex = v;
                    break;
                }
            if (!robotVertex)
                continue;
            std::vector<std::size_t> frontierVertices;
            for (std::size_t v = 0; v < frontiers.vertexGain.size(); ++v)
            {
                const double d = (rm.vertex(v).position - rm.vertex(*robotVertex).position).norm();
                if (frontiers.vertexGain[v] > 0.0 && d >= opt.minDistance && d <= opt.maxDistance &&
                    rm.component(v) == mainComponent)
                    frontierVertices.push_back(v);
            }

            // Half the queries from the robot's vertex to frontier vertices, the others between random vertices.
            int made = 0, attempts = 0, noPath = 0, invalid = 0, frontierMade = 0;
            std::size_t frontierTried = 0;
            std::set<std::pair<std::size_t, std::size_t>> used;
            const int vertexCount = static_cast<int>(rm.vertexCount());
            while (made < perSnapshot && attempts < 200 * perSnapshot && static_cast<int>(cases.size()) < opt.paths)
            {
                ++attempts;
                const bool frontier = attempts % 2 == 1 && frontierMade < (perSnapshot + 1) / 2 &&
                                      frontierTried < frontierVertices.size();
                std::size_t a = 0, b = 0;
                if (frontier)
                {
                    // The frontier vertices in a random order, each tried once.
                    if (frontierTried == 0)
                        std::shuffle(frontierVertices.begin(), frontierVertices.end(), shuffleEngine);
                    a = *robotVertex;
                    b = frontierVertices[frontierTried++];
                }
                else
                {
                    a = static_cast<std::size_t>(rng.uniformInt(0, vertexCount - 1));
                    b = static_cast<std::size_t>(rng.uniformInt(0, vertexCount - 1));
                    const double d = (rm.vertex(a).position - rm.vertex(b).position).norm();
                    if (d < opt.minDistance || d > opt.maxDistance || rm.component(a) != rm.component(b))
                        continue;
                }
                if (a == b || !used.insert({a, b}).second)
                    continue;
                const auto found = rm.findPath(a, b, recorder.segmentChecker());
                if (!found || found->vertices.size() < 3)
                {
                    ++noPath;
                    continue;
                }
                std::vector<Position> points;
                for (const std::size_t v : found->vertices)
                    points.push_back(rm.vertex(v).position);
                const og::PathGeometric sparse = toPath(si, points);
                if (!pathValid(si, sparse))
                {
                    ++invalid;
                    continue;
                }

                Case c;
                c.map = name;
                c.fraction = fraction;
                c.snapshot = snapshot;
                c.kind = frontier ? "frontier" : "random";

                // input
                auto t0 = ompl::time::now();
                const auto inputReward = std::make_shared<so::PathReward>(grid, rewardOptions);
                const double rewardBuildMs = seconds(t0) * 1e3;
                c.m[Input].eval = inputReward->evaluate(sparse);
                c.m[Input].positions = points;

                // shortcut: OMPL's PathSimplifier, shortcutting and smoothing
                og::PathGeometric shortcut = sparse;
                t0 = ompl::time::now();
                og::PathSimplifier(si).simplifyMax(shortcut);
                c.m[Shortcut].timeMs = seconds(t0) * 1e3;
                c.m[Shortcut].positions = srm::planners::pathPositions(shortcut);
                c.m[Shortcut].eval = inputReward->evaluate(shortcut);

                // NLopt, then CEM; each builds its reward on the partial map (timed).
                og::PathGeometric nloptPath = sparse;
                t0 = ompl::time::now();
                {
                    const auto reward = std::make_shared<so::PathReward>(grid, rewardOptions);
                    so::NLoptPathOptimizer nlopt(si, reward, nloptOptions);
                    c.nlopt = nlopt.optimize(nloptPath, ob::timedPlannerTerminationCondition(opt.timeLimit));
                }
                c.m[NLopt].timeMs = seconds(t0) * 1e3;
                c.m[NLopt].positions = srm::planners::pathPositions(nloptPath);
                c.m[NLopt].eval = c.nlopt.output;
                c.m[NLopt].convergence = c.nlopt.bestRewardPerIteration;

                og::PathGeometric cemPath = sparse;
                t0 = ompl::time::now();
                {
                    const auto reward = std::make_shared<so::PathReward>(grid, rewardOptions);
                    so::CEMPathOptimizer cem(si, reward, cemOptions);
                    c.cem = cem.optimize(cemPath, ob::timedPlannerTerminationCondition(opt.timeLimit));
                }
                c.m[Cem].timeMs = seconds(t0) * 1e3;
                c.m[Cem].positions = srm::planners::pathPositions(cemPath);
                c.m[Cem].eval = c.cem.output;
                c.m[Cem].convergence = c.cem.bestRewardPerIteration;
                for (auto &m : c.m)
                    m.maxTurn = so::PathConstraints::maxTurningAngle(m.positions);
                (void)rewardBuildMs;

                if (!pathValid(si, nloptPath) || !pathValid(si, cemPath) || !pathValid(si, shortcut))
                    std::fprintf(stderr, "%s: path %zu: an output path is invalid\n", name.c_str(), cases.size());

                if (csv)
                {
                    csv << cases.size() << ',' << name << ',' << fraction << ',' << c.kind << ','
                        << points.size();
                    for (const auto &m : c.m)
                        csv << ',' << m.eval.information << ',' << m.eval.length << ',' << m.eval.reward << ','
                            << m.timeMs << ',' << m.maxTurn;
                    csv << ',' << c.cem.iterations << ',' << c.cem.samplesAccepted << ',' << c.cem.samplesRejected
                        << ',' << c.cem.rejectedLength << ',' << c.cem.rejectedTurning << ',' << c.cem.rejectedState
                        << ',' << c.cem.rejectedMotion << ',' << c.cem.converged << ',' << c.cem.improved << ','
                        << c.nlopt.iterations << ',' << c.nlopt.improved << '\n';
                }
                cases.push_back(std::move(c));
                ++made;
                frontierMade += frontier ? 1 : 0;
            }
            std::printf("%-5s fraction %.2f: %d paths (|V| %zu, %zu frontier vertices; %d queries without a path of "
                        ">= 3 vertices, %d paths rejected by the motion validator)\n",
                        name.c_str(), fraction, made, rm.vertexCount(), frontierVertices.size(), noPath, invalid);
            std::fflush(stdout);
        }
    }
    if (cases.empty())
    {
        std::fprintf(stderr, "%s: no path found\n", argv[0]);
        return 1;
    }

    const Summary summary = printSummary(cases, opt);

    if (csv)
    {
        csv.close();
        if (std::rename((opt.csv + ".tmp").c_str(), opt.csv.c_str()) != 0)
        {
            std::fprintf(stderr, "%s: cannot rename to %s\n", argv[0], opt.csv.c_str());
            return 1;
        }
    }

    if (!opt.figureDir.empty())
    {
        std::size_t pick = 0;
        if (opt.figureCase >= 0)
        {
            if (static_cast<std::size_t>(opt.figureCase) >= cases.size())
            {
                std::fprintf(stderr, "%s: --figure-case %d: only %zu paths\n", argv[0], opt.figureCase,
                             cases.size());
                return 2;
            }
            pick = static_cast<std::size_t>(opt.figureCase);
        }
        else
            pick = typicalCase(cases, summary);
        const Case &c = cases[pick];
        if (!writeFigureCase(opt.figureDir, c, pick, snapshotGrids[c.snapshot], truths[snapshotMap[c.snapshot]],
                             opt))
        {
            std::fprintf(stderr, "%s: cannot write the figure case into %s\n", argv[0], opt.figureDir.c_str());
            return 1;
        }
        std::printf("figure case: path %zu (%s, fraction %.2f, %s) written to %s\n", pick, c.map.c_str(), c.fraction,
                    c.kind.c_str(), opt.figureDir.c_str());
    }
    return 0;
}
