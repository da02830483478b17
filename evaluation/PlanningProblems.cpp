/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/detail/Format.h"
#include "srm/evaluation/PlanningProblems.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <queue>
#include <sstream>
#include <tuple>
#include <utility>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Time.h>

#include "srm/Exceptions.h"
#include "srm/GridSearch.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace srm::evaluation
{
    namespace
    {
        // grid_walls: 10 m x 10 m at 0.05 m/cell, a border and four one-cell walls with one one-cell gap each.
        constexpr double WALLS_RESOLUTION = 0.05;
        constexpr int WALLS_CELLS = 200;
        constexpr int WALLS_COUNT = 4;
        // circles: [0, 10]^2, 30 circles of radius 0.3..0.9 keeping CIRCLES_GAP from each other and the border.
        constexpr double CIRCLES_EXTENT = 10.0;
        constexpr std::size_t CIRCLES_COUNT = 30;
        constexpr double CIRCLES_MIN_RADIUS = 0.3;
        constexpr double CIRCLES_MAX_RADIUS = 0.9;
        constexpr double CIRCLES_GAP = 0.1;
        constexpr double CIRCLES_RESOLUTION = 0.002;  // of the space's maximum extent
        // A motion checked every s metres can cut into a circle of radius r by at most s^2 / (8 r) (0.34 mm here).
        constexpr double CIRCLES_TOLERANCE = 1e-3;
        constexpr std::size_t DEFAULT_CIRCLES_QUERIES = 50;
        constexpr std::size_t DEFAULT_MAP_QUERIES = 10;
        // Truncation of the maps' distance fields [m] (at least the robot radius plus a margin).
        constexpr double FIELD_MAX_DISTANCE = 2.0;
        // Path samples of countInvalidSamples [m].
        constexpr double SAMPLE_STEP = 0.01;
        // Random draws per wanted query before giving up.
        constexpr std::size_t ATTEMPTS_PER_QUERY = 2000;

        std::string str(double v)
        {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.6g", v);
            return buf;
        }

        /** \brief A seed for one random stream of a problem: the problem's seed, the problem's name and a salt,
            mixed (splitmix32-like); never 0. */
        std::uint32_t streamSeed(unsigned int seed, const std::string &name, std::uint32_t salt)
        {
            std::uint32_t h = 2166136261u;  // FNV-1a of the name
            for (const char c : name)
            {
                h ^= static_cast<std::uint8_t>(c);
                h *= 16777619u;
            }
            std::uint32_t x = static_cast<std::uint32_t>(seed) * 0x9E3779B9u ^ h ^ (salt * 0x85EBCA6Bu);
            x ^= x >> 16;
            x *= 0x7FEB352Du;
            x ^= x >> 15;
            x *= 0x846CA68Bu;
            x ^= x >> 16;
            return x == 0 ? 1u : x;
        }

        constexpr std::uint32_t SALT_LAYOUT = 1;
        constexpr std::uint32_t SALT_QUERIES = 2;
        constexpr std::uint32_t SALT_WARMUP = 3;

        void checkOptions(const PlanningProblemOptions &options)
        {
            if (options.seed == 0)
                throw InvalidArgument("PlanningProblemOptions: seed must be >= 1, got 0");
            if (!(options.minDistance >= 0.0) || !std::isfinite(options.minDistance))
                throw InvalidArgument("PlanningProblemOptions: minDistance must be finite and >= 0, got " +
                                      str(options.minDistance));
            if (!(options.robotRadius >= 0.0) || !std::isfinite(options.robotRadius))
                throw InvalidArgument("PlanningProblemOptions: robotRadius must be finite and >= 0, got " +
                                      str(options.robotRadius));
        }

        /** \brief Random queries between positions in valid cells of the same component, at least minDistance apart;
            positions uniform over the valid area (a random valid cell, then a uniform point inside it). */
        std::vector<PlanningQuery> randomGridQueries(const planners::GridValidityChecker &checker,
                                                     const std::vector<std::int32_t> &labels,
                                                     const std::vector<std::size_t> &validCells, ompl::RNG &rng,
                                                     std::size_t count, double minDistance, const std::string &name,
                                                     const char *what)
        {
            std::vector<PlanningQuery> queries;
            if (count == 0)
                return queries;
            const GridGeometry &g = checker.map().geometry();
            const int last = static_cast<int>(validCells.size()) - 1;
            auto randomPosition = [&](std::size_t &cellOut)
            {
                cellOut = validCells[static_cast<std::size_t>(rng.uniformInt(0, last))];
                const Position corner = g.cellCenter(g.fromLinear(cellOut)) - Position::Constant(0.5 * g.resolution);
                return Position(corner.x() + rng.uniformReal(0.0, g.resolution),
                                corner.y() + rng.uniformReal(0.0, g.resolution));
            };
            for (std::size_t attempt = 0;
                 validCells.size() >= 2 && queries.size() < count && attempt < ATTEMPTS_PER_QUERY * count; ++attempt)
            {
                std::size_t ca = 0, cb = 0;
                const Position a = randomPosition(ca);
                const Position b = randomPosition(cb);
                if (labels[ca] != labels[cb] || (a - b).norm() < minDistance)
                    continue;
                if (!checker.isValidPosition(a) || !checker.isValidPosition(b))
                    continue;  // a point on a cell's upper edge belongs to the next cell
                const auto length = gridReferenceLength(checker, a, b);
                if (!length)
                    continue;
                PlanningQuery q;
                q.start = a;
                q.goal = b;
                q.referenceLength = *length;
                queries.push_back(q);
            }
            if (queries.size() < count)
                throw InvalidArgument(name + ": found only " + std::to_string(queries.size()) + " of " +
                                      std::to_string(count) + " " + what + " queries with start and goal at least " +
                                      str(minDistance) + " m apart in one connected free region");
            return queries;
        }

        /** \brief The grid parts of a problem on a GridMap: setup, queries, warm-up queries, path check. */
        PlanningProblem makeGridProblem(const std::string &name, const planners::GridMap &map, double robotRadius,
                                        const PlanningProblemOptions &options, std::size_t queryCount,
                                        const std::vector<PlanningQuery> &fixedQueries)
        {
            PlanningProblem p;
            p.name = name;
            p.seed = options.seed;
            p.robotRadius = robotRadius;
            p.grid = map;
            p.ss = planners::makeGridSetup(map, robotRadius);
            const auto checker = std::dynamic_pointer_cast<planners::GridValidityChecker>(
                p.ss->getSpaceInformation()->getStateValidityChecker());
            if (!checker)
                throw Exception(name + ": makeGridSetup() did not install a GridValidityChecker");

            const std::vector<std::int32_t> labels = gridComponents(*checker);
            std::vector<std::size_t> validCells;
            std::vector<std::size_t> componentSize;
            for (std::size_t i = 0; i < labels.size(); ++i)
                if (labels[i] >= 0)
                {
                    validCells.push_back(i);
                    const auto c = static_cast<std::size_t>(labels[i]);
                    if (componentSize.size() <= c)
                        componentSize.resize(c + 1, 0);
                    ++componentSize[c];
                }
            const double cellArea = map.geometry().cellArea();
            const std::size_t largest =
                componentSize.empty() ? 0 : *std::max_element(componentSize.begin(), componentSize.end());
            p.description = "; valid area " + str(static_cast<double>(validCells.size()) * cellArea) + " m^2 in " +
                            std::to_string(componentSize.size()) + " region(s), the largest " +
                            str(static_cast<double>(largest) * cellArea) + " m^2";

            if (fixedQueries.empty())
            {
                ompl::RNG rng(streamSeed(options.seed, name, SALT_QUERIES));
                p.queries = randomGridQueries(*checker, labels, validCells, rng, queryCount, options.minDistance, name,
                                              "benchmark");
            }
            else
                p.queries = fixedQueries;
            ompl::RNG warmRng(streamSeed(options.seed, name, SALT_WARMUP));
            p.warmUpQueries = randomGridQueries(*checker, labels, validCells, warmRng, options.warmUpQueries,
                                                options.minDistance, name, "warm-up");

            const double tolerance = planners::gridCheckerTolerance(map.geometry().resolution);
            p.countInvalidSamples = [map, robotRadius, tolerance](const og::PathGeometric &path)
            { return planners::countInvalidPathSamples(path, map, robotRadius, tolerance, SAMPLE_STEP); };
            return p;
        }

        PlanningProblem makeGridWalls(const PlanningProblemOptions &options)
        {
            const std::string name = "grid_walls";
            GridGeometry g;
            g.resolution = WALLS_RESOLUTION;
            g.origin = Position(0.0, 0.0);
            g.width = WALLS_CELLS;
            g.height = WALLS_CELLS;
            std::vector<std::uint8_t> obstacles(g.cellCount(), 0);
            auto set = [&](int x, int y) { obstacles[g.linear(Index(x, y))] = 1; };
            for (int i = 0; i < WALLS_CELLS; ++i)
            {
                set(i, 0);
                set(i, WALLS_CELLS - 1);
                set(0, i);
                set(WALLS_CELLS - 1, i);
            }
            ompl::RNG rng(streamSeed(options.seed, name, SALT_LAYOUT));
            std::ostringstream gaps;
            for (int w = 1; w <= WALLS_COUNT; ++w)
            {
                const int column = w * WALLS_CELLS / (WALLS_COUNT + 1);
                const int gap = rng.uniformInt(1, WALLS_CELLS - 2);
                for (int y = 1; y < WALLS_CELLS - 1; ++y)
                    if (y != gap)
                        set(column, y);
                gaps << (w == 1 ? "" : ", ") << "(" << column << ", " << gap << ")";
            }
            const planners::GridMap map(g, std::move(obstacles), FIELD_MAX_DISTANCE);

            PlanningQuery q;
            q.start = g.cellCenter(Index(WALLS_CELLS / 10, WALLS_CELLS / 2));
            q.goal = g.cellCenter(Index(WALLS_CELLS - WALLS_CELLS / 10, WALLS_CELLS / 2));
            PlanningProblem p = makeGridProblem(name, map, 0.0, options, 1, {q});
            const auto checker = std::dynamic_pointer_cast<planners::GridValidityChecker>(
                p.ss->getSpaceInformation()->getStateValidityChecker());
            const auto length = gridReferenceLength(*checker, q.start, q.goal);
            if (!length)
                throw Exception("grid_walls: the query has no grid path (a wall without a gap)");
            p.queries.front().referenceLength = *length;
            p.description =
                "10 m x 10 m grid at 0.05 m/cell, border and 4 one-cell walls with one one-cell gap each "
                "(gap cells " +
                gaps.str() + "), point robot, GridMotionValidator" + p.description;
            return p;
        }

        PlanningProblem makeCircles(const PlanningProblemOptions &options)
        {
            const std::string name = "circles";
            ompl::RNG rng(streamSeed(options.seed, name, SALT_LAYOUT));
            std::vector<Circle> circles;
            for (std::size_t attempt = 0; circles.size() < CIRCLES_COUNT && attempt < 100000; ++attempt)
            {
                Circle c;
                c.radius = rng.uniformReal(CIRCLES_MIN_RADIUS, CIRCLES_MAX_RADIUS);
                const double lo = c.radius + CIRCLES_GAP, hi = CIRCLES_EXTENT - c.radius - CIRCLES_GAP;
                c.center = Position(rng.uniformReal(lo, hi), rng.uniformReal(lo, hi));
                const bool apart = std::all_of(
                    circles.begin(), circles.end(),
                    [&](const Circle &o) { return (o.center - c.center).norm() >= o.radius + c.radius + CIRCLES_GAP; });
                if (apart)
                    circles.push_back(c);
            }
            if (circles.size() < CIRCLES_COUNT)
                throw Exception("circles: placed only " + std::to_string(circles.size()) + " of " +
                                std::to_string(CIRCLES_COUNT) + " circles");

            auto space = std::make_shared<ob::RealVectorStateSpace>(2);
            space->setBounds(0.0, CIRCLES_EXTENT);
            auto ss = std::make_shared<og::SimpleSetup>(space);
            const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
            auto checker = std::make_shared<CirclesValidityChecker>(si, circles, Position(0.0, 0.0),
                                                                    Position(CIRCLES_EXTENT, CIRCLES_EXTENT));
            ss->setStateValidityChecker(checker);
            si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
            si->setStateValidityCheckingResolution(CIRCLES_RESOLUTION);
            ss->setPlanner(std::make_shared<og::RRTConnect>(si));
            ss->setup();

            PlanningProblem p;
            p.name = name;
            p.seed = options.seed;
            p.ss = ss;
            p.robotRadius = 0.0;
            p.checkingStep = CIRCLES_RESOLUTION * space->getMaximumExtent();
            p.circles = circles;

            auto randomQueries = [&](ompl::RNG &r, std::size_t count, const char *what)
            {
                std::vector<PlanningQuery> queries;
                auto randomValid = [&]()
                {
                    for (;;)  // about 2/3 of the square is free
                    {
                        const Position q(r.uniformReal(0.0, CIRCLES_EXTENT), r.uniformReal(0.0, CIRCLES_EXTENT));
                        if (checker->isValidPosition(q))
                            return q;
                    }
                };
                for (std::size_t attempt = 0; queries.size() < count && attempt < ATTEMPTS_PER_QUERY * count; ++attempt)
                {
                    PlanningQuery q;
                    q.start = randomValid();
                    q.goal = randomValid();
                    if ((q.start - q.goal).norm() >= options.minDistance)
                        queries.push_back(q);
                }
                if (queries.size() < count)
                    throw InvalidArgument(
                        "circles: found only " + std::to_string(queries.size()) + " of " + std::to_string(count) + " " +
                        what + " queries with start and goal at least " + str(options.minDistance) + " m apart");
                return queries;
            };
            ompl::RNG queryRng(streamSeed(options.seed, name, SALT_QUERIES));
            p.queries =
                randomQueries(queryRng, options.queries > 0 ? options.queries : DEFAULT_CIRCLES_QUERIES, "benchmark");
            ompl::RNG warmRng(streamSeed(options.seed, name, SALT_WARMUP));
            p.warmUpQueries = randomQueries(warmRng, options.warmUpQueries, "warm-up");

            const std::shared_ptr<const CirclesValidityChecker> truth = checker;
            p.countInvalidSamples = [truth](const og::PathGeometric &path)
            {
                const std::vector<Position> pts = planners::pathPositions(path);
                std::size_t invalid = 0;
                for (std::size_t i = 0; i < pts.size(); ++i)
                {
                    if (i + 1 == pts.size())
                    {
                        invalid += truth->clearanceAt(pts[i]) < -CIRCLES_TOLERANCE ? 1 : 0;
                        break;
                    }
                    const Position d = pts[i + 1] - pts[i];
                    const auto steps = static_cast<std::size_t>(std::ceil(d.norm() / SAMPLE_STEP));
                    for (std::size_t k = 0; k < std::max<std::size_t>(steps, 1); ++k)
                    {
                        const double t = steps == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(steps);
                        invalid += truth->clearanceAt(pts[i] + t * d) < -CIRCLES_TOLERANCE ? 1 : 0;
                    }
                }
                return invalid;
            };

            const double pi = std::acos(-1.0);
            double area = 0.0;
            for (const Circle &c : circles)
                area += pi * c.radius * c.radius;
            p.description = "[0, 10]^2 with " + std::to_string(circles.size()) + " circles (radii 0.3..0.9 m, " +
                            str(100.0 * area / (CIRCLES_EXTENT * CIRCLES_EXTENT)) +
                            " % of the area), point robot, DiscreteMotionValidator every " + str(p.checkingStep) + " m";
            return p;
        }
    }  // namespace

    std::vector<std::string> builtInProblemNames()
    {
        return {"grid_walls", "circles", "map1", "map2", "map3", "map4"};
    }

    std::vector<std::string> realMapNames()
    {
        return {"aws_small_house", "willow-full-0.05", "Freiburg79_scan", "lab_intel", "lab_a_scan", "office_d"};
    }

    bool isPlanningProblemName(const std::string &name)
    {
        const auto builtIn = builtInProblemNames();
        const auto real = realMapNames();
        return std::find(builtIn.begin(), builtIn.end(), name) != builtIn.end() ||
               std::find(real.begin(), real.end(), name) != real.end();
    }

    PlanningProblem makeMapFileProblem(const std::string &name, const MapFile &map,
                                       const PlanningProblemOptions &options)
    {
        checkOptions(options);
        if (map.data.size() != map.geometry.cellCount())
            throw InvalidArgument(name + ": map data has " + std::to_string(map.data.size()) + " values for " +
                                  std::to_string(map.geometry.cellCount()) + " cells");
        const double maxDistance = std::max(FIELD_MAX_DISTANCE, options.robotRadius + 1.0);
        const planners::GridMap grid = planners::GridMap::fromMapFile(map, maxDistance);
        PlanningProblem p = makeGridProblem(name, grid, options.robotRadius, options,
                                            options.queries > 0 ? options.queries : DEFAULT_MAP_QUERIES, {});
        const GridGeometry &g = map.geometry;
        p.description = str(g.width * g.resolution) + " m x " + str(g.height * g.resolution) + " m at " +
                        str(g.resolution) + " m/cell, fully known (occupied and unknown cells are obstacles), disc " +
                        "robot r = " + str(options.robotRadius) + " m, GridMotionValidator" + p.description;
        return p;
    }

    PlanningProblem makePlanningProblem(const std::string &name, const PlanningProblemOptions &options)
    {
        checkOptions(options);
        if (name == "grid_walls")
            return makeGridWalls(options);
        if (name == "circles")
            return makeCircles(options);
        if (isEmbeddedMap(name) && name.find(".yaml") == std::string::npos)
        {
            const RenderedMap rendered = renderEmbeddedMap(name, 0.05);
            return makeMapFileProblem(name, rendered.map, options);
        }
        const auto real = realMapNames();
        if (std::find(real.begin(), real.end(), name) != real.end())
        {
            if (options.realMapsDir.empty())
                throw InvalidArgument("makePlanningProblem: real map '" + name +
                                      "' needs PlanningProblemOptions::realMapsDir, which is empty");
            const MapFile map = loadMap(options.realMapsDir + "/" + name + ".yaml");
            return makeMapFileProblem(name, map, options);
        }
        std::string known = srm::detail::joinNames(builtInProblemNames());
        for (const auto &n : real)
            known += ", " + n;
        throw InvalidArgument("makePlanningProblem: unknown problem '" + name + "' (known: " + known + ")");
    }

    void setQuery(PlanningProblem &problem, const PlanningQuery &query)
    {
        if (!problem.ss)
            throw InvalidArgument("setQuery: problem '" + problem.name + "' has no SimpleSetup");
        const ob::StateSpacePtr &space = problem.ss->getStateSpace();
        problem.ss->clearStartStates();
        problem.ss->getProblemDefinition()->clearSolutionPaths();
        problem.ss->setStartAndGoalStates(planners::toState(space, query.start), planners::toState(space, query.goal));
    }

    // ---- CirclesValidityChecker ------------------------------------------------------------------------------------

    CirclesValidityChecker::CirclesValidityChecker(const ob::SpaceInformationPtr &si, std::vector<Circle> circles,
                                                   const Position &low, const Position &high)
      : ob::StateValidityChecker(si), circles_(std::move(circles)), low_(low), high_(high)
    {
        if (!low.allFinite() || !high.allFinite() || !(low.x() < high.x()) || !(low.y() < high.y()))
            throw InvalidArgument("CirclesValidityChecker: the box [(" + str(low.x()) + ", " + str(low.y()) + "), (" +
                                  str(high.x()) + ", " + str(high.y()) + ")] is empty or not finite");
        for (std::size_t i = 0; i < circles_.size(); ++i)
            if (!circles_[i].center.allFinite() || !(circles_[i].radius > 0.0) || !std::isfinite(circles_[i].radius))
                throw InvalidArgument("CirclesValidityChecker: circle " + std::to_string(i) + " at (" +
                                      str(circles_[i].center.x()) + ", " + str(circles_[i].center.y()) +
                                      ") has radius " + str(circles_[i].radius) + " (must be finite and > 0)");
        const auto *rv = dynamic_cast<const ob::RealVectorStateSpace *>(si->getStateSpace().get());
        if (rv == nullptr || rv->getDimension() < 2)
            throw InvalidArgument("CirclesValidityChecker: the space '" + si->getStateSpace()->getName() +
                                  "' is not a real vector space of dimension >= 2");
        specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
    }

    double CirclesValidityChecker::clearanceAt(const Position &p) const
    {
        // Distance to the box's boundary: positive inside, minus the distance to the box outside.
        const double dx = std::min(p.x() - low_.x(), high_.x() - p.x());
        const double dy = std::min(p.y() - low_.y(), high_.y() - p.y());
        double d = 0.0;
        if (dx >= 0.0 && dy >= 0.0)
            d = std::min(dx, dy);
        else
            d = -std::hypot(std::min(dx, 0.0), std::min(dy, 0.0));
        for (const Circle &c : circles_)
            d = std::min(d, (p - c.center).norm() - c.radius);
        return d;
    }

    bool CirclesValidityChecker::isValidPosition(const Position &p) const
    {
        if (!(p.x() >= low_.x() && p.x() <= high_.x() && p.y() >= low_.y() && p.y() <= high_.y()))
            return false;
        for (const Circle &c : circles_)
            if ((p - c.center).squaredNorm() < c.radius * c.radius)
                return false;
        return true;
    }

    bool CirclesValidityChecker::isValid(const ob::State *state) const
    {
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        return isValidPosition(Position(s->values[0], s->values[1]));
    }

    bool CirclesValidityChecker::isValid(const ob::State *state, double &dist) const
    {
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        const Position p(s->values[0], s->values[1]);
        dist = clearanceAt(p);
        return isValidPosition(p);
    }

    double CirclesValidityChecker::clearance(const ob::State *state) const
    {
        const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
        return clearanceAt(Position(s->values[0], s->values[1]));
    }

    // ---- grid searches ---------------------------------------------------------------------------------------------

    std::optional<double> gridReferenceLength(const planners::GridValidityChecker &checker, const Position &a,
                                              const Position &b)
    {
        const GridGeometry &g = checker.map().geometry();
        const auto ca = g.worldToCell(a), cb = g.worldToCell(b);
        if (!ca || !cb || !checker.isCellValid(*ca) || !checker.isCellValid(*cb))
            return std::nullopt;
        std::vector<signed char> valid(g.cellCount(), -1);  // -1 not looked at yet, 0 invalid, 1 valid
        auto isValid = [&](const Index &c)
        {
            auto &v = valid[g.linear(c)];
            if (v < 0)
                v = checker.isCellValid(c) ? 1 : 0;
            return v == 1;
        };
        GridSearch search(g);
        const std::size_t t = g.linear(*cb);
        if (search.run({g.linear(*ca)}, isValid, {t}) == GridSearch::NONE)
            return std::nullopt;
        return search.distance(t) + (a - g.cellCenter(*ca)).norm() + (b - g.cellCenter(*cb)).norm();
    }

    std::vector<std::int32_t> gridComponents(const planners::GridValidityChecker &checker)
    {
        // A diagonal step with both side cells valid can be replaced by two side steps: the components of
        // gridReferenceLength()'s connectivity are the 4-connected components.
        const GridGeometry &g = checker.map().geometry();
        const std::size_t n = g.cellCount();
        std::vector<std::int32_t> label(n, -2);  // -2 not looked at yet
        for (std::size_t i = 0; i < n; ++i)
            if (!checker.isCellValid(g.fromLinear(i)))
                label[i] = -1;
        std::int32_t next = 0;
        std::vector<std::size_t> stack;
        for (std::size_t i = 0; i < n; ++i)
        {
            if (label[i] != -2)
                continue;
            label[i] = next;
            stack.push_back(i);
            while (!stack.empty())
            {
                const std::size_t u = stack.back();
                stack.pop_back();
                const Index cu = g.fromLinear(u);
                const Index neighbours[4] = {Index(cu.x() + 1, cu.y()), Index(cu.x() - 1, cu.y()),
                                             Index(cu.x(), cu.y() + 1), Index(cu.x(), cu.y() - 1)};
                for (const Index &cv : neighbours)
                {
                    if (!g.contains(cv))
                        continue;
                    const std::size_t v = g.linear(cv);
                    if (label[v] == -2)
                    {
                        label[v] = next;
                        stack.push_back(v);
                    }
                }
            }
            ++next;
        }
        return label;
    }

    // ---- warm-up ---------------------------------------------------------------------------------------------------

    RoadMapWarmUp warmUpRoadMap(const PlanningProblem &problem, double timePerQuery)
    {
        if (!(timePerQuery > 0.0) || !std::isfinite(timePerQuery))
            throw InvalidArgument("warmUpRoadMap: timePerQuery must be finite and > 0, got " + str(timePerQuery));
        if (!problem.ss)
            throw InvalidArgument("warmUpRoadMap: problem '" + problem.name + "' has no SimpleSetup");
        const ob::SpaceInformationPtr &si = problem.ss->getSpaceInformation();
        const ob::StateSpacePtr &space = si->getStateSpace();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
        objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
        pdef->setOptimizationObjective(objective);
        auto planner = std::make_shared<planners::SRM>(si);
        planner->setProblemDefinition(pdef);
        planner->setup();

        RoadMapWarmUp result;
        const auto t0 = ompl::time::now();
        for (const PlanningQuery &q : problem.warmUpQueries)
        {
            planner->clearQuery();
            pdef->clearSolutionPaths();
            pdef->clearStartStates();
            pdef->clearGoal();
            pdef->setStartAndGoalStates(planners::toState(space, q.start).get(),
                                        planners::toState(space, q.goal).get());
            const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(timePerQuery));
            ++result.queries;
            if (status == ob::PlannerStatus::EXACT_SOLUTION)
                ++result.solved;
        }
        planner->clearQuery();
        result.seconds = ompl::time::seconds(ompl::time::now() - t0);
        result.roadMap = planner->getRoadMap();
        return result;
    }
}  // namespace srm::evaluation
