/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/evaluation/Exploration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <sstream>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/GridSearch.h"
#include "srm/Image.h"
#include "srm/RayTracing.h"
#include "srm/evaluation/Oracle.h"
#include "srm/evaluation/Render.h"
#include "srm/optimization/CEMPathOptimizer.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/ExplorationStrategy.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/SRM.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            using Clock = std::chrono::steady_clock;

            double seconds(Clock::time_point since)
            {
                return std::chrono::duration<double>(Clock::now() - since).count();
            }

            std::string num(double v)
            {
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, "%.17g", v);
                return buffer;
            }

            void requirePositive(double v, const char *field)
            {
                if (!(v > 0.0) || !std::isfinite(v))
                    throw InvalidArgument(std::string(field) + " must be finite and > 0, got " + num(v));
            }

            void requireNonNegative(double v, const char *field)
            {
                if (!(v >= 0.0) || !std::isfinite(v))
                    throw InvalidArgument(std::string(field) + " must be finite and >= 0, got " + num(v));
            }

            double wrapAngle(double a)
            {
                while (a > M_PI)
                    a -= 2.0 * M_PI;
                while (a < -M_PI)
                    a += 2.0 * M_PI;
                return a;
            }

            /** A sampler of the plane whose generator is seeded (OMPL's default samplers take seeds from the
                process-wide sequence, so two runs in one process would differ). */
            class SeededRealVectorSampler : public ob::RealVectorStateSampler
            {
            public:
                SeededRealVectorSampler(const ob::StateSpace *space, std::uint_fast32_t seed)
                  : ob::RealVectorStateSampler(space)
                {
                    rng_.setLocalSeed(seed);
                }
            };

            class SeededRRTstar : public og::RRTstar
            {
            public:
                SeededRRTstar(const ob::SpaceInformationPtr &si, std::uint_fast32_t seed) : og::RRTstar(si)
                {
                    rng_.setLocalSeed(seed);
                }
            };

            class SeededRRTConnect : public og::RRTConnect
            {
            public:
                SeededRRTConnect(const ob::SpaceInformationPtr &si, std::uint_fast32_t seed) : og::RRTConnect(si)
                {
                    rng_.setLocalSeed(seed);
                }
            };

            constexpr std::uint8_t kUnknown = 0, kFree = 1, kOccupied = 2;

            /** The disc of \a radius fits the ground truth at points every \a step metres from \a a to \a b (both
                included). */
            bool segmentFitsTruth(const World &world, const Position &a, const Position &b, double radius, double step)
            {
                const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
                for (int k = 0; k <= n; ++k)
                    if (!world.discFits(a + (b - a) * (static_cast<double>(k) / n), radius))
                        return false;
                return true;
            }

            /** In the candidates' distances on G, road-map edges not yet known to be free (settleKnownEdges() marks
                the known ones Valid) are not used; only when that leaves no candidate at all do they count, at this
                many times their length (a robot cut off from the known part of G must not conclude "explored"). */
            constexpr double kUncheckedFactor = 2.0;

            /** A goal this near to the robot [m] is where it stands: it has scanned there already. */
            constexpr double kAtRobot = 0.1;

            std::uint8_t code(CellState s)
            {
                return s == CellState::Free ? kFree : (s == CellState::Occupied ? kOccupied : kUnknown);
            }
        }  // namespace

        void RobotModel::validate() const
        {
            requirePositive(radius, "RobotModel.radius [m]");
            requirePositive(maxSpeed, "RobotModel.maxSpeed [m/s]");
            requirePositive(maxTurnRate, "RobotModel.maxTurnRate [rad/s]");
            requirePositive(scanRate, "RobotModel.scanRate [Hz]");
        }

        void ExplorationOptions::validate() const
        {
            robot.validate();
            laser.validate();
            frontier.validate();
            roadMap.validate();
            requireNonNegative(growthMargin, "ExplorationOptions.growthMargin [m]");
            requireNonNegative(planningMargin, "ExplorationOptions.planningMargin [m]");
            if (!(misclassificationRate >= 0.0 && misclassificationRate <= 1.0))
                throw InvalidArgument("ExplorationOptions.misclassificationRate must be in [0, 1], got " +
                                      num(misclassificationRate));
            requirePositive(planningTime, "ExplorationOptions.planningTime [s]");
            if (plannerIterations < 1)
                throw InvalidArgument("ExplorationOptions.plannerIterations must be >= 1, got 0");
            if (cemIterations < 1)
                throw InvalidArgument("ExplorationOptions.cemIterations must be >= 1, got 0");
            if (cemSamples < 2)
                throw InvalidArgument("ExplorationOptions.cemSamples must be >= 2, got " + std::to_string(cemSamples));
            requirePositive(optimizationTime, "ExplorationOptions.optimizationTime [s]");
            requireNonNegative(lambda, "ExplorationOptions.lambda [1/m]");
            requireNonNegative(blacklistRadius, "ExplorationOptions.blacklistRadius [m]");
            if (maxAttempts < 1)
                throw InvalidArgument("ExplorationOptions.maxAttempts must be >= 1, got 0");
            if (stuckDecisions < 1)
                throw InvalidArgument("ExplorationOptions.stuckDecisions must be >= 1, got 0");
            requirePositive(missionTimeLimit, "ExplorationOptions.missionTimeLimit [s]");
            if (maxDecisions < 1)
                throw InvalidArgument("ExplorationOptions.maxDecisions must be >= 1, got 0");
            static const std::set<std::string> planners{"", "srm", "grid", "rrtstar", "rrtconnect", "prmstar"};
            if (planners.count(planner) == 0)
                throw InvalidArgument("ExplorationOptions.planner: unknown planner '" + planner +
                                      "' (known: srm, grid, rrtstar, rrtconnect, prmstar)");
            if (!labeller.empty() && labeller != "ground-truth" && labeller != "geometric")
                throw InvalidArgument("ExplorationOptions.labeller: unknown labeller '" + labeller +
                                      "' (known: ground-truth, geometric)");
            if (start && (!std::isfinite(start->x) || !std::isfinite(start->y) || !std::isfinite(start->yaw)))
                throw InvalidArgument("ExplorationOptions.start must be finite, got (" + num(start->x) + ", " +
                                      num(start->y) + ", " + num(start->yaw) + ")");
        }

        Pose2D defaultStart(const World &world, double robotRadius)
        {
            const GridGeometry &g = world.geometry();
            const std::size_t n = g.cellCount();
            std::vector<std::uint8_t> fits(n, 0);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                    fits[g.linear(Index(x, y))] = world.discFits(g.cellCenter(Index(x, y)), robotRadius) ? 1 : 0;
            // Largest 8-connected component of the cells where the robot fits.
            std::vector<int> component(n, -1);
            int best = -1;
            std::size_t bestSize = 0;
            std::vector<std::vector<std::size_t>> members;
            for (std::size_t s = 0; s < n; ++s)
            {
                if (!fits[s] || component[s] >= 0)
                    continue;
                const int id = static_cast<int>(members.size());
                members.emplace_back();
                std::queue<std::size_t> queue;
                queue.push(s);
                component[s] = id;
                while (!queue.empty())
                {
                    const std::size_t c = queue.front();
                    queue.pop();
                    members.back().push_back(c);
                    const Index ci = g.fromLinear(c);
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            const Index m(ci.x() + dx, ci.y() + dy);
                            if (!g.contains(m))
                                continue;
                            const std::size_t l = g.linear(m);
                            if (fits[l] && component[l] < 0)
                            {
                                component[l] = id;
                                queue.push(l);
                            }
                        }
                }
                if (members.back().size() > bestSize)
                {
                    bestSize = members.back().size();
                    best = id;
                }
            }
            if (best < 0)
                throw InvalidArgument("defaultStart: a robot of radius " + num(robotRadius) +
                                      " m fits nowhere in world '" + world.name() + "'");
            Position centre(0.0, 0.0);
            for (const std::size_t c : members[static_cast<std::size_t>(best)])
                centre += g.cellCenter(g.fromLinear(c));
            centre /= static_cast<double>(bestSize);
            std::size_t chosen = members[static_cast<std::size_t>(best)].front();
            double bestDistance = std::numeric_limits<double>::infinity();
            for (const std::size_t c : members[static_cast<std::size_t>(best)])
            {
                const double d = (g.cellCenter(g.fromLinear(c)) - centre).squaredNorm();
                if (d < bestDistance - 1e-12 || (std::abs(d - bestDistance) <= 1e-12 && c < chosen))
                {
                    bestDistance = d;
                    chosen = c;
                }
            }
            const Position p = g.cellCenter(g.fromLinear(chosen));
            return Pose2D{p.x(), p.y(), 0.0};
        }

        Pose2D explorationStart(const World &world, const ExplorationOptions &options)
        {
            if (options.start)
                return *options.start;
            if (world.start())
                return *world.start();
            const double res = world.geometry().resolution;
            const double growth = options.robot.radius + 0.5 * std::sqrt(2.0) * res + options.planningMargin +
                                  options.growthMargin + res;
            try
            {
                return defaultStart(world, growth);
            }
            catch (const InvalidArgument &)
            {
                return defaultStart(world, options.robot.radius);
            }
        }

        struct Exploration::Impl
        {
            struct Goal
            {
                Position position{0.0, 0.0};
                unsigned int attempts{0};
                bool blacklisted{false};
            };

            const World *world;
            ExplorationOptions options;
            std::unique_ptr<planners::ExplorationStrategy> strategy;
            std::string plannerName;
            bool optimize{false};
            double execRadius{0.0};
            double planRadius{0.0};

            Laser laser;
            ompl::RNG rng;
            OccupancyGrid grid;
            DistanceField field;
            SegmentChecker growCheck;
            RoadMap roadMap;
            SemanticMap semantic;
            std::unique_ptr<FrontierDetector> detector;
            og::SimpleSetupPtr planSetup;
            og::SimpleSetupPtr execSetup;
            std::shared_ptr<planners::SRM> srmPlanner;
            std::uint_fast32_t samplerSeed{0};

            std::vector<std::uint8_t> reachable;
            std::size_t reachableCount{0};
            std::size_t reachableSeen{0};
            std::vector<std::uint8_t> states;
            std::set<int> rooms;
            bool newRoom{false};

            Pose2D pose;
            double travelTime{0.0};
            double pathLength{0.0};
            double computeTime{0.0};
            double mappingTime{0.0};
            double sinceScan{0.0};
            std::vector<Position> path;
            std::size_t nextWaypoint{0};
            Position targetGoal{0.0, 0.0};
            double targetGain{0.0};
            std::vector<Index> targetCells;
            /** Frontier cells of clusters the robot could not clear by scanning where it was sent (1 per cell). */
            std::vector<std::uint8_t> blockedCells;
            FrontierResult frontiers;
            std::vector<Goal> goals;
            unsigned int noProgress{0};
            bool ended{false};
            Clock::time_point started;

            // Grid Dijkstra from the robot (planners other than srm); gridSearched: it ran from the robot's cell.
            std::optional<GridSearch> gridSearch;
            bool gridSearched{false};

            ExplorationResult result;
            /** Factor of the Unchecked edges in the distances on G (infinity: Valid edges only). */
            double uncheckedFactor{std::numeric_limits<double>::infinity()};

            Impl(const World &w, const ExplorationOptions &o)
              : world(&w)
              , options(validated(o))
              , strategy(makeStrategy(o))
              , laser(o.laser, o.seed)
              , rng(o.seed * 2654435761u + 97u)
              , grid(w.geometry(), o.sensorModel)
              , field(w.geometry(), 1.0)
              , semantic(makeLabeller(w, o))
            {
                plannerName = options.planner.empty() ? strategy->defaultPlanner() : options.planner;
                optimize = options.optimize.value_or(strategy->defaultOptimize());
                const double res = w.geometry().resolution;
                // The grid checkers measure clearance between cell centres; half a cell diagonal more makes the
                // disc clear of the obstacle cells' squares (what World::discFits() checks), and the planner keeps
                // planningMargin more, so that range noise thickening a wall a little later does not invalidate the
                // path being followed.
                execRadius = options.robot.radius + 0.5 * std::sqrt(2.0) * res;
                planRadius = execRadius + options.planningMargin;
                field = DistanceField(w.geometry(), std::max(1.0, planRadius + 2.0 * res));
                growCheck = makeGridSegmentChecker(grid, field, planRadius + options.growthMargin);
                detector = createFrontierDetector(options.frontierMethod, options.frontier);
                planSetup = planners::makeGridSetup(grid, field, planRadius);
                execSetup = planners::makeGridSetup(grid, field, execRadius);
                samplerSeed = static_cast<std::uint_fast32_t>(options.seed * 7919u + 13u);
                planSetup->getStateSpace()->setStateSamplerAllocator(
                    [this](const ob::StateSpace *space) -> ob::StateSamplerPtr
                    { return std::make_shared<SeededRealVectorSampler>(space, ++samplerSeed); });
                srmPlanner = std::make_shared<planners::SRM>(planSetup->getSpaceInformation());
                srmPlanner->setQueryConnections(5);
                srmPlanner->setReconnectRadius(2.0);  // rejoin G where a lazy deletion splits it

                const Pose2D start = options.start ? *options.start : (w.start() ? *w.start() : explorationStart(w, options));
                const Position sp(start.x, start.y);
                if (!w.geometry().worldToCell(sp))
                    throw InvalidArgument("start (" + num(start.x) + ", " + num(start.y) + ") is outside the map '" +
                                          w.name() + "'");
                if (!w.discFits(sp, options.robot.radius))
                    throw InvalidArgument("start (" + num(start.x) + ", " + num(start.y) +
                                          "): a robot of radius " + num(options.robot.radius) +
                                          " m does not fit there in map '" + w.name() + "' (inside or touching a wall)");
                pose = start;
                reachable = reachableFreeCells(w, sp, options.robot.radius);
                for (const std::uint8_t r : reachable)
                    reachableCount += r;
                states.assign(w.geometry().cellCount(), kUnknown);
                blockedCells.assign(w.geometry().cellCount(), 0);

                auto &m = result.metrics;
                m.strategy = strategy->name();
                m.planner = plannerName;
                m.labeller = semantic.labeller().name();
                m.map = w.name();
                m.seed = options.seed;
                m.optimize = optimize;
                m.reachableFreeArea = static_cast<double>(reachableCount) * w.geometry().cellArea();
                started = Clock::now();
                scan();
            }

            static ExplorationOptions validated(const ExplorationOptions &o)
            {
                o.validate();
                return o;
            }

            static std::unique_ptr<planners::ExplorationStrategy> makeStrategy(const ExplorationOptions &o)
            {
                if (o.strategy == "srm")
                {
                    planners::SrmStrategyOptions so;
                    so.lambda = o.lambda;
                    return std::make_unique<planners::SrmStrategy>(so);
                }
                return planners::createStrategy(o.strategy);
            }

            static std::unique_ptr<SemanticLabeller> makeLabeller(const World &w, const ExplorationOptions &o)
            {
                const std::string kind = o.labeller.empty() ? (w.labels() ? "ground-truth" : "geometric") : o.labeller;
                if (kind == "ground-truth")
                {
                    if (!w.labels())
                        throw InvalidArgument("labeller 'ground-truth' needs a world with a label layer; map '" +
                                              w.name() + "' has none (use the geometric labeller)");
                    return std::make_unique<GroundTruthLabeller>(*w.labels(), o.misclassificationRate,
                                                                 static_cast<std::uint_fast32_t>(o.seed + 17u));
                }
                return std::make_unique<GeometricLabeller>();
            }

            /** Cells known (Free or Occupied) in M_o. */
            std::size_t knownCells() const
            {
                return grid.geometry().cellCount() - grid.count(CellState::Unknown);
            }

            Position position() const
            {
                return Position(pose.x, pose.y);
            }

            double missionTime() const
            {
                return travelTime + (options.countComputeTime ? computeTime : 0.0);
            }

            double coverage() const
            {
                return reachableCount == 0 ? 0.0 : static_cast<double>(reachableSeen) / static_cast<double>(reachableCount);
            }

            // ---- sensing --------------------------------------------------------------------------------------

            void scan()
            {
                const auto t0 = Clock::now();
                const LaserScan s = laser.scan(*world, pose);
                const ScanUpdate update = grid.integrateScan(s);
                if (update.obstacleChanges > 0)
                    field.update([this](const Index &c) { return grid.state(c) == CellState::Occupied; },
                                 update.obstacleMin, update.obstacleMax);
                for (const std::uint32_t c : update.changedCells)
                {
                    const std::uint8_t now = code(grid.state(grid.geometry().fromLinear(c)));
                    const std::uint8_t before = states[c];
                    if (before == now)
                        continue;
                    if (reachable[c])
                    {
                        if (before == kUnknown)
                            ++reachableSeen;
                        if (now == kUnknown)
                            --reachableSeen;
                    }
                    states[c] = now;
                }
                roadMap.grow(s, growCheck, [this] { return rng.uniform01(); }, options.roadMap, EdgeValidity::Unchecked);
                semantic.update(grid, roadMap);
                for (std::size_t v = 0; v < roadMap.vertexCount(); ++v)
                {
                    const RoadMapVertex &vx = roadMap.vertex(v);
                    if (vx.roomId > 0 && vx.label == PlaceType::Room && rooms.insert(vx.roomId).second)
                        newRoom = true;
                }
                mappingTime += seconds(t0);
                ++result.metrics.scans;
                record();
            }

            void record()
            {
                ExplorationSample sample;
                sample.missionTime = missionTime();
                sample.travelTime = travelTime;
                sample.pathLength = pathLength;
                sample.entropy = grid.entropy();
                sample.exploredArea = static_cast<double>(knownCells()) * grid.geometry().cellArea();
                sample.coverage = coverage();
                result.timeSeries.push_back(sample);
                result.trajectory.push_back({travelTime, pose});
            }

            // ---- candidates -----------------------------------------------------------------------------------

            bool fitsForPlanning(const Position &p) const
            {
                const ob::ScopedState<> st =
                    planners::toState(planSetup->getStateSpace(), p);
                return planSetup->getSpaceInformation()->isValid(st.get());
            }

            /** Dijkstra (GridSearch) from the robot's cell over Free cells whose clearance admits the planning
                radius. */
            void computeGridDistances()
            {
                const GridGeometry &g = grid.geometry();
                if (!gridSearch)
                    gridSearch.emplace(g);
                const auto startCell = g.worldToCell(position());
                gridSearched = startCell.has_value();
                if (!gridSearched)
                    return;
                gridSearch->run({g.linear(*startCell)}, [&](const Index &c)
                                { return grid.state(c) == CellState::Free && field.distance(c) >= planRadius; });
            }

            /** Grid distance [m] from the robot to a cell (infinity when not reached or not searched). */
            double gridDistance(std::size_t cell) const
            {
                return gridSearched ? gridSearch->distance(cell) : std::numeric_limits<double>::infinity();
            }

            bool isBlacklisted(const Position &p) const
            {
                for (const Goal &g : goals)
                    if (g.blacklisted && (g.position - p).norm() <= options.blacklistRadius)
                        return true;
                return false;
            }

            Goal &goalEntry(const Position &p)
            {
                for (Goal &g : goals)
                    if ((g.position - p).norm() <= options.blacklistRadius)
                        return g;
                goals.push_back(Goal{p, 0, false});
                return goals.back();
            }

            /** Distances on G from the robot, through the vertices the SRM planner connects the robot to: the
                nearest ones (query_connections) that a valid motion reaches. Empty when none is reached. */
            std::vector<double> graphDistances() const
            {
                std::vector<double> vertexDistance;
                const ob::ScopedState<> from = planners::toState(planSetup->getStateSpace(), position());
                const auto si = planSetup->getSpaceInformation();
                const bool startValid = si->isValid(from.get());
                vertexDistance.assign(roadMap.vertexCount(), std::numeric_limits<double>::infinity());
                std::size_t sources = 0;
                for (const std::size_t v : roadMap.nearestK(position(), srmPlanner->getQueryConnections() + 1))
                {
                    const Position q = roadMap.vertex(v).position;
                    const ob::ScopedState<> to = planners::toState(planSetup->getStateSpace(), q);
                    // From a place no longer valid for planning, the planner starts at escapePoint(); the execution
                    // check stands in for that here.
                    const bool reaches = startValid ? si->checkMotion(from.get(), to.get()) : motionAllowed(position(), q);
                    if (sources >= srmPlanner->getQueryConnections() || !reaches)
                        continue;
                    ++sources;
                    const double offset = (q - position()).norm();
                    const std::vector<double> d = roadMap.distancesFrom(v, nullptr, uncheckedFactor);
                    for (std::size_t k = 0; k < d.size(); ++k)
                        vertexDistance[k] = std::min(vertexDistance[k], d[k] + offset);
                }
                if (sources == 0)
                {
                    // No vertex is reachable by a valid motion from here (the robot is boxed in by walls seen
                    // since, or G has no vertex near): measure from the nearest vertices anyway, with straight-line
                    // offsets, so that the frontiers stay candidates and the planner (escape motion, lazy checks)
                    // decides. Finishing as "explored" here would be false.
                    for (const std::size_t v : roadMap.nearestK(position(), 3))
                    {
                        const double offset = (roadMap.vertex(v).position - position()).norm();
                        const std::vector<double> d = roadMap.distancesFrom(v, nullptr, uncheckedFactor);
                        for (std::size_t k = 0; k < d.size(); ++k)
                            vertexDistance[k] = std::min(vertexDistance[k], d[k] + offset);
                        ++sources;
                    }
                }
                if (sources == 0)
                    vertexDistance.clear();
                return vertexDistance;
            }

            std::vector<planners::TargetCandidate> candidates(std::vector<double> &vertexDistance)
            {
                std::vector<planners::TargetCandidate> out;
                const GridGeometry &g = grid.geometry();
                const GainRays rays = gainRays();
                const double minGain = minimumGain();
                std::map<std::size_t, double> gainCache;  // per vertex, for clusters seen from the same vertices
                const bool onGraph = plannerName == "srm";
                if (onGraph)
                {
                    vertexDistance = graphDistances();
                    if (vertexDistance.empty())
                        return out;
                }
                else
                    computeGridDistances();

                for (std::size_t i = 0; i < frontiers.clusters.size(); ++i)
                {
                    const FrontierCluster &cluster = frontiers.clusters[i];
                    std::size_t blocked = 0;
                    for (const Index &cell : cluster.cells)
                        blocked += blockedCells[g.linear(cell)];
                    if (2 * blocked >= cluster.cells.size())
                        continue;
                    planners::TargetCandidate c;
                    bool atRobot = false;
                    c.cluster = i;
                    c.frontierCells = cluster.size();
                    double best = std::numeric_limits<double>::infinity();
                    if (onGraph)
                    {
                        // Of the 12 vertices seeing the cluster nearest to its cells, the one nearest to the robot on
                        // G whose scan promises at least half of the best of them (and the minimum gain): the robot
                        // stops at the door of a room it can see into rather than walking to the far wall.
                        std::vector<std::size_t> seeing = cluster.vertices;
                        if (seeing.empty())
                            seeing = roadMap.nearestK(cluster.centroid, 8);
                        std::vector<std::pair<double, std::size_t>> near;
                        const std::size_t stride = std::max<std::size_t>(1, cluster.cells.size() / 32);
                        for (const std::size_t v : seeing)
                        {
                            if (v >= vertexDistance.size() || !std::isfinite(vertexDistance[v]))
                                continue;
                            const Position p = roadMap.vertex(v).position;
                            if (isBlacklisted(p) || !fitsForPlanning(p))
                                continue;
                            double df = std::numeric_limits<double>::infinity();
                            for (std::size_t k = 0; k < cluster.cells.size(); k += stride)
                                df = std::min(df, (g.cellCenter(cluster.cells[k]) - p).squaredNorm());
                            near.emplace_back(df, v);
                        }
                        const std::size_t rated = std::min<std::size_t>(12, near.size());
                        std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(rated), near.end());
                        std::vector<std::pair<double, std::size_t>> gains;
                        double top = 0.0;
                        for (std::size_t k = 0; k < rated; ++k)
                        {
                            const auto it = gainCache.find(near[k].second);
                            const double info = it != gainCache.end() ?
                                                    it->second :
                                                    (gainCache[near[k].second] =
                                                         grid.informationGain(roadMap.vertex(near[k].second).position, rays));
                            gains.emplace_back(info, near[k].second);
                            top = std::max(top, info);
                        }
                        for (const auto &[info, v] : gains)
                            if (info >= std::max(minGain, 0.5 * top) && vertexDistance[v] < kAtRobot)
                                atRobot = true;  // where the robot stands and has scanned: no goal
                            else if (info >= std::max(minGain, 0.5 * top) &&
                                     (vertexDistance[v] < best || (vertexDistance[v] == best && c.vertex && v < *c.vertex)))
                            {
                                best = vertexDistance[v];
                                c.vertex = v;
                                c.position = roadMap.vertex(v).position;
                                c.information = info;
                            }
                    }
                    else
                    {
                        // The reachable cluster cells nearest to the robot first; the first whose scan would bring
                        // at least the minimum gain (a few tried).
                        std::vector<std::pair<double, std::size_t>> cells;
                        for (std::size_t k = 0; k < cluster.cells.size(); ++k)
                        {
                            const double d = gridDistance(g.linear(cluster.cells[k]));
                            if (std::isfinite(d) && !isBlacklisted(g.cellCenter(cluster.cells[k])))
                                cells.emplace_back(d, k);
                        }
                        std::sort(cells.begin(), cells.end());
                        const std::size_t stride = std::max<std::size_t>(1, cells.size() / 8);
                        for (std::size_t j = 0; j < cells.size(); j += stride)
                        {
                            const Position p = g.cellCenter(cluster.cells[cells[j].second]);
                            if (cells[j].first < kAtRobot)
                            {
                                atRobot = true;
                                continue;
                            }
                            const double info = grid.informationGain(p, rays);
                            if (info >= minGain)
                            {
                                best = cells[j].first;
                                c.position = p;
                                c.information = info;
                                break;
                            }
                        }
                    }
                    if (!std::isfinite(best))
                    {
                        // Only the place where the robot stands (and has scanned) would do: the cluster cannot be
                        // cleared from here.
                        if (atRobot)
                            blockCells(cluster.cells);
                        continue;
                    }
                    c.distance = best;
                    c.label = semantic.labelOf(cluster, g);
                    out.push_back(c);
                }
                return out;
            }

            /** Before a decision on G, settle the Unchecked edges the map now decides: blocked by cells known
                Occupied (for the planning radius) -> Invalid; free and through known cells only -> Valid. The others
                cross Unknown cells and stay Unchecked. Lazy validation would find the blocked ones one failed query at
                a time (Alg. 1, bridging and neighbour edges make many edges through space unknown when they were
                added), and the candidates' distances on G use the Valid edges (kUncheckedFactor), so that a goal
                seems near only when a known way leads there. */
            void settleKnownEdges()
            {
                result.metrics.edgesInvalidated +=
                    planners::settleKnownEdges(roadMap, grid, *planSetup->getSpaceInformation()).invalid;
            }

            // ---- planning -------------------------------------------------------------------------------------

            /** The path from the robot to \a goal with the configured planner, or nothing. */
            std::optional<std::vector<Position>> plan(const planners::TargetCandidate &target)
            {
                const Position from = position();
                if (plannerName == "grid")
                    return gridPath(target.position);
                auto &ss = *planSetup;
                const auto space = ss.getStateSpace();
                ss.clear();
                if (plannerName == "srm")
                {
                    srmPlanner->setRoadMap(roadMap);
                    ss.setPlanner(srmPlanner);
                }
                else if (plannerName == "rrtstar")
                    ss.setPlanner(std::make_shared<SeededRRTstar>(ss.getSpaceInformation(), ++samplerSeed));
                else if (plannerName == "rrtconnect")
                    ss.setPlanner(std::make_shared<SeededRRTConnect>(ss.getSpaceInformation(), ++samplerSeed));
                else
                    ss.setPlanner(std::make_shared<og::PRMstar>(ss.getSpaceInformation()));
                // The robot's own place may have become invalid for the (inflated) planning radius as walls grew
                // in the map: start from the nearest valid place a free motion reaches.
                Position start = from;
                std::vector<Position> prefix;
                if (!fitsForPlanning(from))
                {
                    const auto escape = escapePoint();
                    if (!escape)
                        return std::nullopt;
                    start = *escape;
                    prefix.push_back(from);
                }
                ss.setStartAndGoalStates(planners::toState(space, start), planners::toState(space, target.position));
                std::size_t calls = 0;
                const unsigned int iterations = options.plannerIterations;
                const auto deadline = Clock::now() + std::chrono::duration<double>(options.planningTime);
                const bool counted = plannerName != "srm" && plannerName != "prmstar";
                const ob::PlannerTerminationCondition ptc(
                    [&]
                    {
                        if (counted && ++calls > iterations)
                            return true;
                        return Clock::now() > deadline;
                    });
                const ob::PlannerStatus status = ss.solve(ptc);
                if (plannerName == "srm")
                    roadMap = srmPlanner->getRoadMap();  // keep the lazy repairs (and the query vertices)
                if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath())
                    return std::nullopt;
                std::vector<Position> out = prefix;
                for (const Position &p : planners::pathPositions(ss.getSolutionPath()))
                    out.push_back(p);
                // Every planner's path is shortcut the same way (road-map and RRT* paths zigzag); OMPL's own
                // PathSimplifier draws from the process-wide seed sequence, which would break reproducibility.
                return shortcut(out);
            }

            /** The nearest place within 1 m, valid for planning, that an escape motion (motionAllowed()) reaches. */
            std::optional<Position> escapePoint() const
            {
                const GridGeometry &g = grid.geometry();
                const auto cell = g.worldToCell(position());
                if (!cell)
                    return std::nullopt;
                const int reach = static_cast<int>(std::ceil(1.0 / g.resolution));
                std::vector<std::pair<double, Position>> places;
                for (int dy = -reach; dy <= reach; ++dy)
                    for (int dx = -reach; dx <= reach; ++dx)
                    {
                        const Index c(cell->x() + dx, cell->y() + dy);
                        if (!g.contains(c) || grid.state(c) != CellState::Free)
                            continue;
                        const Position p = g.cellCenter(c);
                        const double d = (p - position()).norm();
                        if (d <= 1.0)
                            places.emplace_back(d, p);
                    }
                std::sort(places.begin(), places.end(),
                          [](const auto &a, const auto &b)
                          {
                              return a.first < b.first ||
                                     (a.first == b.first && (a.second.y() < b.second.y() ||
                                                             (a.second.y() == b.second.y() && a.second.x() < b.second.x())));
                          });
                for (const auto &[d, p] : places)
                    if (fitsForPlanning(p) && motionAllowed(position(), p))
                        return p;
                return std::nullopt;
            }

            std::optional<std::vector<Position>> gridPath(const Position &goal)
            {
                const GridGeometry &g = grid.geometry();
                const auto gc = g.worldToCell(goal);
                if (!gc || !std::isfinite(gridDistance(g.linear(*gc))))
                    return std::nullopt;
                std::vector<Position> cells;
                for (const std::size_t c : gridSearch->pathTo(g.linear(*gc)))
                    cells.push_back(g.cellCenter(g.fromLinear(c)));
                cells.front() = position();  // the robot's exact position instead of its cell centre
                return shortcut(cells);
            }

            /** Line-of-sight shortcutting, deterministic: from each kept point, go as far along the path as a valid
                motion (planning radius) reaches; the first motion is kept as it is (it may leave an invalid place). */
            std::vector<Position> shortcut(const std::vector<Position> &points) const
            {
                if (points.size() <= 2)
                    return points;
                std::vector<Position> out{points.front()};
                std::size_t i = 0;
                if (!fitsForPlanning(points.front()))
                {
                    out.push_back(points[1]);
                    i = 1;
                }
                while (i + 1 < points.size())
                {
                    std::size_t j = i + 1;
                    while (j + 1 < points.size() && motionAllowed(points[i], points[j + 1], true))
                        ++j;
                    out.push_back(points[j]);
                    i = j;
                }
                return out;
            }

            /** A motion the robot may make: valid on the current map for the execution radius, or, from a place that
                is no longer valid (a wall seen close by), one that moves away from the nearest obstacle. */
            bool motionAllowed(const Position &a, const Position &b, bool planning = false) const
            {
                const auto &setup = planning ? planSetup : execSetup;
                const auto si = setup->getSpaceInformation();
                const ob::ScopedState<> sa = planners::toState(setup->getStateSpace(), a);
                const ob::ScopedState<> sb = planners::toState(setup->getStateSpace(), b);
                if (si->checkMotion(sa.get(), sb.get()))
                    return true;
                if (planning || si->isValid(sa.get()))
                    return false;
                // An escape: from a place that walls seen since have made too tight, a motion that never comes nearer
                // to an obstacle than the robot already is (or than the execution radius, if that is nearer) and
                // never enters an Occupied cell.
                const GridGeometry &g = grid.geometry();
                const auto ca = g.worldToCell(a);
                if (!ca)
                    return false;
                const double floor = std::min(field.distance(*ca), execRadius) - 0.5 * g.resolution;
                const double l = (b - a).norm();
                const int n = std::max(1, static_cast<int>(std::ceil(2.0 * l / g.resolution)));
                for (int k = 1; k <= n; ++k)
                {
                    const auto c = g.worldToCell(a + (b - a) * (static_cast<double>(k) / n));
                    if (!c || grid.state(*c) == CellState::Occupied || field.distance(*c) < floor)
                        return false;
                }
                return true;
            }

            // ---- optimization ---------------------------------------------------------------------------------

            std::shared_ptr<const optimization::PathReward> reward;

            const std::shared_ptr<const optimization::PathReward> &pathReward()
            {
                if (!reward)
                {
                    optimization::PathRewardOptions o;
                    o.lambda = options.lambda;
                    o.rays.maxRange = options.laser.maxRange;
                    o.rays.beams = 180;
                    reward = std::make_shared<optimization::PathReward>(grid, o);
                }
                return reward;
            }

            void optimizePath(std::vector<Position> &p, double &time)
            {
                const auto t0 = Clock::now();
                if (p.size() >= 2)
                {
                    optimization::CEMOptions o;
                    o.iterations = options.cemIterations;
                    o.samplesPerIteration = options.cemSamples;
                    o.seed = static_cast<std::uint_fast32_t>(options.seed * 31u + result.decisions.size());
                    o.maxSegmentLength = 2.0;
                    optimization::CEMPathOptimizer cem(planSetup->getSpaceInformation(), pathReward(), o);
                    og::PathGeometric geometric(planSetup->getSpaceInformation());
                    for (const Position &x : p)
                        geometric.append(planners::toState(planSetup->getStateSpace(), x).get());
                    cem.optimize(geometric, options.optimizationTime);
                    p = planners::pathPositions(geometric);
                }
                time += seconds(t0);
            }

            static double length(const std::vector<Position> &p)
            {
                double l = 0.0;
                for (std::size_t i = 1; i < p.size(); ++i)
                    l += (p[i] - p[i - 1]).norm();
                return l;
            }

            // ---- one decision ---------------------------------------------------------------------------------

            bool decide()
            {
                const auto t0 = Clock::now();
                DecisionRecord rec;
                rec.missionTime = missionTime();
                rec.robot = position();
                const auto td = Clock::now();
                frontiers = detector->detect(grid, roadMap, position());
                rec.detectionTime = seconds(td);
                rec.clusters = frontiers.clusters.size();
                reward.reset();

                const auto tc = Clock::now();
                if (plannerName == "srm")
                    settleKnownEdges();
                std::vector<double> vertexDistance;
                planners::DecisionContext context;
                context.robot = position();
                uncheckedFactor = std::numeric_limits<double>::infinity();
                context.candidates = candidates(vertexDistance);
                if (context.candidates.empty() && plannerName == "srm")
                {
                    uncheckedFactor = kUncheckedFactor;
                    context.candidates = candidates(vertexDistance);
                }
                rec.candidates = context.candidates.size();
                if (context.candidates.empty())
                {
                    computeTime += seconds(t0);
                    finish(true, "explored");
                    return false;
                }
                // Room-to-room travel on G for the SRM planner; straight lines otherwise.
                std::map<std::size_t, std::vector<double>> fromVertex;
                if (plannerName == "srm")
                    context.distanceBetween = [&](const planners::TargetCandidate &a, const planners::TargetCandidate &b)
                    {
                        if (!a.vertex || !b.vertex)
                            return (a.position - b.position).norm();
                        auto it = fromVertex.find(*a.vertex);
                        if (it == fromVertex.end())
                            it = fromVertex.emplace(*a.vertex, roadMap.distancesFrom(*a.vertex, nullptr, uncheckedFactor)).first;
                        const double d = it->second[*b.vertex];
                        return std::isfinite(d) ? d : 1e6;
                    };
                std::map<std::size_t, std::optional<std::vector<Position>>> planned;
                double planningTime = 0.0, optimizationTime = 0.0;
                auto planFor = [&](const planners::TargetCandidate &c) -> const std::optional<std::vector<Position>> &
                {
                    auto it = planned.find(c.cluster);
                    if (it != planned.end())
                        return it->second;
                    const auto tp = Clock::now();
                    auto p = plan(c);
                    planningTime += seconds(tp);
                    if (p && optimize)
                        optimizePath(*p, optimizationTime);
                    return planned.emplace(c.cluster, std::move(p)).first->second;
                };
                if (optimize)
                    context.optimizedPath = [&](const planners::TargetCandidate &c) -> std::optional<planners::PathEstimate>
                    {
                        const auto &p = planFor(c);
                        if (!p)
                            return std::nullopt;
                        const optimization::PathEvaluation e = pathReward()->evaluate(*p);
                        return planners::PathEstimate{e.information, e.length};
                    };
                const planners::Decision decision = strategy->decide(context);
                const planners::TargetCandidate &target = context.candidates.at(decision.index);
                rec.reason = decision.reason;
                rec.goal = target.position;
                const auto &p = planFor(target);
                rec.decisionTime = seconds(tc) - planningTime - optimizationTime;
                rec.planningTime = planningTime;
                rec.optimizationTime = optimizationTime;
                Goal &goal = goalEntry(target.position);
                ++goal.attempts;
                if (!p || p->size() < 2)
                {
                    // A road-map query that fails has deleted the blocked edges it met: the next decision sees G as
                    // it is now, and the goal may be reachable another way. Blacklist after maxAttempts failures.
                    // Sampling planners can fail within their budget where a path exists: also after maxAttempts.
                    // The grid planner is exact: its failure means unreachable.
                    if (goal.attempts >= options.maxAttempts || plannerName == "grid")
                    {
                        goal.blacklisted = true;
                        ++result.metrics.blacklisted;
                    }
                    ++result.metrics.planningFailures;
                    path.clear();
                    nextWaypoint = 0;
                }
                else
                {
                    rec.planned = true;
                    rec.plannedLength = length(*p);
                    path = *p;
                    nextWaypoint = 1;
                    targetGoal = target.position;
                    targetGain = target.information;
                    targetCells = frontiers.clusters[target.cluster].cells;
                }
                result.decisions.push_back(rec);
                computeTime += seconds(t0);
                return rec.planned;
            }

            // ---- execution ------------------------------------------------------------------------------------

            enum class StepOutcome
            {
                Moved,
                Arrived,
                Blocked
            };

            /** Advance along the path for at most \a dt seconds; the time used is added to the travel time. */
            StepOutcome advance(double dt)
            {
                double remaining = dt;
                while (remaining > 1e-12)
                {
                    if (nextWaypoint >= path.size())
                        return StepOutcome::Arrived;
                    const Position target = path[nextWaypoint];
                    const Position here = position();
                    const Eigen::Vector2d delta = target - here;
                    const double d = delta.norm();
                    if (d < 1e-9)
                    {
                        ++nextWaypoint;
                        result.trajectory.push_back({travelTime, pose});
                        continue;
                    }
                    const double heading = std::atan2(delta.y(), delta.x());
                    const double turn = wrapAngle(heading - pose.yaw);
                    if (std::abs(turn) > 1e-9)
                    {
                        const double need = std::abs(turn) / options.robot.maxTurnRate;
                        if (need <= remaining)
                        {
                            pose.yaw = heading;
                            remaining -= need;
                            travelTime += need;
                        }
                        else
                        {
                            pose.yaw = wrapAngle(pose.yaw + std::copysign(options.robot.maxTurnRate * remaining, turn));
                            travelTime += remaining;
                            remaining = 0.0;
                            break;
                        }
                    }
                    const double move = std::min(d, options.robot.maxSpeed * remaining);
                    const Position next = move >= d ? target : Position(here + delta * (move / d));
                    if (!motionAllowed(here, next))
                        return StepOutcome::Blocked;
                    if (!motionFitsTruth(here, next))
                        ++result.metrics.collisions;
                    pose.x = next.x();
                    pose.y = next.y();
                    pathLength += move;
                    const double used = move / options.robot.maxSpeed;
                    travelTime += used;
                    remaining -= used;
                    if (move >= d)
                    {
                        ++nextWaypoint;
                        result.trajectory.push_back({travelTime, pose});
                    }
                }
                return nextWaypoint >= path.size() ? StepOutcome::Arrived : StepOutcome::Moved;
            }

            bool motionFitsTruth(const Position &a, const Position &b) const
            {
                return segmentFitsTruth(*world, a, b, options.robot.radius, 0.02);
            }

            bool remainingPathBlocked() const
            {
                Position from = position();
                for (std::size_t k = nextWaypoint; k < path.size(); ++k)
                {
                    if (!motionAllowed(from, path[k]))
                        return true;
                    from = path[k];
                }
                return false;
            }

            GainRays gainRays() const
            {
                GainRays rays;
                rays.beams = 180;
                rays.maxRange = options.laser.maxRange;
                rays.clampNegative = true;
                return rays;
            }

            /** The goal is no longer worth reaching: a scan there would bring less than a fifth of what it promised
                when it was chosen (or less than half a bit per cell of the minimum cluster). The frontier cells
                themselves are no test: a frontier recedes as the robot approaches, cell by cell. */
            /** A goal whose scan would bring less is no candidate [bits]: half a bit per cell of the minimum cluster. */
            double minimumGain() const
            {
                return 0.5 * static_cast<double>(options.frontier.minClusterSize);
            }

            bool targetExplored() const
            {
                const double gain = grid.informationGain(targetGoal, gainRays());
                return gain < std::max(0.2 * targetGain, minimumGain());
            }

            void execute()
            {
                const double period = 1.0 / options.robot.scanRate;
                newRoom = false;

                while (!path.empty())
                {
                    const StepOutcome outcome = advance(period);
                    if (outcome == StepOutcome::Blocked)
                    {
                        ++result.metrics.replans;
                        ++result.metrics.replansBlocked;
                        break;
                    }
                    scan();
                    if (outcome == StepOutcome::Arrived)
                    {
                        // Arrived and scanned: a goal that still promises half of what it did is unobservable from
                        // here (what the gain model sees through is no line of sight for the laser).
                        if (grid.informationGain(targetGoal, gainRays()) >= std::max(0.5 * targetGain, minimumGain()))
                            blockCells(targetCells);
                        break;
                    }
                    if (missionTime() >= options.missionTimeLimit)
                        break;
                    if (remainingPathBlocked())
                    {
                        ++result.metrics.replans;
                        ++result.metrics.replansBlocked;
                        break;
                    }
                    if (targetExplored())
                    {
                        ++result.metrics.replans;
                        ++result.metrics.replansExplored;
                        break;
                    }
                    if (newRoom && strategy->replanOnNewRoom())
                    {
                        ++result.metrics.replans;
                        ++result.metrics.replansNewRoom;
                        break;
                    }
                }
            }

            void blockCells(const std::vector<Index> &cells)
            {
                for (const Index &c : cells)
                    blockedCells[grid.geometry().linear(c)] = 1;
                ++result.metrics.clustersBlocked;
            }

            void finish(bool finished, const std::string &reason)
            {
                ended = true;
                auto &m = result.metrics;
                m.finished = finished;
                m.stopReason = reason;
                m.pathLength = pathLength;
                m.travelTime = travelTime;
                m.computeTime = computeTime;
                m.missionTime = missionTime();
                m.mappingTime = mappingTime;
                m.wallTime = seconds(started);
                m.coverage = coverage();
                m.finalEntropy = grid.entropy();
                m.exploredArea = static_cast<double>(knownCells()) * grid.geometry().cellArea();
                m.decisions = result.decisions.size();
                m.roadMapVertices = roadMap.vertexCount();
            }

            bool step()
            {
                if (ended)
                    return false;
                if (missionTime() >= options.missionTimeLimit)
                {
                    finish(false, "time_limit");
                    return false;
                }
                if (result.decisions.size() >= options.maxDecisions)
                {
                    finish(false, "decision_limit");
                    return false;
                }
                const std::size_t knownBefore = knownCells();
                const bool planned = decide();
                if (ended)
                    return false;
                const Position goal = result.decisions.back().goal;
                if (planned)
                    execute();
                const bool progress = knownCells() >= knownBefore + options.frontier.minClusterSize;
                if (progress)
                    noProgress = 0;
                else if (planned)
                {
                    ++noProgress;
                    Goal &g = goalEntry(goal);
                    if (!g.blacklisted && g.attempts >= options.maxAttempts)
                    {
                        g.blacklisted = true;
                        ++result.metrics.blacklisted;
                    }
                }
                if (noProgress >= options.stuckDecisions)
                {
                    finish(false, "stuck");
                    return false;
                }
                return true;
            }
        };

        Exploration::Exploration(const World &world, const ExplorationOptions &options)
          : impl_(std::make_unique<Impl>(world, options))
        {
        }

        Exploration::~Exploration() = default;

        bool Exploration::step()
        {
            return impl_->step();
        }

        const ExplorationResult &Exploration::run(const std::function<void(const Exploration &)> &onDecision)
        {
            while (step())
                if (onDecision)
                    onDecision(*this);
            return impl_->result;
        }

        bool Exploration::done() const
        {
            return impl_->ended;
        }

        const ExplorationResult &Exploration::result() const
        {
            return impl_->result;
        }

        const OccupancyGrid &Exploration::grid() const
        {
            return impl_->grid;
        }

        const RoadMap &Exploration::roadMap() const
        {
            return impl_->roadMap;
        }

        const SemanticMap &Exploration::semanticMap() const
        {
            return impl_->semantic;
        }

        const Pose2D &Exploration::pose() const
        {
            return impl_->pose;
        }

        const World &Exploration::world() const
        {
            return *impl_->world;
        }

        const ExplorationOptions &Exploration::options() const
        {
            return impl_->options;
        }

        const FrontierResult &Exploration::frontiers() const
        {
            return impl_->frontiers;
        }

        const std::vector<Position> &Exploration::currentPath() const
        {
            return impl_->path;
        }

        const std::vector<std::uint8_t> &Exploration::reachableCells() const
        {
            return impl_->reachable;
        }

        MapCanvas renderExploration(const Exploration &exploration, int scale)
        {
            const OccupancyGrid &grid = exploration.grid();
            const GridGeometry &g = grid.geometry();
            MapCanvas canvas(g, scale, colors::UNKNOWN);
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const CellState s = grid.state(Index(x, y));
                    if (s == CellState::Free)
                        canvas.setCell(Index(x, y), colors::FREE);
                    else if (s == CellState::Occupied)
                        canvas.setCell(Index(x, y), colors::WALL);
                }
            const Rgb frontier{230, 30, 30}, roomColor{40, 90, 220}, connectionColor{240, 140, 20}, none{120, 120, 120},
                edge{180, 190, 230}, trajectory{20, 160, 60}, pathColor{210, 40, 210};
            for (const auto &cluster : exploration.frontiers().clusters)
                for (const Index &c : cluster.cells)
                    canvas.setCell(c, frontier);
            const RoadMap &rm = exploration.roadMap();
            for (const auto &[u, v] : rm.edges())
                if (rm.edge(u, v)->validity != EdgeValidity::Invalid)
                    canvas.drawLine(rm.vertex(u).position, rm.vertex(v).position, edge, 1.0);
            for (std::size_t v = 0; v < rm.vertexCount(); ++v)
            {
                const RoadMapVertex &vx = rm.vertex(v);
                const Rgb color = vx.roomId == 0 ? none : (vx.label == PlaceType::Room ? roomColor : connectionColor);
                canvas.drawDisc(vx.position, vx.open ? 0.06 : 0.035, color);
            }
            std::vector<Position> traj;
            for (const auto &t : exploration.result().trajectory)
                traj.emplace_back(t.pose.x, t.pose.y);
            canvas.drawPolyline(traj, trajectory, 2.0);
            canvas.drawPolyline(exploration.currentPath(), pathColor, 1.5);
            const Pose2D &p = exploration.pose();
            canvas.drawDisc(Position(p.x, p.y), exploration.options().robot.radius, Rgb{0, 120, 0});
            canvas.drawLine(Position(p.x, p.y),
                            Position(p.x + 0.4 * std::cos(p.yaw), p.y + 0.4 * std::sin(p.yaw)), Rgb{0, 60, 0}, 2.0);
            return canvas;
        }

        namespace
        {
            struct Summary
            {
                double median{0.0}, p90{0.0}, max{0.0}, total{0.0};
            };

            Summary summarize(std::vector<double> v)
            {
                Summary s;
                if (v.empty())
                    return s;
                std::sort(v.begin(), v.end());
                s.median = v[v.size() / 2];
                s.p90 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(v.size())))];
                s.max = v.back();
                for (const double x : v)
                    s.total += x;
                return s;
            }

            std::string jsonString(const std::string &s)
            {
                std::string out = "\"";
                for (const char c : s)
                {
                    if (c == '"' || c == '\\')
                        out += '\\';
                    if (static_cast<unsigned char>(c) < 0x20)
                    {
                        char buffer[8];
                        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                        out += buffer;
                        continue;
                    }
                    out += c;
                }
                return out + "\"";
            }

            std::string jsonNumber(double v)
            {
                if (!std::isfinite(v))
                    return "null";
                char buffer[64];
                std::snprintf(buffer, sizeof buffer, "%.10g", v);
                return buffer;
            }
        }  // namespace

        void writeMetricsJson(const std::string &path, const ExplorationResult &result, std::optional<double> oracleLength)
        {
            const ExplorationMetrics &m = result.metrics;
            std::ostringstream o;
            auto field = [&o](const std::string &key, const std::string &value, bool last = false)
            { o << "  " << jsonString(key) << ": " << value << (last ? "\n" : ",\n"); };
            o << "{\n";
            field("strategy", jsonString(m.strategy));
            field("planner", jsonString(m.planner));
            field("labeller", jsonString(m.labeller));
            field("optimize", m.optimize ? "true" : "false");
            field("map", jsonString(m.map));
            field("seed", std::to_string(m.seed));
            field("path_length_m", jsonNumber(m.pathLength));
            field("mission_time_s", jsonNumber(m.missionTime));
            field("travel_time_s", jsonNumber(m.travelTime));
            field("compute_time_s", jsonNumber(m.computeTime));
            field("mapping_time_s", jsonNumber(m.mappingTime));
            field("wall_time_s", jsonNumber(m.wallTime));
            field("coverage", jsonNumber(m.coverage));
            field("final_entropy_bits", jsonNumber(m.finalEntropy));
            field("explored_area_m2", jsonNumber(m.exploredArea));
            field("reachable_free_area_m2", jsonNumber(m.reachableFreeArea));
            field("decisions", std::to_string(m.decisions));
            field("replans", std::to_string(m.replans));
            field("replans_blocked", std::to_string(m.replansBlocked));
            field("replans_target_explored", std::to_string(m.replansExplored));
            field("replans_new_room", std::to_string(m.replansNewRoom));
            field("blacklisted", std::to_string(m.blacklisted));
            field("planning_failures", std::to_string(m.planningFailures));
            field("collisions", std::to_string(m.collisions));
            field("edges_invalidated", std::to_string(m.edgesInvalidated));
            field("clusters_blocked", std::to_string(m.clustersBlocked));
            field("scans", std::to_string(m.scans));
            field("road_map_vertices", std::to_string(m.roadMapVertices));
            if (oracleLength)
            {
                field("oracle_path_length_m", jsonNumber(*oracleLength));
                field("path_length_over_oracle", jsonNumber(*oracleLength > 0.0 ? m.pathLength / *oracleLength :
                                                                                   std::nan("")));
            }
            std::vector<double> detection, planning, optimization, decision;
            for (const auto &d : result.decisions)
            {
                detection.push_back(d.detectionTime);
                planning.push_back(d.planningTime);
                optimization.push_back(d.optimizationTime);
                decision.push_back(d.decisionTime);
            }
            auto timing = [&](const std::string &key, const std::vector<double> &v)
            {
                const Summary s = summarize(v);
                field(key, "{\"median\": " + jsonNumber(s.median) + ", \"p90\": " + jsonNumber(s.p90) +
                               ", \"max\": " + jsonNumber(s.max) + ", \"total\": " + jsonNumber(s.total) + "}");
            };
            timing("frontier_detection_time_s", detection);
            timing("decision_time_s", decision);
            timing("planning_time_s", planning);
            timing("optimization_time_s", optimization);
            field("finished", m.finished ? "true" : "false");
            field("stop_reason", jsonString(m.stopReason), true);
            o << "}\n";
            writeFileAtomically(path, o.str());
        }

        void writeTimeSeriesCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "mission_time_s,travel_time_s,path_length_m,entropy_bits,explored_area_m2,coverage\n";
            for (const auto &s : result.timeSeries)
                o << jsonNumber(s.missionTime) << ',' << jsonNumber(s.travelTime) << ',' << jsonNumber(s.pathLength)
                  << ',' << jsonNumber(s.entropy) << ',' << jsonNumber(s.exploredArea) << ',' << jsonNumber(s.coverage)
                  << '\n';
            writeFileAtomically(path, o.str());
        }

        void writeTrajectoryCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "travel_time_s,x_m,y_m,yaw_rad\n";
            for (const auto &t : result.trajectory)
                o << jsonNumber(t.travelTime) << ',' << jsonNumber(t.pose.x) << ',' << jsonNumber(t.pose.y) << ','
                  << jsonNumber(t.pose.yaw) << '\n';
            writeFileAtomically(path, o.str());
        }

        void writeDecisionsCsv(const std::string &path, const ExplorationResult &result)
        {
            std::ostringstream o;
            o << "mission_time_s,robot_x_m,robot_y_m,goal_x_m,goal_y_m,clusters,candidates,planned,planned_length_m,"
                 "detection_time_s,decision_time_s,planning_time_s,optimization_time_s,reason\n";
            for (const auto &d : result.decisions)
            {
                std::string reason = d.reason;
                std::replace(reason.begin(), reason.end(), ',', ';');
                o << jsonNumber(d.missionTime) << ',' << jsonNumber(d.robot.x()) << ',' << jsonNumber(d.robot.y()) << ','
                  << jsonNumber(d.goal.x()) << ',' << jsonNumber(d.goal.y()) << ',' << d.clusters << ',' << d.candidates
                  << ',' << (d.planned ? 1 : 0) << ',' << jsonNumber(d.plannedLength) << ','
                  << jsonNumber(d.detectionTime) << ',' << jsonNumber(d.decisionTime) << ','
                  << jsonNumber(d.planningTime) << ',' << jsonNumber(d.optimizationTime) << ',' << reason << '\n';
            }
            writeFileAtomically(path, o.str());
        }

        std::size_t countTrajectoryCollisions(const World &world, const std::vector<TrajectoryPoint> &trajectory,
                                              double radius, double step)
        {
            requirePositive(step, "countTrajectoryCollisions: step [m]");
            std::size_t collisions = 0;
            for (std::size_t i = 0; i < trajectory.size(); ++i)
            {
                const Position b(trajectory[i].pose.x, trajectory[i].pose.y);
                const Position a = i == 0 ? b : Position(trajectory[i - 1].pose.x, trajectory[i - 1].pose.y);
                if (!segmentFitsTruth(world, a, b, radius, step))
                    ++collisions;
            }
            return collisions;
        }
    }  // namespace evaluation
}  // namespace srm
