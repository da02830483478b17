/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The exploration loop: sense -> update -> detect -> decide -> plan -> execute. Its parts are each in their own file:
// ExplorationMaps (the hybrid map and its update), Candidates (frontier clusters -> goals), PlannerBackend (how
// distances, goals and paths are computed: road map, grid or OMPL sampling planner), GoalBook (blacklist and
// give-ups), PathFollower (turning and driving), ExplorationWriters and ExplorationRender (outputs).

#include "srm/evaluation/Exploration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <optional>

#include <ompl/geometric/PathGeometric.h>

#include "srm/Exceptions.h"
#include "srm/GridSearch.h"
#include "srm/detail/Format.h"
#include "srm/evaluation/Candidates.h"
#include "srm/evaluation/ExplorationMaps.h"
#include "srm/evaluation/GoalBook.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/PathFollower.h"
#include "srm/evaluation/PlannerBackend.h"
#include "srm/evaluation/PlanningContext.h"
#include "srm/optimization/CEMPathOptimizer.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/ExplorationStrategy.h"
#include "srm/planners/GridSetup.h"

namespace og = ompl::geometric;

namespace srm
{
    namespace evaluation
    {
        namespace
        {
            using Clock = std::chrono::steady_clock;
            using detail::formatNumber;

            double seconds(Clock::time_point since)
            {
                return std::chrono::duration<double>(Clock::now() - since).count();
            }

            double length(const std::vector<Position> &p)
            {
                double l = 0.0;
                for (std::size_t i = 1; i < p.size(); ++i)
                    l += (p[i] - p[i - 1]).norm();
                return l;
            }

            ExplorationOptions validated(const ExplorationOptions &o)
            {
                o.validate();
                return o;
            }

            std::unique_ptr<planners::ExplorationStrategy> makeStrategy(const ExplorationOptions &o)
            {
                if (o.strategy == "srm")
                {
                    planners::SrmStrategyOptions so;
                    so.lambda = o.decisionLambda;
                    return std::make_unique<planners::SrmStrategy>(so);
                }
                return planners::createStrategy(o.strategy);
            }

            std::unique_ptr<SemanticLabeller> makeLabeller(const World &w, const ExplorationOptions &o)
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

            /** The start pose, checked: inside the map, and the robot fits there. */
            Pose2D checkedStart(const World &w, const ExplorationOptions &options)
            {
                const Pose2D start = explorationStart(w, options);
                const Position sp(start.x, start.y);
                if (!w.geometry().worldToCell(sp))
                    throw InvalidArgument("start (" + formatNumber(start.x) + ", " + formatNumber(start.y) +
                                          ") is outside the map '" + w.name() + "'");
                if (!w.discFits(sp, options.robot.radius))
                    throw InvalidArgument("start (" + formatNumber(start.x) + ", " + formatNumber(start.y) +
                                          "): a robot of radius " + formatNumber(options.robot.radius) +
                                          " m does not fit there in map '" + w.name() + "' (inside or touching a wall)");
                return start;
            }

        }  // namespace

        struct Exploration::Impl
        {
            const World *world;
            const ExplorationOptions options;
            std::unique_ptr<planners::ExplorationStrategy> strategy;
            const std::string plannerName;
            const bool optimize;
            /** Planning keeps planningMargin more than execution, so that range noise thickening a wall a little
                later does not invalidate the path being followed. */
            const double execRadius, planRadius;
            const Pose2D start;

            Laser laser;
            ompl::RNG rng;
            ExplorationMaps maps;
            PlanningContext planning;
            std::unique_ptr<PlannerBackend> backend;
            /** Tried in turn when the backend offers no candidate, and to plan when it fails: the grid with the
                planning clearance (unless the backend measures on it already), then with the execution clearance. */
            std::vector<std::unique_ptr<PlannerBackend>> fallbacks;
            std::unique_ptr<FrontierDetector> detector;
            GoalBook book;
            ExplorationResult result;
            PathFollower follower;

            double computeTime{0.0};
            double mappingTime{0.0};
            bool newRoom{false};
            FrontierResult frontiers;
            Position targetGoal{0.0, 0.0};
            double targetGain{0.0};
            std::vector<Index> targetCells;
            unsigned int noProgress{0};
            bool ended{false};
            Clock::time_point started;
            std::shared_ptr<const optimization::PathReward> reward;

            Impl(const World &w, const ExplorationOptions &o)
              : world(&w)
              , options(validated(o))
              , strategy(makeStrategy(o))
              , plannerName(options.planner.empty() ? strategy->defaultPlanner() : options.planner)
              , optimize(options.optimize.value_or(strategy->defaultOptimize()))
              , execRadius(executionClearance(options.robot.radius, w.geometry().resolution))
              , planRadius(execRadius + options.planningMargin)
              , start(checkedStart(w, options))
              , laser(o.laser, o.seed)
              , rng(o.seed * 2654435761u + 97u)
              , maps(OccupancyGrid(w.geometry(), o.sensorModel),
                     fieldRange(w, planRadius, options), planRadius + options.growthMargin,
                     options.roadMap, makeLabeller(w, o),
                     reachableFreeCells(w, Position(start.x, start.y), options.robot.radius),
                     [this] { return rng.uniform01(); })
              , planning(maps.grid(), maps.field(), planRadius, execRadius,
                        static_cast<std::uint_fast32_t>(options.seed * 7919u + 13u))
              , backend(createPlannerBackend(plannerName, planning, maps.roadMap(), backendOptions(options)))
              , fallbacks(makeFallbacks(*backend, planning))
              , detector(createFrontierDetector(options.frontierMethod, options.frontier))
              , book(w.geometry(), options.blacklistRadius)
              , follower(options.robot, w, planning, start, result.trajectory, result.metrics.collisions)
            {
                auto &m = result.metrics;
                m.strategy = strategy->name();
                m.planner = plannerName;
                m.labeller = maps.semantic().labeller().name();
                m.map = w.name();
                m.seed = options.seed;
                m.optimize = optimize;
                m.reachableFreeArea = static_cast<double>(maps.reachableCount()) * w.geometry().cellArea();
                started = Clock::now();
                scan();
            }

            static std::vector<std::unique_ptr<PlannerBackend>> makeFallbacks(const PlannerBackend &primary,
                                                                             PlanningContext &context)
            {
                std::vector<std::unique_ptr<PlannerBackend>> out;
                if (primary.name() != "grid")
                    out.push_back(std::make_unique<GridBackend>(context));
                // The recovery and the last resort through space not yet observed, always the last two.
                out.push_back(std::make_unique<GridBackend>(context, GridBackend::Clearance::Execution));
                out.push_back(std::make_unique<GridBackend>(context, GridBackend::Clearance::ThroughUnknown));
                return out;
            }

            /** How far the distance field of M_o must reach [m]: the largest clearance asked of it (the planning
                radius, the road map's growth check) and two cells, so that every test against a radius is exact.
                Nothing asks for more, and the field's updates cost (box + 4 range)^2 cells. */
            static double fieldRange(const World &w, double planRadius, const ExplorationOptions &o)
            {
                return std::max(planRadius, planRadius + o.growthMargin) + 2.0 * w.geometry().resolution;
            }

            static BackendOptions backendOptions(const ExplorationOptions &o)
            {
                BackendOptions b;
                b.planningTime = o.planningTime;
                b.iterations = o.plannerIterations;
                return b;
            }

            Position position() const
            {
                return follower.position();
            }

            double missionTime() const
            {
                return follower.travelTime() + (options.countComputeTime ? computeTime : 0.0);
            }

            // ---- sense and update -------------------------------------------------------------------------------

            void scan()
            {
                const auto t0 = Clock::now();
                newRoom = maps.integrate(laser.scan(*world, follower.pose())) || newRoom;
                mappingTime += seconds(t0);
                ++result.metrics.scans;
                record();
            }

            void record()
            {
                const GridGeometry &g = maps.grid().geometry();
                ExplorationSample sample;
                sample.missionTime = missionTime();
                sample.travelTime = follower.travelTime();
                sample.pathLength = follower.pathLength();
                sample.entropy = maps.grid().entropy();
                sample.exploredArea = static_cast<double>(maps.knownCells()) * g.cellArea();
                sample.coverage = maps.coverage();
                result.timeSeries.push_back(sample);
                result.trajectory.push_back({follower.travelTime(), follower.pose()});
            }

            // ---- information ------------------------------------------------------------------------------------

            GainRays gainRays() const
            {
                GainRays rays;
                rays.beams = 180;
                rays.maxRange = options.laser.maxRange;
                rays.clampNegative = true;
                return rays;
            }

            /** A goal whose scan would bring less is no candidate [bits]: half a bit per cell of the minimum cluster. */
            double minimumGain() const
            {
                return 0.5 * static_cast<double>(options.frontier.minClusterSize);
            }

            /** The goal is no longer worth reaching: a scan there would bring less than a fifth of what it promised
                when it was chosen (or less than the minimum gain). The frontier cells themselves are no test: a
                frontier recedes as the robot approaches, cell by cell. */
            bool targetExplored() const
            {
                const double gain = maps.grid().informationGain(targetGoal, gainRays());
                return gain < std::max(0.2 * targetGain, minimumGain());
            }

            const std::shared_ptr<const optimization::PathReward> &pathReward()
            {
                if (!reward)
                {
                    optimization::PathRewardOptions o;
                    o.lambda = options.lambda;
                    o.rays.maxRange = options.laser.maxRange;
                    o.rays.beams = 180;
                    reward = std::make_shared<optimization::PathReward>(maps.grid(), o);
                }
                return reward;
            }

            void optimizePath(std::vector<Position> &p, double &time)
            {
                const auto t0 = Clock::now();
                if (p.size() >= 2)
                {
                    const auto si = planning.planSetup()->getSpaceInformation();
                    const auto space = planning.planSetup()->getStateSpace();
                    optimization::CEMOptions o;
                    o.iterations = options.cemIterations;
                    o.samplesPerIteration = options.cemSamples;
                    o.seed = static_cast<std::uint_fast32_t>(options.seed * 31u + result.decisions.size());
                    o.maxSegmentLength = 2.0;
                    optimization::CEMPathOptimizer cem(si, pathReward(), o);
                    og::PathGeometric geometric(si);
                    for (const Position &x : p)
                        geometric.append(planners::toState(space, x).get());
                    cem.optimize(geometric, options.optimizationTime);
                    p = planners::pathPositions(geometric);
                }
                time += seconds(t0);
            }

            // ---- detect, decide, plan ---------------------------------------------------------------------------

            bool decide()
            {
                const auto t0 = Clock::now();
                DecisionRecord rec;
                rec.missionTime = missionTime();
                rec.robot = position();
                const auto td = Clock::now();
                frontiers = detector->detect(maps.grid(), maps.roadMap(), position());
                rec.detectionTime = seconds(td);
                rec.clusters = frontiers.clusters.size();
                reward.reset();

                const auto tc = Clock::now();
                result.metrics.edgesInvalidated += backend->prepare();
                const GridGeometry &g = maps.grid().geometry();
                const GainRays rays = gainRays();
                GoalFilter filter;
                filter.blacklisted = [this](const Position &p) { return book.isBlacklisted(p); };
                filter.information = [&](const Position &p) { return maps.grid().informationGain(p, rays); };
                filter.minInformation = minimumGain();
                planners::DecisionContext context;
                context.robot = position();
                // The backend's candidates; when it offers none (the road map cut off from every frontier, a
                // robot boxed in by walls seen since), each fallback's in turn.
                PlannerBackend *source = backend.get();
                std::size_t level = 0;  // 0: the backend, k: fallbacks[k - 1]
                context.candidates =
                    frontierCandidates(frontiers, *backend, position(), false, filter, book, maps.semantic(), g);
                if (context.candidates.empty() && backend->hasRelaxedDistances())
                    context.candidates =
                        frontierCandidates(frontiers, *backend, position(), true, filter, book, maps.semantic(), g);
                while (context.candidates.empty() && level < fallbacks.size())
                {
                    source = fallbacks[level++].get();
                    context.candidates =
                        frontierCandidates(frontiers, *source, position(), false, filter, book, maps.semantic(), g);
                }
                std::vector<bool> searched(fallbacks.size(), false);  // fallbacks[k] has computed its distances
                for (std::size_t k = 0; k < level; ++k)
                    searched[k] = true;
                // Clusters the run's planner has no goal for (a frontier cell its road map cannot be joined to) are
                // offered by the grid at the planning clearance, so that they are cleared when near, not fetched at
                // the end. completion: cluster -> the fallback that offered it.
                std::map<std::size_t, std::size_t> completion;
                if (!context.candidates.empty() && level == 0 && !fallbacks.empty() &&
                    fallbacks.front()->name() == "grid")
                {
                    for (const std::size_t cluster : completeCandidates(context.candidates, frontiers, *fallbacks.front(),
                                                                        position(), filter, book, maps.semantic(), g))
                        completion[cluster] = 0;
                    searched[0] = !completion.empty();  // it has searched then (when it added none, it may have too)
                }
                result.metrics.clustersBlocked = book.blockedClusters();
                rec.candidates = context.candidates.size();
                rec.candidatesFrom = source->name();
                if (context.candidates.empty())
                {
                    computeTime += seconds(t0);
                    finishWithoutCandidates();
                    return false;
                }
                if (level > 0)
                    ++result.metrics.fallbackDecisions;
                context.distanceBetween = source->distanceBetween();
                std::map<std::size_t, std::optional<std::vector<Position>>> raw, planned;
                std::map<std::size_t, std::string> plannedBy;
                auto ensureDistances = [&](std::size_t k)
                {
                    if (!searched[k])
                        fallbacks[k]->computeDistances(position(), false);
                    searched[k] = true;
                };
                double planningTime = 0.0, optimizationTime = 0.0;
                // The path to a candidate as planned (before optimization), once per cluster and decision.
                auto rawPlanFor = [&](const planners::TargetCandidate &c) -> const std::optional<std::vector<Position>> &
                {
                    auto it = raw.find(c.cluster);
                    if (it != raw.end())
                        return it->second;
                    const auto tp = Clock::now();
                    // A goal the run's planner led to in vain is planned by the recovery fallback (the last but
                    // one: makeFallbacks()).
                    const GoalBook::Entry *known = book.find(c.position);
                    const std::size_t recovery = fallbacks.size() - 2;
                    const bool recover = known && known->recovering && level <= recovery;
                    PlannerBackend *planner = recover ? fallbacks[recovery].get() : source;
                    std::size_t next = recover ? recovery + 1 : level;  // the first fallback to try after it
                    if (const auto offered = completion.find(c.cluster); !recover && offered != completion.end())
                    {
                        planner = fallbacks[offered->second].get();
                        next = offered->second + 1;
                    }
                    if (recover)
                        ensureDistances(recovery);
                    auto p = planner->plan(position(), c);
                    std::string by = planner->name();
                    // When it fails, the later fallbacks plan to the same goal.
                    for (std::size_t k = next; !p && k < fallbacks.size(); ++k)
                    {
                        ensureDistances(k);
                        p = fallbacks[k]->plan(position(), c);
                        by = fallbacks[k]->name();
                        if (p)
                            ++result.metrics.fallbackPlans;
                    }
                    planningTime += seconds(tp);
                    plannedBy[c.cluster] = p ? by : std::string();
                    return raw.emplace(c.cluster, std::move(p)).first->second;
                };
                auto planFor = [&](const planners::TargetCandidate &c) -> const std::optional<std::vector<Position>> &
                {
                    auto it = planned.find(c.cluster);
                    if (it != planned.end())
                        return it->second;
                    std::optional<std::vector<Position>> p = rawPlanFor(c);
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
                if (const auto it = completion.find(target.cluster); it != completion.end())
                {
                    rec.candidatesFrom = fallbacks[it->second]->name();
                    ++result.metrics.fallbackDecisions;
                }
                const auto &p = planFor(target);
                rec.plannedBy = plannedBy[target.cluster];
                rec.decisionTime = seconds(tc) - planningTime - optimizationTime;
                rec.planningTime = planningTime;
                rec.optimizationTime = optimizationTime;
                GoalBook::Entry &goal = book.entry(target.position);
                ++goal.attempts;
                if (!p || p->size() < 2)
                {
                    // Every planner of the chain failed, and it ends with the grid at the execution clearance, an
                    // exact planner: the goal is unreachable on the map as known now.
                    book.blacklist(goal);
                    result.metrics.blacklisted = book.blacklistedCount();
                    ++result.metrics.planningFailures;
                    follower.stop();
                }
                else
                {
                    rec.planned = true;
                    rec.plannedLength = length(*p);
                    follower.follow(*p);
                    targetGoal = target.position;
                    targetGain = target.information;
                    targetCells = frontiers.clusters[target.cluster].cells;
                }
                result.decisions.push_back(rec);
                computeTime += seconds(t0);
                return rec.planned;
            }

            // ---- execute ----------------------------------------------------------------------------------------

            void execute()
            {
                const double period = 1.0 / options.robot.scanRate;
                auto &m = result.metrics;
                newRoom = false;
                DecisionRecord &rec = result.decisions.back();
                const double driven0 = follower.pathLength(), entropy0 = maps.grid().entropy();
                const auto end = [&](const char *outcome)
                {
                    rec.outcome = outcome;
                    rec.driven = follower.pathLength() - driven0;
                    rec.entropyReduced = entropy0 - maps.grid().entropy();
                };
                end("arrived");  // a path that ends without a step
                while (follower.hasPath())
                {
                    const PathFollower::Outcome outcome = follower.advance(period);
                    if (outcome == PathFollower::Outcome::Blocked)
                    {
                        ++m.replans;
                        ++m.replansBlocked;
                        end("blocked");
                        break;
                    }
                    scan();
                    if (outcome == PathFollower::Outcome::Arrived)
                    {
                        // Arrived and scanned: a goal that still promises half of what it did is unobservable from
                        // here (what the gain model sees through is no line of sight for the laser).
                        if (maps.grid().informationGain(targetGoal, gainRays()) >=
                            std::max(0.5 * targetGain, minimumGain()))
                        {
                            book.block(targetCells);
                            m.clustersBlocked = book.blockedClusters();
                        }
                        end("arrived");
                        break;
                    }
                    if (missionTime() >= options.missionTimeLimit)
                    {
                        end("time_limit");
                        break;
                    }
                    if (follower.remainingPathBlocked())
                    {
                        ++m.replans;
                        ++m.replansBlocked;
                        end("blocked");
                        break;
                    }
                    if (targetExplored())
                    {
                        ++m.replans;
                        ++m.replansExplored;
                        end("target_explored");
                        break;
                    }
                    if (newRoom && strategy->replanOnNewRoom())
                    {
                        ++m.replans;
                        ++m.replansNewRoom;
                        end("new_room");
                        break;
                    }
                }
            }

            /** \a left: why the clusters of the last detection are left, when the caller has classified them
                already (classifyClustersLeft()). */
            void finish(bool finished, const std::string &reason,
                        std::optional<std::map<std::string, std::size_t>> left = std::nullopt)
            {
                ended = true;
                auto &m = result.metrics;
                m.finished = finished;
                m.stopReason = reason;
                m.pathLength = follower.pathLength();
                m.travelTime = follower.travelTime();
                m.computeTime = computeTime;
                m.missionTime = missionTime();
                m.mappingTime = mappingTime;
                m.wallTime = seconds(started);
                m.coverage = maps.coverage();
                m.finalEntropy = maps.grid().entropy();
                m.exploredArea = static_cast<double>(maps.knownCells()) * maps.grid().geometry().cellArea();
                m.decisions = result.decisions.size();
                m.roadMapVertices = maps.roadMap().vertexCount();
                countClustersLeft(left ? std::move(*left) : classifyClustersLeft());
            }

            /** No backend offers a candidate: "explored" when every cluster left is unreachable, unobservable or low
                in information (nothingLeftToExplore()), "stuck" otherwise. */
            void finishWithoutCandidates()
            {
                std::map<std::string, std::size_t> left = classifyClustersLeft();
                const bool done = nothingLeftToExplore(left);
                finish(done, done ? "explored" : "stuck", std::move(left));
            }

            std::map<std::string, std::size_t> classifyClustersLeft() const
            {
                return clustersLeftByReason(frontiers, maps.grid(), maps.field(), position(), execRadius, book,
                                            gainRays(), minimumGain());
            }

            /** The clusters of the last detection, those the robot could reach, and why they are left. */
            void countClustersLeft(std::map<std::string, std::size_t> left)
            {
                auto &m = result.metrics;
                m.clustersLeft = frontiers.clusters.size();
                m.clustersLeftByReason = std::move(left);
                m.reachableClustersLeft = m.clustersLeft - (m.clustersLeftByReason.count("unreachable")
                                                                ? m.clustersLeftByReason.at("unreachable")
                                                                : 0);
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
                const std::size_t knownBefore = maps.knownCells();
                const bool planned = decide();
                if (ended)
                    return false;
                const Position goal = result.decisions.back().goal;
                if (planned)
                    execute();
                const bool progress = maps.knownCells() >= knownBefore + options.frontier.minClusterSize;
                if (progress)
                    noProgress = 0;
                else if (planned)
                {
                    ++noProgress;
                    GoalBook::Entry &g = book.entry(goal);
                    if (!g.blacklisted && g.attempts >= options.maxAttempts)
                    {
                        if (!g.recovering)
                        {
                            // Tried as often as allowed with the run's planner: the recovery fallback next.
                            g.recovering = true;
                            g.attempts = 0;
                        }
                        else
                        {
                            book.blacklist(g);
                            result.metrics.blacklisted = book.blacklistedCount();
                        }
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
            return impl_->maps.grid();
        }

        const RoadMap &Exploration::roadMap() const
        {
            return impl_->maps.roadMap();
        }

        const SemanticMap &Exploration::semanticMap() const
        {
            return impl_->maps.semantic();
        }

        const Pose2D &Exploration::pose() const
        {
            return impl_->follower.pose();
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
            return impl_->follower.path();
        }

        const std::vector<std::uint8_t> &Exploration::reachableCells() const
        {
            return impl_->maps.reachable();
        }
    }  // namespace evaluation
}  // namespace srm
