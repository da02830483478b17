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
//       [--cem-elite R] [--cem-relax SWEEPS] [--max-segment D] [--max-turn A] [--min-distance D] [--csv FILE] [--figure-dir DIR] [--figure-case K]
//
// --figure-dir DIR writes, for one case (by default the one whose CEM information ratio is the median one; or
// --figure-case K, the path index of the CSV), the partial map (case_grid.txt, case_meta.txt), the four paths
// (case_paths.csv) and the optimizers' best reward after every iteration (case_convergence.csv), which
// scripts/plot_path_optimization.py turns into the Fig. 9 PNGs.

#include <algorithm>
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

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ev = srm::evaluation;
namespace so = srm::optimization;
using srm::Position;

namespace
{
    struct Options
    {
        int paths{60};
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::vector<double> fractions{0.2, 0.45, 0.7};
        unsigned int seed{1};
        double lambda{0.2};
        double speed{0.5};
        double timeLimit{10.0};
        int cemSamples{-1};
        int cemIterations{-1};
        double cemStdDev{-1.0};
        double cemElite{-1.0};
        double maxSegment{-1.0};
        double maxTurn{-1.0};
        int cemRelax{-1};
        double minDistance{3.0};
        double maxDistance{15.0};
        double robotRadius{0.2};
        double growthMargin{0.1};
        double bridgeRadius{2.0};
        std::string csv;
        std::string figureDir;
        int figureCase{-1};
    };

    constexpr int kMethods = 4;
    const char *const kMethodNames[kMethods] = {"input", "shortcut", "nlopt", "cem"};
    enum Method
    {
        Input = 0,
        Shortcut = 1,
        NLopt = 2,
        Cem = 3
    };

    struct MethodResult
    {
        so::PathEvaluation eval;
        double timeMs{0.0};
        std::vector<Position> positions;
        std::vector<double> convergence;  // best exact reward after every iteration (optimizers)
        double maxTurn{0.0};
    };

    struct Case
    {
        std::string map;
        double fraction{0.0};
        std::size_t snapshot{0};
        std::string kind;  // "frontier" or "random"
        MethodResult m[kMethods];
        so::PathOptimizationResult cem, nlopt;
    };

    struct Stats
    {
        double median, q1, q3;
    };

    Stats stats(std::vector<double> v)
    {
        if (v.empty())
            return {std::nan(""), std::nan(""), std::nan("")};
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

    void usage(const char *argv0)
    {
        std::fprintf(stderr,
                     "usage: %s [--paths N >= 1] [--maps map1,map2,...] [--fractions F1,F2,... in (0,1]] [--seed S]\n"
                     "          [--lambda L >= 0 /m] [--speed V > 0 m/s] [--time-limit T > 0 s per optimizer]\n"
                     "          [--cem-samples K >= 2] [--cem-iterations K >= 1] [--cem-stddev S > 0 m]\n"
                     "          [--cem-elite R in (0,1]] [--cem-relax SWEEPS >= 0] [--max-segment D >= 0 m]\n"
                     "          [--max-turn A in [0,pi] rad] [--min-distance D >= 0 m]\n"
                     "          [--csv FILE] [--figure-dir DIR] [--figure-case K >= 0]\n",
                     argv0);
    }

    std::vector<std::string> splitList(const std::string &v)
    {
        std::vector<std::string> out;
        std::stringstream ss(v);
        for (std::string s; std::getline(ss, s, ',');)
            if (!s.empty())
                out.push_back(s);
        return out;
    }

    /** \brief std::stod / std::stoi on the whole string (trailing garbage is an error). */
    double parseDouble(const std::string &v)
    {
        std::size_t used = 0;
        const double d = std::stod(v, &used);
        if (used != v.size() || !std::isfinite(d))
            throw std::invalid_argument(v);
        return d;
    }

    int parseInt(const std::string &v)
    {
        std::size_t used = 0;
        const int i = std::stoi(v, &used);
        if (used != v.size())
            throw std::invalid_argument(v);
        return i;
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

    char cellChar(srm::CellState s)
    {
        switch (s)
        {
            case srm::CellState::Free:
                return '.';
            case srm::CellState::Occupied:
                return '#';
            case srm::CellState::Unknown:
                break;
        }
        return '?';
    }

    bool writeFigureCase(const std::string &dir, const Case &c, std::size_t index, const srm::OccupancyGrid &grid,
                         const ev::RenderedMap &truth, const Options &opt)
    {
        const srm::GridGeometry &g = grid.geometry();
        std::ofstream meta(dir + "/case_meta.txt");
        meta << "map " << c.map << "\nfraction " << c.fraction << "\ncase " << index << "\nkind " << c.kind
             << "\nresolution " << g.resolution << "\norigin_x " << g.origin.x() << "\norigin_y " << g.origin.y()
             << "\nwidth " << g.width << "\nheight " << g.height << "\nlambda " << opt.lambda << "\n";
        for (int k = 0; k < kMethods; ++k)
            meta << kMethodNames[k] << "_information " << c.m[k].eval.information << '\n'
                 << kMethodNames[k] << "_length " << c.m[k].eval.length << '\n'
                 << kMethodNames[k] << "_reward " << c.m[k].eval.reward << '\n';
        // The partial map, then the ground truth; row 0 of the file is grid row 0 (the bottom, y = origin_y).
        std::ofstream cells(dir + "/case_grid.txt");
        for (int y = 0; y < g.height; ++y)
        {
            std::string row(static_cast<std::size_t>(g.width), '?');
            for (int x = 0; x < g.width; ++x)
                row[static_cast<std::size_t>(x)] = cellChar(grid.state(srm::Index(x, y)));
            cells << row << '\n';
        }
        std::ofstream gt(dir + "/case_truth.txt");
        const srm::GridGeometry &tg = truth.map.geometry;
        gt << tg.width << ' ' << tg.height << ' ' << tg.resolution << ' ' << tg.origin.x() << ' ' << tg.origin.y()
           << '\n';
        for (int y = 0; y < tg.height; ++y)
        {
            std::string row(static_cast<std::size_t>(tg.width), '?');
            for (int x = 0; x < tg.width; ++x)
                row[static_cast<std::size_t>(x)] = cellChar(truth.map.state(srm::Index(x, y)));
            gt << row << '\n';
        }
        std::ofstream paths(dir + "/case_paths.csv");
        paths << "method,index,x,y\n";
        paths.precision(10);
        for (int k = 0; k < kMethods; ++k)
            for (std::size_t i = 0; i < c.m[k].positions.size(); ++i)
                paths << kMethodNames[k] << ',' << i << ',' << c.m[k].positions[i].x() << ','
                      << c.m[k].positions[i].y() << '\n';
        std::ofstream conv(dir + "/case_convergence.csv");
        conv << "method,iteration,best_reward\n";
        conv.precision(10);
        conv << "input,0," << c.m[Input].eval.reward << "\nshortcut,0," << c.m[Shortcut].eval.reward << '\n';
        for (int k : {NLopt, Cem})
            for (std::size_t i = 0; i < c.m[k].convergence.size(); ++i)
                conv << kMethodNames[k] << ',' << i + 1 << ',' << c.m[k].convergence[i] << '\n';
        return meta.good() && cells.good() && gt.good() && paths.good() && conv.good();
    }
}  // namespace

int main(int argc, char **argv)
{
    Options opt;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h")
        {
            usage(argv[0]);
            return 0;
        }
        if (i + 1 >= argc)
        {
            std::fprintf(stderr, "%s: %s needs a value\n", argv[0], a.c_str());
            usage(argv[0]);
            return 2;
        }
        const std::string v = argv[++i];
        bool ok = true;
        try
        {
            if (a == "--paths")
                ok = (opt.paths = parseInt(v)) >= 1;
            else if (a == "--maps")
                ok = !(opt.maps = splitList(v)).empty();
            else if (a == "--fractions")
            {
                opt.fractions.clear();
                for (const auto &f : splitList(v))
                    opt.fractions.push_back(parseDouble(f));
                ok = !opt.fractions.empty();
                for (const double f : opt.fractions)
                    ok = ok && f > 0.0 && f <= 1.0;
                std::sort(opt.fractions.begin(), opt.fractions.end());
            }
            else if (a == "--seed")
            {
                const int s = parseInt(v);
                ok = s >= 0;
                opt.seed = static_cast<unsigned int>(s);
            }
            else if (a == "--lambda")
                ok = (opt.lambda = parseDouble(v)) >= 0.0;
            else if (a == "--speed")
                ok = (opt.speed = parseDouble(v)) > 0.0;
            else if (a == "--time-limit")
                ok = (opt.timeLimit = parseDouble(v)) > 0.0;
            else if (a == "--cem-samples")
                ok = (opt.cemSamples = parseInt(v)) >= 2;
            else if (a == "--cem-iterations")
                ok = (opt.cemIterations = parseInt(v)) >= 1;
            else if (a == "--cem-stddev")
                ok = (opt.cemStdDev = parseDouble(v)) > 0.0;
            else if (a == "--cem-elite")
                ok = (opt.cemElite = parseDouble(v)) > 0.0 && opt.cemElite <= 1.0;
            else if (a == "--max-segment")
                ok = (opt.maxSegment = parseDouble(v)) >= 0.0;
            else if (a == "--cem-relax")
                ok = (opt.cemRelax = parseInt(v)) >= 0;
            else if (a == "--max-turn")
                ok = (opt.maxTurn = parseDouble(v)) >= 0.0 && opt.maxTurn <= M_PI;
            else if (a == "--min-distance")
                ok = (opt.minDistance = parseDouble(v)) >= 0.0 && opt.minDistance < opt.maxDistance;
            else if (a == "--csv")
                ok = !(opt.csv = v).empty();
            else if (a == "--figure-dir")
                ok = !(opt.figureDir = v).empty();
            else if (a == "--figure-case")
                ok = (opt.figureCase = parseInt(v)) >= 0;
            else
            {
                std::fprintf(stderr, "%s: unknown option %s\n", argv[0], a.c_str());
                usage(argv[0]);
                return 2;
            }
        }
        catch (const std::exception &)
        {
            ok = false;
        }
        if (!ok)
        {
            std::fprintf(stderr, "%s: bad value '%s' for %s\n", argv[0], v.c_str(), a.c_str());
            usage(argv[0]);
            return 2;
        }
    }
    const auto names = ev::embeddedMapNames();
    for (const auto &m : opt.maps)
        if (std::find(names.begin(), names.end(), m) == names.end())
        {
            std::fprintf(stderr, "%s: unknown map '%s' (embedded maps:", argv[0], m.c_str());
            for (const auto &n : names)
                std::fprintf(stderr, " %s", n.c_str());
            std::fprintf(stderr, ")\n");
            return 2;
        }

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

    // Ratios to the shortest path, on queries where the shortest path gathers any information.
    constexpr double kMinInformation = 1.0;  // [bits]
    std::vector<std::size_t> informative;
    for (std::size_t i = 0; i < cases.size(); ++i)
        if (cases[i].m[Shortcut].eval.information >= kMinInformation)
            informative.push_back(i);

    std::printf("\n%zu paths (%zu with at least %.0f bit along the shortest path, used for the ratios); median "
                "[first quartile, third quartile]\n\n",
                cases.size(), informative.size(), kMinInformation);
    std::printf("%-9s | %-24s | %-22s | %-24s | %-24s | %-22s | %-22s\n", "method", "information I [bits]",
                "length l [m]", "reward C [bits]", "time [ms]", "I / I(shortcut)", "l / l(input)");
    auto fmt = [](const Stats &s, const char *f) {
        char buf[96];
        std::snprintf(buf, sizeof buf, f, s.median, s.q1, s.q3);
        return std::string(buf);
    };
    std::vector<Stats> ratioStats(kMethods);
    for (int k = 0; k < kMethods; ++k)
    {
        std::vector<double> info, len, rew, time, ratio, lratio;
        for (const auto &c : cases)
        {
            info.push_back(c.m[k].eval.information);
            len.push_back(c.m[k].eval.length);
            rew.push_back(c.m[k].eval.reward);
            time.push_back(c.m[k].timeMs);
            lratio.push_back(c.m[k].eval.length / c.m[Input].eval.length);
        }
        for (const std::size_t i : informative)
            ratio.push_back(cases[i].m[k].eval.information / cases[i].m[Shortcut].eval.information);
        ratioStats[static_cast<std::size_t>(k)] = stats(ratio);
        std::printf("%-9s | %-24s | %-22s | %-24s | %-24s | %-22s | %-22s\n", kMethodNames[k],
                    fmt(stats(info), "%6.0f [%5.0f, %5.0f]").c_str(), fmt(stats(len), "%5.2f [%5.2f, %5.2f]").c_str(),
                    fmt(stats(rew), "%6.1f [%6.1f, %6.1f]").c_str(),
                    k == Input ? "-" : fmt(stats(time), "%7.1f [%6.1f, %6.1f]").c_str(),
                    fmt(stats(ratio), "%5.3f [%5.3f, %5.3f]").c_str(),
                    fmt(stats(lratio), "%5.3f [%5.3f, %5.3f]").c_str());
    }

    // The aim and per-method summaries.
    std::vector<double> cemTravel, nloptTravel;
    std::size_t cemAbove20 = 0, cemBetterC = 0, cemImproved = 0, nloptImproved = 0, cemBeatsNlopt = 0;
    double worstLengthExcess = -std::numeric_limits<double>::infinity();
    for (const auto &c : cases)
    {
        cemTravel.push_back(c.m[Cem].timeMs * 1e-3 / (c.m[Cem].eval.length / opt.speed));
        nloptTravel.push_back(c.m[NLopt].timeMs * 1e-3 / (c.m[NLopt].eval.length / opt.speed));
        cemBetterC += c.m[Cem].eval.reward < c.m[Shortcut].eval.reward ? 1 : 0;
        cemImproved += c.cem.improved ? 1 : 0;
        nloptImproved += c.nlopt.improved ? 1 : 0;
        cemBeatsNlopt += c.m[Cem].eval.reward < c.m[NLopt].eval.reward ? 1 : 0;
        worstLengthExcess = std::max(worstLengthExcess, c.m[Cem].eval.length - c.m[Input].eval.length);
    }
    for (const std::size_t i : informative)
        cemAbove20 +=
            cases[i].m[Cem].eval.information >= 1.2 * cases[i].m[Shortcut].eval.information ? 1 : 0;
    const Stats ct = stats(cemTravel), nt = stats(nloptTravel);
    std::printf("\ncomputation time / travel time of the optimized path at %.2g m/s: CEM %.4f [%.4f, %.4f], NLopt "
                "%.4f [%.4f, %.4f]\n",
                opt.speed, ct.median, ct.q1, ct.q3, nt.median, nt.q1, nt.q3);
    std::printf("CEM improved the input on %zu/%zu paths (NLopt %zu/%zu); CEM's reward beats the shortest path's on "
                "%zu/%zu and NLopt's on %zu/%zu; CEM >= 1.2 x the shortest path's information on %zu/%zu; "
                "max l(CEM) - l(input) = %.2g m\n",
                cemImproved, cases.size(), nloptImproved, cases.size(), cemBetterC, cases.size(), cemBeatsNlopt,
                cases.size(), cemAbove20, informative.size(), worstLengthExcess);
    const Stats &cr = ratioStats[Cem];
    std::printf("aim (median CEM information >= 1.2 x shortest path, at <= l(P_hat), in a time small next to the "
                "travel time): %s (median ratio %.3f)\n",
                cr.median >= 1.2 && worstLengthExcess <= 1e-9 && ct.median < 0.1 ? "met" : "NOT met", cr.median);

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
        {
            // The informative case whose CEM information ratio is nearest the median: a typical one.
            double bestGap = std::numeric_limits<double>::infinity();
            for (const std::size_t i : informative)
            {
                const double gap = std::abs(
                    cases[i].m[Cem].eval.information / cases[i].m[Shortcut].eval.information - cr.median);
                if (gap < bestGap)
                {
                    bestGap = gap;
                    pick = i;
                }
            }
        }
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
