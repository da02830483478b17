/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// SRM against OMPL's planners with ompl::tools::Benchmark, so that the results land in OMPL's benchmark database
// (ompl_benchmark_statistics, Planner Arena). For each test map, the partial map and road map at a tour fraction
// (TourRecorder, as in srm_vs_rrtstar) give a set of planning problems: queries between road-map vertices at least
// --min-distance apart, which an 8-connected grid search on the partial map proves solvable. Each query is one
// Benchmark experiment per objective mode, with the planners
//   SRM             SRM on the exploration's road map (setRoadMap(); its clear(), which Benchmark calls before
//                   every run, returns to that road map, so every run starts from the same graph)
//   SRM-standalone  SRM growing its own road map from virtual scans (no exploration road map)
//   RRTstar, RRTConnect, PRMstar, LazyPRMstar, BITstar
// all on the same SimpleSetup (partial map, Unknown cells free, the same disc robot, validity checker and motion
// validator). One log per experiment goes to --out DIR (written to NAME.log.tmp, then renamed to NAME.log).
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
// progress (every 50 ms) exists only for runs that last that long. Experiment properties: map, query, mode, tour fraction, reference length, cost threshold, start and goal.
//
//   build/bin/srm_ompl_benchmark [--maps map1,...] [--queries N] [--runs N] [--time S] [--memory MB] [--out DIR] ...
//   (--help lists every option)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
namespace ev = srm::evaluation;
namespace fs = std::filesystem;

namespace
{
    const std::vector<std::string> ALL_PLANNERS{"SRM",        "SRM-standalone", "RRTstar", "RRTConnect",
                                                "PRMstar",    "LazyPRMstar",    "BITstar"};

    struct Options
    {
        std::vector<std::string> maps{"map1", "map2", "map3", "map4"};
        std::vector<std::string> planners{ALL_PLANNERS};
        int queries{5};
        unsigned int runs{10};
        double time{1.0};
        double memory{4096.0};
        double fraction{0.5};
        double minDistance{3.0};
        double threshold{1.0};
        std::string objective{"both"};
        std::string out{"ompl_benchmark_logs"};
        unsigned int seed{1};
        bool simplify{true};
        bool verbose{false};
        double robotRadius{0.2};
        double bridgeRadius{2.0};
        double growthMargin{0.1};
    };

    std::string fmt(double v)
    {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        return buf;
    }

    void printUsage(std::FILE *to, const char *argv0)
    {
        std::fprintf(
            to,
            "usage: %s [options]\n"
            "  --maps a,b,...      embedded maps (default map1,map2,map3,map4)\n"
            "  --queries N         queries per map, N >= 1 (default 5)\n"
            "  --runs N            runs per planner and experiment, N >= 1 (default 10)\n"
            "  --time S            time limit per run [s], > 0 (default 1)\n"
            "  --memory MB         memory limit per run [MB], > 0 (default 4096)\n"
            "  --fraction F        tour fraction of the partial map and road map, in (0, 1] (default 0.5)\n"
            "  --min-distance D    minimum start-goal distance [m], >= 0 (default 3)\n"
            "  --objective M       first | anytime | both (default both): cost threshold +inf (first solution),\n"
            "                      or --threshold x reference length, or one experiment of each per query\n"
            "  --threshold F       anytime cost threshold as a multiple of the grid reference length, >= 0;\n"
            "                      0 = never satisfied, planners use the whole time (default 1)\n"
            "  --planners a,b,...  subset of SRM,SRM-standalone,RRTstar,RRTConnect,PRMstar,LazyPRMstar,BITstar\n"
            "  --seed S            seed of OMPL's RNG and of the query choice (default 1)\n"
            "  --bridge R          road-map bridge radius during the exploration [m] (default 2)\n"
            "  --no-simplify       do not simplify solutions (Benchmark::Request::simplify)\n"
            "  --out DIR           folder of the .log files, created when missing (default ompl_benchmark_logs)\n"
            "  --verbose           OMPL's INFO messages outside the runs\n",
            argv0);
    }

    [[noreturn]] void fail(const char *argv0, const std::string &message, int code = 2)
    {
        std::fprintf(stderr, "%s: %s\n", argv0, message.c_str());
        if (code == 2)
            std::fprintf(stderr, "(try %s --help)\n", argv0);
        std::exit(code);
    }

    std::vector<std::string> splitList(const std::string &v)
    {
        std::vector<std::string> out;
        std::stringstream ss(v);
        for (std::string item; std::getline(ss, item, ',');)
            if (!item.empty())
                out.push_back(item);
        return out;
    }

    double parseDouble(const char *argv0, const std::string &flag, const std::string &v)
    {
        std::size_t used = 0;
        double d = 0.0;
        try
        {
            d = std::stod(v, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (used != v.size() || v.empty() || !std::isfinite(d))
            fail(argv0, "bad value '" + v + "' for " + flag + " (a finite number)");
        return d;
    }

    long parseInt(const char *argv0, const std::string &flag, const std::string &v)
    {
        std::size_t used = 0;
        long n = 0;
        try
        {
            n = std::stol(v, &used);
        }
        catch (const std::exception &)
        {
            used = 0;
        }
        if (used != v.size() || v.empty())
            fail(argv0, "bad value '" + v + "' for " + flag + " (an integer)");
        return n;
    }

    Options parseOptions(int argc, char **argv)
    {
        Options opt;
        const char *argv0 = argv[0];
        for (int i = 1; i < argc; ++i)
        {
            const std::string a = argv[i];
            if (a == "--help" || a == "-h")
            {
                printUsage(stdout, argv0);
                std::exit(0);
            }
            if (a == "--no-simplify")
            {
                opt.simplify = false;
                continue;
            }
            if (a == "--verbose")
            {
                opt.verbose = true;
                continue;
            }
            if (a.rfind("--", 0) != 0)
                fail(argv0, "unexpected argument '" + a + "'");
            if (i + 1 >= argc)
                fail(argv0, "option " + a + " needs a value");
            const std::string v = argv[++i];
            if (a == "--maps")
                opt.maps = splitList(v);
            else if (a == "--planners")
                opt.planners = splitList(v);
            else if (a == "--queries")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 10000)
                    fail(argv0, "--queries must be in [1, 10000], got " + v);
                opt.queries = static_cast<int>(n);
            }
            else if (a == "--runs")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 100000)
                    fail(argv0, "--runs must be in [1, 100000], got " + v);
                opt.runs = static_cast<unsigned int>(n);
            }
            else if (a == "--seed")
            {
                const long n = parseInt(argv0, a, v);
                if (n < 1 || n > 4294967295L)
                    fail(argv0, "--seed must be in [1, 4294967295], got " + v);
                opt.seed = static_cast<unsigned int>(n);
            }
            else if (a == "--time")
                opt.time = parseDouble(argv0, a, v);
            else if (a == "--memory")
                opt.memory = parseDouble(argv0, a, v);
            else if (a == "--fraction")
                opt.fraction = parseDouble(argv0, a, v);
            else if (a == "--min-distance")
                opt.minDistance = parseDouble(argv0, a, v);
            else if (a == "--threshold")
                opt.threshold = parseDouble(argv0, a, v);
            else if (a == "--bridge")
                opt.bridgeRadius = parseDouble(argv0, a, v);
            else if (a == "--objective")
                opt.objective = v;
            else if (a == "--out")
                opt.out = v;
            else
                fail(argv0, "unknown option '" + a + "'");
        }

        if (!(opt.time > 0.0))
            fail(argv0, "--time must be positive, got " + fmt(opt.time));
        if (!(opt.memory > 0.0))
            fail(argv0, "--memory must be positive, got " + fmt(opt.memory));
        if (!(opt.fraction > 0.0 && opt.fraction <= 1.0))
            fail(argv0, "--fraction must be in (0, 1], got " + fmt(opt.fraction));
        if (opt.minDistance < 0.0)
            fail(argv0, "--min-distance must be >= 0, got " + fmt(opt.minDistance));
        if (opt.threshold < 0.0)
            fail(argv0, "--threshold must be >= 0, got " + fmt(opt.threshold));
        if (opt.bridgeRadius < 0.0)
            fail(argv0, "--bridge must be >= 0, got " + fmt(opt.bridgeRadius));
        if (opt.objective != "first" && opt.objective != "anytime" && opt.objective != "both")
            fail(argv0, "--objective must be first, anytime or both, got '" + opt.objective + "'");
        if (opt.out.empty())
            fail(argv0, "--out needs a folder");
        if (opt.maps.empty())
            fail(argv0, "--maps needs at least one map");
        for (const auto &m : opt.maps)
            if (!ev::isEmbeddedMap(m))
            {
                std::string known;
                for (const auto &n : ev::embeddedMapNames())
                    known += (known.empty() ? "" : ", ") + n;
                fail(argv0, "unknown map '" + m + "' (known: " + known + ")");
            }
        if (opt.planners.empty())
            fail(argv0, "--planners needs at least one planner");
        for (const auto &p : opt.planners)
            if (std::find(ALL_PLANNERS.begin(), ALL_PLANNERS.end(), p) == ALL_PLANNERS.end())
                fail(argv0, "unknown planner '" + p +
                                "' (known: SRM, SRM-standalone, RRTstar, RRTConnect, PRMstar, LazyPRMstar, BITstar)");
        return opt;
    }

    /** \brief Create the output folder and check that a file can be written into it. */
    void prepareOutDir(const char *argv0, const std::string &dir)
    {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir))
            fail(argv0, "cannot create output folder '" + dir + "'" + (ec ? ": " + ec.message() : std::string()), 1);
        const fs::path probe = fs::path(dir) / (".write-test-" + std::to_string(::getpid()));
        {
            std::ofstream f(probe);
            if (!(f << "x") || !(f.flush()))
                fail(argv0, "output folder '" + dir + "' is not writable", 1);
        }
        fs::remove(probe, ec);
    }

    /** \brief What the post-run event needs from any planner: the time inside solve() alone, the raw (unsimplified)
        solution, and the first solution reported through the intermediate-solution callback. */
    class Measured
    {
    public:
        virtual ~Measured() = default;

        double solveTime{0.0};
        std::optional<og::PathGeometric> rawPath;
        std::optional<double> firstTime;
        std::optional<double> firstCost;
    };

    /** \brief A planner P whose solve() records Measured's fields; otherwise P itself (name, parameters, progress
        properties, planner data). */
    template <class P>
    class MeasuredPlanner final : public P, public Measured
    {
    public:
        template <class... Args>
        explicit MeasuredPlanner(Args &&...args) : P(std::forward<Args>(args)...)
        {
        }

        using P::solve;

        ob::PlannerStatus solve(const ob::PlannerTerminationCondition &ptc) override
        {
            rawPath.reset();
            firstTime.reset();
            firstCost.reset();
            const ob::ProblemDefinitionPtr pdef = this->getProblemDefinition();
            const auto t0 = ompl::time::now();
            const ob::ReportIntermediateSolutionFn previous = pdef->getIntermediateSolutionCallback();
            pdef->setIntermediateSolutionCallback(
                [this, t0](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &cost)
                {
                    if (!firstTime)
                    {
                        firstTime = ompl::time::seconds(ompl::time::now() - t0);
                        firstCost = cost.value();
                    }
                });
            ob::PlannerStatus status;
            try
            {
                status = P::solve(ptc);
            }
            catch (...)
            {
                pdef->setIntermediateSolutionCallback(previous);
                solveTime = ompl::time::seconds(ompl::time::now() - t0);
                throw;
            }
            solveTime = ompl::time::seconds(ompl::time::now() - t0);
            pdef->setIntermediateSolutionCallback(previous);
            if (pdef->hasExactSolution())
                if (const auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath()))
                    rawPath = *path;
            return status;
        }
    };

    /** \brief Benchmark that writes the real OMPL version into the log's first line (OMPL_VERSION is empty in
        Debian's build, so the database would say "OMPL version"). */
    class VersionedBenchmark : public ot::Benchmark
    {
    public:
        using ot::Benchmark::Benchmark;

        bool saveResultsToStream(std::ostream &out) const override
        {
            std::ostringstream text;
            if (!ot::Benchmark::saveResultsToStream(text))
                return false;
            std::string s = text.str();
            const std::string first = s.substr(0, s.find('\n'));
            if (first == "OMPL version " || first == "OMPL version")
                s.replace(0, first.size(), "OMPL version " + versionString());
            out << s;
            return static_cast<bool>(out);
        }

        static std::string versionString()
        {
            const std::string v = OMPL_VERSION;
            if (!v.empty())
                return v;
            return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                   std::to_string(OMPL_PATCH_VERSION);
        }
    };

    /** \brief Length of the shortest 8-connected path between the centres of the cells of \a a and \a b over the
        valid cells of the checker (a diagonal step needs both side cells valid), plus the two offsets to the cell
        centres [m]; every straight step stays inside valid cells, so this is a feasible path's length, an upper bound
        of the optimal cost. Nothing when no such path exists. */
    std::optional<double> gridReferenceLength(const srm::planners::GridValidityChecker &checker,
                                              const srm::GridGeometry &g, const srm::Position &a,
                                              const srm::Position &b)
    {
        const auto ca = g.worldToCell(a), cb = g.worldToCell(b);
        if (!ca || !cb || !checker.isCellValid(*ca) || !checker.isCellValid(*cb))
            return std::nullopt;
        const std::size_t n = g.cellCount();
        std::vector<signed char> valid(n, -1);  // -1 unknown yet, 0 invalid, 1 valid
        auto isValid = [&](const srm::Index &c)
        {
            if (!g.contains(c))
                return false;
            auto &v = valid[g.linear(c)];
            if (v < 0)
                v = checker.isCellValid(c) ? 1 : 0;
            return v == 1;
        };
        std::vector<double> dist(n, std::numeric_limits<double>::infinity());
        using Item = std::pair<double, std::size_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
        const std::size_t s = g.linear(*ca), t = g.linear(*cb);
        dist[s] = 0.0;
        open.emplace(0.0, s);
        const double r = g.resolution, diag = std::sqrt(2.0) * g.resolution;
        while (!open.empty())
        {
            const auto [d, u] = open.top();
            open.pop();
            if (d > dist[u])
                continue;
            if (u == t)
                return d + (a - g.cellCenter(*ca)).norm() + (b - g.cellCenter(*cb)).norm();
            const srm::Index cu = g.fromLinear(u);
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                {
                    if (dx == 0 && dy == 0)
                        continue;
                    const srm::Index cv(cu.x() + dx, cu.y() + dy);
                    if (!isValid(cv))
                        continue;
                    if (dx != 0 && dy != 0 &&
                        (!isValid(srm::Index(cu.x() + dx, cu.y())) || !isValid(srm::Index(cu.x(), cu.y() + dy))))
                        continue;
                    const std::size_t v = g.linear(cv);
                    const double nd = d + ((dx != 0 && dy != 0) ? diag : r);
                    if (nd < dist[v])
                    {
                        dist[v] = nd;
                        open.emplace(nd, v);
                    }
                }
        }
        return std::nullopt;
    }

    struct Query
    {
        srm::Position start, goal;
        double reference{0.0};
    };

    double median(std::vector<double> v)
    {
        if (v.empty())
            return std::numeric_limits<double>::quiet_NaN();
        std::sort(v.begin(), v.end());
        const std::size_t m = v.size() / 2;
        return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    }

    ob::PlannerPtr makePlanner(const std::string &name, const ob::SpaceInformationPtr &si, const srm::RoadMap &rm)
    {
        if (name == "SRM")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM");
            p->setReconnectRadius(2.0);  // as the exploration uses it
            p->setRoadMap(rm);
            return p;
        }
        if (name == "SRM-standalone")
        {
            auto p = std::make_shared<MeasuredPlanner<srm::planners::SRM>>(si);
            p->setName("SRM-standalone");
            return p;
        }
        if (name == "RRTstar")
            return std::make_shared<MeasuredPlanner<og::RRTstar>>(si);
        if (name == "RRTConnect")
            return std::make_shared<MeasuredPlanner<og::RRTConnect>>(si);
        if (name == "PRMstar")
            return std::make_shared<MeasuredPlanner<og::PRMstar>>(si);
        if (name == "LazyPRMstar")
            return std::make_shared<MeasuredPlanner<og::LazyPRMstar>>(si);
        if (name == "BITstar")
            return std::make_shared<MeasuredPlanner<og::BITstar>>(si, "kBITstar");  // OMPL's default, k-nearest BIT*
        return nullptr;
    }

    bool writeLogAtomically(const VersionedBenchmark &bench, const fs::path &path)
    {
        // Benchmark::saveResultsToFile() would, on failure, write a log with a generated name into the current
        // folder instead: write the stream ourselves, to a name that DIR/*.log does not match, then rename.
        const fs::path tmp = path.string() + ".tmp";
        {
            std::ofstream f(tmp);
            if (!f || !bench.saveResultsToStream(f))
                return false;
            f.flush();
            if (!f)
                return false;
        }
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec)
        {
            fs::remove(tmp, ec);
            return false;
        }
        return true;
    }
}  // namespace

int main(int argc, char **argv)
{
    const Options opt = parseOptions(argc, argv);
    prepareOutDir(argv[0], opt.out);

    ompl::msg::setLogLevel(opt.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(opt.seed);

    std::vector<std::pair<std::string, double>> modes;  // (suffix, cost threshold factor; inf = first solution)
    if (opt.objective == "first" || opt.objective == "both")
        modes.emplace_back("first", std::numeric_limits<double>::infinity());
    if (opt.objective == "anytime" || opt.objective == "both")
        modes.emplace_back("anytime", opt.threshold);

    std::printf("ompl::tools::Benchmark on the partial maps at tour fraction %.2f: %d queries per map, %u runs, %.3g s, "
                "%.0f MB per run; OMPL %s; logs in %s\n",
                opt.fraction, opt.queries, opt.runs, opt.time, opt.memory, VersionedBenchmark::versionString().c_str(),
                opt.out.c_str());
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
        recorderOptions.roadMap.bridgeRadius = opt.bridgeRadius;
        recorderOptions.robotRadius = opt.robotRadius;
        recorderOptions.growthMargin = opt.growthMargin;
        ev::TourRecorder recorder(world, tour, recorderOptions);
        recorder.runTo(opt.fraction);
        const srm::RoadMap &rm = recorder.roadMap();
        const auto gridMap = srm::planners::GridMap::view(recorder.grid(), recorder.field());

        // Queries: pairs of distinct road-map vertices, valid states, at least minDistance apart, with a grid path.
        std::vector<Query> queries;
        {
            auto probe = srm::planners::makeGridSetup(gridMap, opt.robotRadius);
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
                const auto ref = gridReferenceLength(*checker, gridMap.geometry(), a, b);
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
                ss->setStartAndGoalStates(srm::planners::toState(space, q.start), srm::planners::toState(space, q.goal));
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
                    [&, first, threshold, tolerance](const ob::PlannerPtr &planner, ot::Benchmark::RunProperties &run)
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
                    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], logPath.c_str());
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
        std::fprintf(stderr, "%s: %d log(s) could not be written\n", argv[0], failedLogs);
        return 1;
    }
    if (written == 0)
    {
        std::fprintf(stderr, "%s: no experiment was run (no query found)\n", argv[0]);
        return 1;
    }
    return 0;
}
