/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/SRM.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

namespace srm
{
    namespace planners
    {
        namespace magic
        {
            /** \brief Rays of one virtual scan. */
            static const unsigned int RAYS_PER_SCAN = 36;
            /** \brief Fraction of the space's maximum extent used as ray length when no range is set. */
            static const double RANGE_FRACTION = 0.1;
            /** \brief Virtual scans between two searches for a solution. */
            static const unsigned int SCANS_PER_SEARCH = 4;
            /** \brief Default bridging and reconnection radius [m]. */
            static const double BRIDGE_RADIUS = 2.0;
        }  // namespace magic
    }  // namespace planners
}  // namespace srm

namespace ob = ompl::base;
namespace og = ompl::geometric;

srm::planners::SRM::SRM(const ob::SpaceInformationPtr &si) : ob::Planner(si, "SRM")
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = true;
    specs_.optimizingPaths = false;
    specs_.multithreaded = false;
    specs_.directed = false;
    raysPerScan_ = magic::RAYS_PER_SCAN;
    bridgeRadius_ = magic::BRIDGE_RADIUS;
    reconnectRadius_ = magic::BRIDGE_RADIUS;

    Planner::declareParam<double>("range", this, &SRM::setRange, &SRM::getRange, "0.:0.5:100.");
    Planner::declareParam<unsigned int>("rays_per_scan", this, &SRM::setRaysPerScan, &SRM::getRaysPerScan, "4:4:720");
    Planner::declareParam<double>("min_vertex_distance", this, &SRM::setMinVertexDistance,
                                  &SRM::getMinVertexDistance, "0.:0.05:5.");
    Planner::declareParam<unsigned int>("max_connection_attempts", this, &SRM::setMaxConnectionAttempts,
                                        &SRM::getMaxConnectionAttempts, "1:1:100");
    Planner::declareParam<unsigned int>("query_connections", this, &SRM::setQueryConnections,
                                        &SRM::getQueryConnections, "1:1:50");
    Planner::declareParam<double>("bridge_radius", this, &SRM::setBridgeRadius, &SRM::getBridgeRadius, "0.:0.5:20.");
    Planner::declareParam<double>("reconnect_radius", this, &SRM::setReconnectRadius, &SRM::getReconnectRadius,
                                  "0.:0.5:20.");
    Planner::declareParam<bool>("grow_given_roadmap", this, &SRM::setGrowGivenRoadMap, &SRM::getGrowGivenRoadMap,
                                "0,1");

    addPlannerProgressProperty("vertices INTEGER", [this] { return std::to_string(vertexCount_.load()); });
    addPlannerProgressProperty("edges INTEGER", [this] { return std::to_string(edgeCount_.load()); });
    addPlannerProgressProperty("lazy repairs INTEGER", [this] { return std::to_string(repairs_.load()); });
    addPlannerProgressProperty("virtual scans INTEGER", [this] { return std::to_string(virtualScans_.load()); });
    addPlannerProgressProperty("searches INTEGER", [this] { return std::to_string(searches_.load()); });
}

srm::planners::SRM::~SRM()
{
    freeQueryStates();
    freePlannerDataStates();
    if (scratchA_ != nullptr)
        si_->freeState(scratchA_);
    if (scratchB_ != nullptr)
        si_->freeState(scratchB_);
}

void srm::planners::SRM::setRoadMap(const RoadMap &roadMap)
{
    given_ = std::make_unique<RoadMap>(roadMap);
    clear();
}

void srm::planners::SRM::clearGivenRoadMap()
{
    given_.reset();
    clear();
}

void srm::planners::SRM::setup()
{
    Planner::setup();
    const auto &space = si_->getStateSpace();
    se2_ = space->getType() == ob::STATE_SPACE_SE2;
    if (!se2_ && !(space->getType() == ob::STATE_SPACE_REAL_VECTOR && space->getDimension() >= 2))
    {
        OMPL_ERROR("%s: needs a RealVectorStateSpace of dimension >= 2 or an SE2StateSpace", getName().c_str());
        setup_ = false;
        return;
    }
    effectiveRange_ = range_ > 0.0 ? range_ : magic::RANGE_FRACTION * space->getMaximumExtent();
    if (!pdef_ || !pdef_->hasOptimizationObjective())
        opt_ = std::make_shared<ob::PathLengthOptimizationObjective>(si_);
    else
        opt_ = pdef_->getOptimizationObjective();
    euclideanHeuristic_ = std::dynamic_pointer_cast<ob::PathLengthOptimizationObjective>(opt_) != nullptr;
    if (scratchA_ == nullptr)
        scratchA_ = si_->allocState();
    if (scratchB_ == nullptr)
        scratchB_ = si_->allocState();
    applyObjective();
}

void srm::planners::SRM::applyObjective()
{
    // Edge costs are the objective's motion costs between the vertex states, for the edges of a given road map
    // as for those the planner adds (growth, query connections, reconnection after lazy deletions).
    if (!opt_ || euclideanHeuristic_)
    {
        roadMap_.setEdgeCost({});
        return;
    }
    // The function is copied with the road map (getRoadMap()), so it owns what it uses rather than pointing here.
    const ob::SpaceInformationPtr si = si_;
    const ob::OptimizationObjectivePtr opt = opt_;
    const bool se2 = se2_;
    auto deleter = [si](ob::State *st) { si->freeState(st); };
    std::shared_ptr<ob::State> a(si->allocState(), deleter), b(si->allocState(), deleter);
    auto write = [si, se2](ob::State *st, const Position &p)
    {
        if (se2)
        {
            st->as<ob::SE2StateSpace::StateType>()->setXY(p.x(), p.y());
            st->as<ob::SE2StateSpace::StateType>()->setYaw(0.0);
            return;
        }
        auto *r = st->as<ob::RealVectorStateSpace::StateType>();
        r->values[0] = p.x();
        r->values[1] = p.y();
        for (unsigned int i = 2; i < si->getStateDimension(); ++i)
            r->values[i] = 0.0;
    };
    roadMap_.setEdgeCost(
        [opt, a, b, write](const Position &p, const Position &q)
        {
            write(a.get(), p);
            write(b.get(), q);
            return opt->motionCost(a.get(), b.get()).value();
        });
}

void srm::planners::SRM::freeQueryStates()
{
    for (auto &entry : queryStates_)
        si_->freeState(entry.second);
    queryStates_.clear();
    for (auto *st : pendingGoals_)
        si_->freeState(st);
    pendingGoals_.clear();
}

void srm::planners::SRM::clear()
{
    Planner::clear();
    freeQueryStates();
    freePlannerDataStates();
    startVertices_.clear();
    goalVertices_.clear();
    roadMap_ = given_ ? *given_ : RoadMap();
    if (isSetup())
        applyObjective();
    nextScanVertex_ = 0;
    repairs_ = 0;
    virtualScans_ = 0;
    searches_ = 0;
    updateProgress();
}

void srm::planners::SRM::clearQuery()
{
    // Keep the road map, including the vertices that the last query added (as PRM keeps its milestones), but
    // forget which of them were the start and the goal. (Planner::clearQuery() would call clear().)
    pis_.restart();
    startVertices_.clear();
    goalVertices_.clear();
    for (auto *st : pendingGoals_)
        si_->freeState(st);
    pendingGoals_.clear();
}

srm::Position srm::planners::SRM::positionOf(const ob::State *state) const
{
    if (se2_)
    {
        const auto *s = state->as<ob::SE2StateSpace::StateType>();
        return Position(s->getX(), s->getY());
    }
    const auto *s = state->as<ob::RealVectorStateSpace::StateType>();
    return Position(s->values[0], s->values[1]);
}

void srm::planners::SRM::setPosition(ob::State *state, const Position &p) const
{
    if (se2_)
    {
        auto *s = state->as<ob::SE2StateSpace::StateType>();
        s->setXY(p.x(), p.y());
        s->setYaw(0.0);
        return;
    }
    auto *s = state->as<ob::RealVectorStateSpace::StateType>();
    s->values[0] = p.x();
    s->values[1] = p.y();
    for (unsigned int i = 2; i < si_->getStateDimension(); ++i)
        s->values[i] = 0.0;
}

const ob::State *srm::planners::SRM::vertexState(std::size_t v) const
{
    const auto it = queryStates_.find(v);
    if (it != queryStates_.end())
        return it->second;
    setPosition(scratchA_, roadMap_.vertex(v).position);
    return scratchA_;
}

bool srm::planners::SRM::checkSegment(const ob::State *a, const ob::State *b) const
{
    return si_->checkMotion(a, b);
}

void srm::planners::SRM::updateProgress()
{
    vertexCount_ = roadMap_.vertexCount();
    edgeCount_ = roadMap_.edgeCount();
}

std::size_t srm::planners::SRM::connectState(const ob::State *state, const Position &position,
                                             std::optional<std::size_t> v)
{
    // Motions are checked before the vertex exists, so that a goal joins the road map only once connected.
    std::vector<std::pair<std::size_t, double>> valid;
    for (const std::size_t u : roadMap_.nearestK(position, queryConnections_ + 1))
    {
        if (v && (u == *v || roadMap_.hasEdge(u, *v)))
            continue;
        const auto it = queryStates_.find(u);
        const ob::State *other = it != queryStates_.end() ? it->second : nullptr;
        if (other == nullptr)
        {
            setPosition(scratchB_, roadMap_.vertex(u).position);
            other = scratchB_;
        }
        if (valid.size() < queryConnections_ && si_->checkMotion(state, other))
            valid.emplace_back(u, opt_->motionCost(state, other).value());
    }
    if (valid.empty())
        return 0;
    const std::size_t w = v ? *v : roadMap_.addVertex(position);
    if (!v)
        queryStates_[w] = si_->cloneState(state);
    for (const auto &[u, cost] : valid)
        roadMap_.addEdge(u, w, EdgeValidity::Valid, cost);
    lastConnected_ = w;
    return valid.size();
}

std::optional<std::size_t> srm::planners::SRM::addQueryVertex(const ob::State *state, bool mustConnect)
{
    const Position p = positionOf(state);
    std::optional<std::size_t> v;
    if (connectState(state, p, std::nullopt) > 0)
        v = lastConnected_;
    else if (!mustConnect)
    {
        // An empty road map (or one the state cannot reach yet) gets the state as a root.
        v = roadMap_.addVertex(p);
        queryStates_[*v] = si_->cloneState(state);
    }
    updateProgress();
    return v;
}

void srm::planners::SRM::growOnce()
{
    const std::size_t n = roadMap_.vertexCount();
    if (n == 0)
        return;
    // New vertices are scanned in the order they were added (the frontier of the road map first); once every
    // vertex has been scanned, scan vertices chosen uniformly at random.
    const std::size_t from = nextScanVertex_ < n ? nextScanVertex_++ : static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(n - 1)));
    const Position origin = roadMap_.vertex(from).position;
    ob::State *originState = si_->allocState();
    si_->copyState(originState, vertexState(from));
    ob::State *rayEnd = si_->allocState();
    ob::State *candidateState = si_->allocState();

    const double offset = rng_.uniform01() * 2.0 * M_PI / raysPerScan_;
    // Beyond Alg. 1: bridging edges join the trees that several roots (starts, a given road map that a start does
    // not reach) or lazy deletions leave behind (RoadMapParams::bridgeRadius).
    RoadMapParams params = params_;
    params.bridgeRadius = bridgeRadius_;
    auto checker = [this, candidateState](const Position &a, const Position &b) {
        setPosition(candidateState, a);
        setPosition(scratchB_, b);
        return si_->checkMotion(candidateState, scratchB_);
    };
    for (unsigned int r = 0; r < raysPerScan_; ++r)
    {
        const double angle = offset + 2.0 * M_PI * r / raysPerScan_;
        Position end = origin + effectiveRange_ * Position(std::cos(angle), std::sin(angle));
        setPosition(rayEnd, end);
        si_->enforceBounds(rayEnd);
        end = positionOf(rayEnd);
        // The ray's range: the free part of the motion from the vertex, by the problem's motion validator.
        std::pair<ob::State *, double> lastValid(nullptr, 0.0);
        double fraction = 1.0;
        if (!si_->checkMotion(originState, rayEnd, lastValid))
            fraction = std::max(0.0, lastValid.second);
        const double t = rng_.uniform01() * fraction;
        const Position candidate = origin + t * (end - origin);
        setPosition(candidateState, candidate);
        if (!si_->isValid(candidateState))
            continue;
        const auto added = roadMap_.addCandidate(candidate, checker, params, nullptr, EdgeValidity::Valid);
        if (!added)
            continue;
        // Edge costs from the objective (the road map made them lengths), for the Alg. 1 edge and the bridges.
        for (const std::size_t u : roadMap_.neighbors(*added))
        {
            setPosition(candidateState, candidate);
            setPosition(scratchB_, roadMap_.vertex(u).position);
            roadMap_.edge(u, *added)->cost = opt_->motionCost(candidateState, scratchB_).value();
        }
    }
    si_->freeState(originState);
    si_->freeState(rayEnd);
    si_->freeState(candidateState);
    ++virtualScans_;
    updateProgress();
}

ob::PlannerStatus srm::planners::SRM::solve(const ob::PlannerTerminationCondition &ptc)
{
    checkValidity();
    if (!isSetup())
        setup();
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
    {
        OMPL_ERROR("%s: Unknown type of goal", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }

    // Start states become road-map vertices (the root of the road map when it is empty). Goal states join the road
    // map only when a motion to it is valid: Alg. 1 connects every candidate to one vertex, so a goal added as a
    // second root would grow a second tree that never meets the first.
    while (const ob::State *st = pis_.nextStart())
        startVertices_.push_back(*addQueryVertex(st, false));
    if (startVertices_.empty())
    {
        OMPL_ERROR("%s: There are no valid initial states!", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }
    if (!goal->couldSample())
    {
        OMPL_ERROR("%s: Insufficient states in sampleable goal region", getName().c_str());
        return ob::PlannerStatus::INVALID_GOAL;
    }
    if (goalVertices_.empty() && pendingGoals_.empty())
    {
        const ob::State *st = pis_.nextGoal(ptc);
        if (st == nullptr)
        {
            OMPL_ERROR("%s: Unable to find any valid goal states", getName().c_str());
            return ob::PlannerStatus::INVALID_GOAL;
        }
        pendingGoals_.push_back(si_->cloneState(st));
    }
    OMPL_INFORM("%s: Starting with %zu vertices", getName().c_str(), roadMap_.vertexCount());

    const bool mayGrow = !given_ || growGiven_;
    roadMap_.setReconnection(reconnectRadius_);
    auto stop = [&ptc] { return ptc(); };
    std::optional<RoadMapPath> best;
    auto segment = [this](const Position &a, const Position &b) {
        // Lazy check of an edge, between the vertex positions (yaw 0 for SE2, as every road-map state).
        setPosition(scratchA_, a);
        setPosition(scratchB_, b);
        return si_->checkMotion(scratchA_, scratchB_);
    };

    while (!ptc())
    {
        for (auto it = pendingGoals_.begin(); it != pendingGoals_.end();)
        {
            if (const auto v = addQueryVertex(*it, true))
            {
                goalVertices_.push_back(*v);
                si_->freeState(*it);
                it = pendingGoals_.erase(it);
            }
            else
                ++it;
        }
        for (const std::size_t s : startVertices_)
        {
            for (const std::size_t g : goalVertices_)
            {
                auto path = roadMap_.findPath(s, g, segment, stop, euclideanHeuristic_ ? 1.0 : 0.0);
                if (path)
                {
                    repairs_ += path->repairs;
                    searches_ += path->searches;
                    if (!best || path->cost < best->cost)
                        best = std::move(path);
                }
            }
        }
        updateProgress();
        if (best || !mayGrow || ptc())
            break;
        for (unsigned int k = 0; k < magic::SCANS_PER_SEARCH && !ptc(); ++k)
            growOnce();
        // Sample more goal states while the goal region offers them.
        if (goal->maxSampleCount() > goalVertices_.size() + pendingGoals_.size() && pis_.haveMoreGoalStates())
            if (const ob::State *st = pis_.nextGoal())
                pendingGoals_.push_back(si_->cloneState(st));
    }

    if (best)
    {
        auto path = std::make_shared<og::PathGeometric>(si_);
        for (const std::size_t v : best->vertices)
            path->append(vertexState(v));
        ob::PlannerSolution psol(path);
        psol.setPlannerName(getName());
        pdef_->addSolutionPath(psol);
        OMPL_INFORM("%s: Solution with %zu vertices, cost %.3f, %zu lazy repairs; road map has %zu vertices",
                    getName().c_str(), best->vertices.size(), best->cost, best->repairs, roadMap_.vertexCount());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }

    // Approximate solution: the path to the vertex nearest the goal among those reachable from a start.
    double bestDistance = std::numeric_limits<double>::infinity();
    std::optional<RoadMapPath> approx;
    for (const std::size_t s : startVertices_)
    {
        double d = 0.0;
        goal->isSatisfied(vertexState(s), &d);
        if (d < bestDistance)
        {
            bestDistance = d;
            approx = RoadMapPath{{s}, 0.0, 0, 0};
        }
        for (const std::size_t u : roadMap_.neighbors(s))
        {
            goal->isSatisfied(vertexState(u), &d);
            if (d < bestDistance)
            {
                auto p = roadMap_.findPath(s, u, segment, {}, euclideanHeuristic_ ? 1.0 : 0.0);
                if (p)
                {
                    bestDistance = d;
                    approx = std::move(p);
                }
            }
        }
    }
    if (approx && approx->vertices.size() > 1)
    {
        auto path = std::make_shared<og::PathGeometric>(si_);
        for (const std::size_t v : approx->vertices)
            path->append(vertexState(v));
        pdef_->addSolutionPath(path, true, bestDistance, getName());
        OMPL_INFORM("%s: Approximate solution, %.3f from the goal", getName().c_str(), bestDistance);
        return ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }
    OMPL_INFORM("%s: No solution; road map has %zu vertices", getName().c_str(), roadMap_.vertexCount());
    return ob::PlannerStatus::TIMEOUT;
}

void srm::planners::SRM::getPlannerData(ob::PlannerData &data) const
{
    Planner::getPlannerData(data);
    // PlannerData keeps pointers to the planner's states (until decoupleFromPlanner()): the road map stores
    // positions, so states are made here and owned by the planner until the next call or clear().
    freePlannerDataStates();
    auto &states = plannerDataStates_;
    states.resize(roadMap_.vertexCount(), nullptr);
    for (std::size_t v = 0; v < roadMap_.vertexCount(); ++v)
    {
        states[v] = si_->allocState();
        si_->copyState(states[v], vertexState(v));
    }
    for (const std::size_t v : startVertices_)
        data.addStartVertex(ob::PlannerDataVertex(states[v]));
    for (const std::size_t v : goalVertices_)
        data.addGoalVertex(ob::PlannerDataVertex(states[v]));
    for (std::size_t v = 0; v < roadMap_.vertexCount(); ++v)
        data.addVertex(ob::PlannerDataVertex(states[v]));
    for (const auto &[u, v] : roadMap_.edges())
    {
        const ob::Cost w(roadMap_.edge(u, v)->cost);
        data.addEdge(ob::PlannerDataVertex(states[u]), ob::PlannerDataVertex(states[v]), ob::PlannerDataEdge(), w);
        data.addEdge(ob::PlannerDataVertex(states[v]), ob::PlannerDataVertex(states[u]), ob::PlannerDataEdge(), w);
    }
    data.properties["lazy repairs INTEGER"] = std::to_string(repairs_.load());
    data.properties["virtual scans INTEGER"] = std::to_string(virtualScans_.load());
}

void srm::planners::SRM::freePlannerDataStates() const
{
    for (auto *st : plannerDataStates_)
        si_->freeState(st);
    plannerDataStates_.clear();
}
