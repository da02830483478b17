/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/SRM.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <tuple>
#include <typeinfo>
#include <utility>
#include <vector>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include "SRMGraph.h"

// ---- the planner ---------------------------------------------------------------------------------------------------

srm::planners::SRM::SRM(const ob::SpaceInformationPtr &si)
  : ob::Planner(si, "SRM"), impl_(std::make_unique<Impl>(*this))
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = true;
    specs_.optimizingPaths = false;
    specs_.multithreaded = false;
    specs_.directed = false;
    specs_.provingSolutionNonExistence = false;
    specs_.canReportIntermediateSolutions = false;

    Planner::declareParam<double>("range", this, &SRM::setRange, &SRM::getRange, "0.:0.5:100.");
    Planner::declareParam<unsigned int>("rays_per_scan", this, &SRM::setRaysPerScan, &SRM::getRaysPerScan, "4:4:720");
    Planner::declareParam<double>("min_vertex_distance", this, &SRM::setMinVertexDistance, &SRM::getMinVertexDistance,
                                  "0.:0.05:5.");
    Planner::declareParam<unsigned int>("max_connection_attempts", this, &SRM::setMaxConnectionAttempts,
                                        &SRM::getMaxConnectionAttempts, "1:1:100");
    Planner::declareParam<unsigned int>("query_connections", this, &SRM::setQueryConnections, &SRM::getQueryConnections,
                                        "1:1:50");
    Planner::declareParam<double>("bridge_radius", this, &SRM::setBridgeRadius, &SRM::getBridgeRadius, "0.:0.5:20.");
    Planner::declareParam<double>("reconnect_radius", this, &SRM::setReconnectRadius, &SRM::getReconnectRadius,
                                  "0.:0.5:20.");
    Planner::declareParam<bool>("grow_given_roadmap", this, &SRM::setGrowGivenRoadMap, &SRM::getGrowGivenRoadMap,
                                "0,1");
    Planner::declareParam<bool>("heuristic", this, &SRM::setHeuristic, &SRM::getHeuristic, "0,1");

    addPlannerProgressProperty("vertices INTEGER", [this] { return std::to_string(vertexCount_.load()); });
    addPlannerProgressProperty("edges INTEGER", [this] { return std::to_string(edgeCount_.load()); });
    addPlannerProgressProperty("lazy repairs INTEGER", [this] { return std::to_string(repairs_.load()); });
    addPlannerProgressProperty("virtual scans INTEGER", [this] { return std::to_string(virtualScans_.load()); });
    addPlannerProgressProperty("searches INTEGER", [this] { return std::to_string(searches_.load()); });
}

srm::planners::SRM::~SRM() = default;

namespace
{
    /** \brief \a value as a finite, non-negative parameter \a name of \a planner, or an ompl::Exception naming both. */
    double nonNegative(const std::string &planner, const char *name, double value)
    {
        if (!(value >= 0.0) || !std::isfinite(value))
            throw ompl::Exception(planner,
                                  std::string(name) + " must be finite and >= 0, got " + std::to_string(value));
        return value;
    }

    /** \brief \a value as a positive count parameter \a name of \a planner, or an ompl::Exception. */
    unsigned int positive(const std::string &planner, const char *name, unsigned int value)
    {
        if (value == 0)
            throw ompl::Exception(planner, std::string(name) + " must be at least 1");
        return value;
    }
}  // namespace

void srm::planners::SRM::setLocalSeed(std::uint_fast32_t seed)
{
    impl_->rng.setLocalSeed(seed);
}

void srm::planners::SRM::setRange(double range)
{
    impl_->range = nonNegative(getName(), "range", range);
    setup_ = false;
}
double srm::planners::SRM::getRange() const
{
    return impl_->range;
}
void srm::planners::SRM::setRaysPerScan(unsigned int rays)
{
    impl_->raysPerScan = positive(getName(), "rays_per_scan", rays);
}
unsigned int srm::planners::SRM::getRaysPerScan() const
{
    return impl_->raysPerScan;
}
void srm::planners::SRM::setMinVertexDistance(double d)
{
    impl_->minVertexDistance = nonNegative(getName(), "min_vertex_distance", d);
    setup_ = false;
}
double srm::planners::SRM::getMinVertexDistance() const
{
    return impl_->minVertexDistance;
}
void srm::planners::SRM::setMaxConnectionAttempts(unsigned int n)
{
    impl_->maxConnectionAttempts = positive(getName(), "max_connection_attempts", n);
}
unsigned int srm::planners::SRM::getMaxConnectionAttempts() const
{
    return impl_->maxConnectionAttempts;
}
void srm::planners::SRM::setQueryConnections(unsigned int k)
{
    impl_->queryConnections = positive(getName(), "query_connections", k);
}
unsigned int srm::planners::SRM::getQueryConnections() const
{
    return impl_->queryConnections;
}
void srm::planners::SRM::setBridgeRadius(double r)
{
    impl_->bridgeRadius = nonNegative(getName(), "bridge_radius", r);
    setup_ = false;
}
double srm::planners::SRM::getBridgeRadius() const
{
    return impl_->bridgeRadius;
}
void srm::planners::SRM::setReconnectRadius(double r)
{
    impl_->reconnectRadius = nonNegative(getName(), "reconnect_radius", r);
}
double srm::planners::SRM::getReconnectRadius() const
{
    return impl_->reconnectRadius;
}
void srm::planners::SRM::setGrowGivenRoadMap(bool grow)
{
    impl_->growGiven = grow;
}
bool srm::planners::SRM::getGrowGivenRoadMap() const
{
    return impl_->growGiven;
}
void srm::planners::SRM::setHeuristic(bool use)
{
    impl_->useHeuristic = use;
}
bool srm::planners::SRM::getHeuristic() const
{
    return impl_->useHeuristic;
}
std::size_t srm::planners::SRM::getRepairCount() const
{
    return repairs_.load();
}
std::size_t srm::planners::SRM::getVirtualScanCount() const
{
    return virtualScans_.load();
}
std::size_t srm::planners::SRM::getSearchCount() const
{
    return searches_.load();
}
std::size_t srm::planners::SRM::getVertexCount() const
{
    return impl_->vertexCount();
}
std::size_t srm::planners::SRM::getEdgeCount() const
{
    return impl_->liveEdges;
}
std::size_t srm::planners::SRM::getChangeCount() const
{
    return impl_->changeCount();
}

void srm::planners::SRM::setup()
{
    Planner::setup();
    Impl &m = *impl_;
    const auto &space = si_->getStateSpace();
    m.se2 = space->getType() == ob::STATE_SPACE_SE2;
    m.supported = m.se2 || (space->getType() == ob::STATE_SPACE_REAL_VECTOR && space->getDimension() >= 2);
    if (!m.supported)
    {
        OMPL_ERROR("%s: needs a RealVectorStateSpace of dimension >= 2 or an SE2StateSpace, not '%s'",
                   getName().c_str(), space->getName().c_str());
        setup_ = false;
        return;
    }
    m.effectiveRange = m.range > 0.0 ? m.range : magic::RANGE_FRACTION * space->getMaximumExtent();
    m.effectiveMinDistance =
        m.minVertexDistance > 0.0 ? m.minVertexDistance : magic::MIN_DISTANCE_FRACTION * m.effectiveRange;
    m.effectiveBridge = m.bridgeRadius > 0.0 ? m.bridgeRadius : std::numeric_limits<double>::infinity();
    for (ob::State **st : {&m.scratchA, &m.scratchB})
        if (*st == nullptr)
            *st = si_->allocState();
    if (m.baseDirty)
        m.buildBase();
    else if (m.behindBorrowed() && !m.committed && m.changeCount() == 0 && m.starts.empty())
        m.synchronise();
}

void srm::planners::SRM::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Planner::setProblemDefinition(pdef);
    clearQuery();
}

void srm::planners::SRM::clear()
{
    Planner::clear();  // pis_.clear(), setup_ stays
    Impl &m = *impl_;
    m.starts.clear();
    m.goals.clear();
    m.resetQueryRecord();
    if (m.baseDirty)
    {
        if (m.supported)
            m.buildBase();
        else
            m.releaseAll();
    }
    else
    {
        m.undo();
        if (m.borrowed != nullptr)
            m.synchronise();  // the changes of the borrowed road map since the last clear(), committed ones included
    }
    m.committed = false;
    m.resetGrowth();
    repairs_ = 0;
    virtualScans_ = 0;
    searches_ = 0;
    vertexCount_ = m.vertexCount();
    edgeCount_ = m.liveEdges;
}

void srm::planners::SRM::clearQuery()
{
    // Keep the road map, including the vertices the last query added (as PRM keeps its milestones), but forget which
    // of them were the start and the goal. (Planner::clearQuery() would call clear().)
    Impl &m = *impl_;
    for (const std::uint32_t t : m.goals)
        m.isGoal[t] = 0;
    m.invalidateHeuristic();
    m.starts.clear();
    m.goals.clear();
    m.resetQueryRecord();
    m.resetGrowth();
    pis_.restart();
}

ob::PlannerStatus srm::planners::SRM::solve(const ob::PlannerTerminationCondition &ptc)
{
    Impl &m = *impl_;
    if (!isSetup())
        setup();
    if (!isSetup())
    {
        OMPL_ERROR("%s: not set up (unsupported state space)", getName().c_str());
        return ob::PlannerStatus::ABORT;
    }
    checkValidity();
    if (m.baseDirty)
        m.buildBase();
    else if (m.behindBorrowed())
    {
        // The borrowed road map changed, or this planner's changes were committed to it: the query starts from it.
        if (m.committed || m.changeCount() > 0 || !m.starts.empty())
            clear();
        else
            m.synchronise();
    }
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
    {
        OMPL_ERROR("%s: Unknown type of goal", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }

    // The query must be the problem definition's current one: a goal or start states replaced in the same problem
    // definition (without setProblemDefinition() or clearQuery()) start a new query.
    bool stale = m.haveQueryGoal && (m.queryGoal.expired() || m.queryGoal.lock() != pdef_->getGoal());
    for (std::size_t i = 0; !stale && i < m.starts.size(); ++i)
        stale = i >= pdef_->getStartStateCount() ||
                !si_->equalStates(pdef_->getStartState(static_cast<unsigned int>(i)), m.vertices[m.starts[i]].state);
    if (stale)
        clearQuery();
    m.queryGoal = pdef_->getGoal();
    m.haveQueryGoal = true;

    m.useObjective(pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : m.defaultObjective);

    const bool mayGrow = !m.hasBase() || m.growGiven;
    // Start states become vertices, connected to their nearest vertices by checked motions (the roots of the start
    // tree when the road map grows).
    // First finish what an earlier, interrupted solve() left: connections of query vertices, goal states not joined.
    for (auto it = m.incomplete.begin(); it != m.incomplete.end();)
        it = m.connectQueryVertex(*it, ptc) ? m.incomplete.erase(it) : it + 1;
    while (const ob::State *st = pis_.nextStart())
    {
        bool complete = true;
        const std::uint32_t v = m.addQueryVertex(st, ptc, false, complete);
        m.starts.push_back(v);
        if (!complete)
            m.incomplete.push_back(v);
        if (mayGrow)
            m.addToSide(v, 0);
    }
    if (m.starts.empty())
    {
        OMPL_ERROR("%s: There are no valid initial states!", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }
    if (!goal->couldSample())
    {
        OMPL_ERROR("%s: Insufficient states in sampleable goal region", getName().c_str());
        return ob::PlannerStatus::INVALID_GOAL;
    }
    // A goal state that no motion joins to a road map that will not grow is not added (it could never be reached).
    auto addGoal = [&](const ob::State *st, bool taken)
    {
        if (taken)
            ++m.goalStatesTaken;
        bool complete = true;
        const std::uint32_t v = m.addQueryVertex(st, ptc, !mayGrow, complete);
        if (v == NONE)
        {
            if (!complete)
                m.pendingGoalStates.push_back(si_->cloneState(st));
            return;
        }
        if (!complete)
            m.incomplete.push_back(v);
        m.goals.push_back(v);
        m.invalidateHeuristic();
        m.isGoal[v] = 1;
        m.connectDirectly(v, ptc);
        if (mayGrow && m.side[v] == 2)
            m.addToSide(v, 1);
    };
    {
        std::vector<ob::State *> pending;
        pending.swap(m.pendingGoalStates);
        for (ob::State *st : pending)
        {
            addGoal(st, false);
            si_->freeState(st);
        }
    }
    if (m.goalStatesTaken == 0)
    {
        const ob::State *st = pis_.nextGoal(ptc);
        if (st == nullptr)
        {
            OMPL_ERROR("%s: Unable to find any valid goal states", getName().c_str());
            return ob::PlannerStatus::INVALID_GOAL;
        }
        addGoal(st, true);
    }
    while (pis_.haveMoreGoalStates() && m.goalStatesTaken < goal->maxSampleCount() && !ptc())
    {
        const ob::State *st = pis_.nextGoal();
        if (st == nullptr)
            break;
        addGoal(st, true);
    }
    OMPL_DEBUG("%s: Starting with %zu vertices", getName().c_str(), m.vertexCount());

    std::vector<std::uint32_t> path;
    ob::Cost cost;
    bool found = false;
    while (!ptc())
    {
        if (!mayGrow || m.queryConnected())
        {
            const auto r = m.search(ptc, path, cost);
            if (r == Impl::SearchResult::Found)
            {
                bool stopped = false;
                if (m.validatePath(path, ptc, stopped))
                {
                    found = true;
                    break;
                }
                if (stopped)
                    break;
                continue;  // repaired: search again
            }
            if (r == Impl::SearchResult::Stopped || !mayGrow)
                break;
        }
        // Grow the smaller tree by one virtual scan.
        const int s = m.sideVertices[0].size() <= m.sideVertices[1].size() ? 0 : 1;
        m.growOnce(s, ptc);
        vertexCount_ = m.vertexCount();
        edgeCount_ = m.liveEdges;
        // Sample more goal states while the goal region offers them.
        if (pis_.haveMoreGoalStates() && m.goalStatesTaken < goal->maxSampleCount())
            if (const ob::State *st = pis_.nextGoal())
                addGoal(st, true);
    }
    vertexCount_ = m.vertexCount();
    edgeCount_ = m.liveEdges;

    if (found)
    {
        auto pathOut = std::make_shared<og::PathGeometric>(si_);
        for (const std::uint32_t v : path)
            pathOut->append(m.vertices[v].state);
        // Exact only when it ends in the current goal (the goal vertices are its states).
        double d = 0.0;
        const bool exact = goal->isSatisfied(m.vertices[path.back()].state, &d);
        ob::PlannerSolution psol(pathOut);
        psol.setPlannerName(getName());
        if (!exact)
            psol.setApproximate(d);
        pdef_->addSolutionPath(psol);
        OMPL_DEBUG("%s: Solution with %zu states, cost %.3f; road map has %zu vertices", getName().c_str(), path.size(),
                   cost.value(), m.vertexCount());
        return exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }

    double distance = 0.0;
    if (m.approximate(path, distance))
    {
        auto pathOut = std::make_shared<og::PathGeometric>(si_);
        for (const std::uint32_t v : path)
            pathOut->append(m.vertices[v].state);
        pdef_->addSolutionPath(pathOut, true, distance, getName());
        vertexCount_ = m.vertexCount();
        edgeCount_ = m.liveEdges;
        OMPL_INFORM("%s: Approximate solution, %.3f from the goal", getName().c_str(), distance);
        return ob::PlannerStatus::APPROXIMATE_SOLUTION;
    }
    OMPL_INFORM("%s: No solution; road map has %zu vertices", getName().c_str(), m.vertexCount());
    return ob::PlannerStatus::TIMEOUT;
}

void srm::planners::SRM::getPlannerData(ob::PlannerData &data) const
{
    Planner::getPlannerData(data);
    Impl &m = *impl_;
    // The vertices' states are the planner's own: they stay valid until clear(). Edges by index (no look-up of the
    // states), both directions of every undirected edge with its cost.
    std::vector<unsigned int> index(m.vertexCount());
    std::vector<std::uint8_t> tagged(m.vertexCount(), 0);
    for (const std::uint32_t v : m.starts)
        if (tagged[v] == 0)
        {
            index[v] = data.addStartVertex(ob::PlannerDataVertex(m.vertices[v].state));
            tagged[v] = 1;
        }
    for (const std::uint32_t v : m.goals)
        if (tagged[v] == 0)
        {
            index[v] = data.addGoalVertex(ob::PlannerDataVertex(m.vertices[v].state));
            tagged[v] = 1;
        }
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        if (tagged[v] == 0)
            index[v] = data.addVertex(ob::PlannerDataVertex(m.vertices[v].state));
    if (m.objective == nullptr)
        m.useObjective(pdef_ && pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective()
                                                                  : m.defaultObjective);
    for (std::uint32_t id = 0; id < m.edges.size(); ++id)
    {
        const Impl::Edge &e = m.edges[id];
        if (e.validity == EdgeValidity::Invalid)
            continue;
        const ob::Cost w = m.edgeCost(id);
        data.addEdge(index[e.u], index[e.v], ob::PlannerDataEdge(), w);
        data.addEdge(index[e.v], index[e.u], ob::PlannerDataEdge(), w);
    }
    data.properties["lazy repairs INTEGER"] = std::to_string(repairs_.load());
    data.properties["virtual scans INTEGER"] = std::to_string(virtualScans_.load());
}

