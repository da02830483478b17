/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// ExplorationMaps (sense -> update) and frontierCandidates() (frontier clusters -> goals) on a small known world.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include <ompl/util/RandomNumbers.h>

#include "ExplorationTestMaps.h"
#include "srm/evaluation/Candidates.h"
#include "srm/evaluation/ExplorationMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/ReferenceTour.h"

using namespace srm;
using namespace srm::evaluation;
using srm::test::KnownMap;

namespace
{
    const Position kStart(0.5, 0.8);

    struct Maps
    {
        World world{srm::test::roomWithDoor()};
        ompl::RNG rng{5};
        ExplorationMaps maps{OccupancyGrid(world.geometry()),
                             1.0,
                             0.25,
                             RoadMapParams(),
                             std::make_unique<GeometricLabeller>(),
                             reachableFreeCells(world, kStart, 0.2),
                             [this] { return rng.uniform01(); }};
    };
}  // namespace

TEST(ExplorationMaps, OneScanUpdatesEveryLayerAndTheCoverage)
{
    Maps m;
    EXPECT_EQ(m.maps.knownCells(), 0u);
    EXPECT_EQ(m.maps.coverage(), 0.0);
    ASSERT_GT(m.maps.reachableCount(), 0u);
    Laser laser(LaserConfig(), 3);
    m.maps.integrate(laser.scan(m.world, Pose2D{kStart.x(), kStart.y(), 0.0}));
    const OccupancyGrid &grid = m.maps.grid();
    EXPECT_EQ(m.maps.knownCells(), grid.geometry().cellCount() - grid.count(CellState::Unknown));
    EXPECT_GT(m.maps.roadMap().vertexCount(), 1u);  // Alg. 1 grew G from the scan
    // Independent: the known share of the reachable free cells.
    std::size_t seen = 0;
    for (std::size_t i = 0; i < grid.geometry().cellCount(); ++i)
        seen += m.maps.reachable()[i] != 0 && grid.state(i) != CellState::Unknown ? 1 : 0;
    EXPECT_DOUBLE_EQ(m.maps.coverage(), static_cast<double>(seen) / static_cast<double>(m.maps.reachableCount()));
    EXPECT_GT(m.maps.coverage(), 0.2);
    EXPECT_LT(m.maps.coverage(), 1.0);  // the room behind the wall is not seen through the door from here
    // The distance field follows the obstacles seen.
    const Index wall = *grid.geometry().worldToCell(Position(2.02, 0.8));
    EXPECT_EQ(grid.state(wall), CellState::Occupied);
    EXPECT_EQ(m.maps.field().distance(wall), 0.0);
}

TEST(Candidates, OneCandidatePerClusterThatIsNotGivenUp)
{
    KnownMap map;
    GridBackend backend(map.context);
    const GridGeometry &g = map.grid.geometry();
    FrontierResult frontiers;
    for (const int x : {30, 60})  // two columns of cells, in front of and behind the wall
    {
        FrontierCluster c;
        for (int y = 10; y < 50; ++y)
            c.cells.push_back(Index(x, y));
        c.centroid = g.cellCenter(Index(x, 30));
        frontiers.clusters.push_back(c);
    }
    GoalBook book(g, 0.5);
    GoalFilter filter;
    filter.blacklisted = [&book](const Position &p) { return book.isBlacklisted(p); };
    filter.information = [](const Position &) { return 100.0; };
    filter.minInformation = 10.0;
    SemanticMap semantic(std::make_unique<GeometricLabeller>());
    auto candidates = frontierCandidates(frontiers, backend, kStart, false, filter, book, semantic, g);
    ASSERT_EQ(candidates.size(), 2u);
    EXPECT_EQ(candidates[0].cluster, 0u);
    EXPECT_EQ(candidates[1].cluster, 1u);
    EXPECT_EQ(candidates[0].frontierCells, 40u);
    EXPECT_LT(candidates[0].distance, candidates[1].distance);  // the one behind the wall is reached by the door

    book.block(frontiers.clusters[1].cells);  // given up
    candidates = frontierCandidates(frontiers, backend, kStart, false, filter, book, semantic, g);
    ASSERT_EQ(candidates.size(), 1u);
    EXPECT_EQ(candidates[0].cluster, 0u);

    // A cluster at the robot's own cell is given up: the robot stands there and has scanned.
    FrontierResult here;
    FrontierCluster c;
    c.cells.push_back(*g.worldToCell(kStart));
    c.centroid = kStart;
    here.clusters.push_back(c);
    EXPECT_TRUE(frontierCandidates(here, backend, kStart, false, filter, book, semantic, g).empty());
    EXPECT_EQ(book.blockedClusters(), 2u);
}

namespace
{
    /** The room with a door, its right part (x >= 2.3 m) unknown, and one frontier cluster: the known free cells
        next to it, x = 2.25 m. */
    struct HalfKnown
    {
        explicit HalfKnown(bool door = true) : truth(srm::test::roomWithDoor(door))
        {
            for (int y = 1; y < 59; ++y)
                for (int x = 46; x < 79; ++x)
                    truth.data[truth.geometry.linear(Index(x, y))] = -1;
            grid = OccupancyGrid::fromMap(truth);
            field.compute([this](const Index &c) { return grid.state(c) == CellState::Occupied; });
            FrontierCluster c;
            for (int y = 5; y < 55; ++y)
                c.cells.push_back(Index(45, y));
            c.centroid = truth.geometry.cellCenter(Index(45, 30));
            frontiers.clusters.push_back(c);
        }

        std::map<std::string, std::size_t> reasons(const GoalBook &book, double minInformation = 10.0) const
        {
            GainRays rays;
            rays.beams = 90;
            rays.maxRange = 4.0;
            return clustersLeftByReason(frontiers, grid, field, kStart, 0.12, book, rays, minInformation);
        }

        MapFile truth;
        OccupancyGrid grid{truth.geometry};
        DistanceField field{truth.geometry, 1.0};
        FrontierResult frontiers;
    };

    using Reasons = std::map<std::string, std::size_t>;
}  // namespace

TEST(Candidates, ClustersLeftSayWhyAndABlacklistedOneIsNotExplored)
{
    HalfKnown m;
    GoalBook book(m.grid.geometry(), 0.5);
    // Reachable through the door, much unknown behind it, nothing given up: the run is not done.
    EXPECT_EQ(m.reasons(book), (Reasons{{"no_goal", 1}}));
    EXPECT_FALSE(nothingLeftToExplore(m.reasons(book)));

    // Its goal blacklisted (every planner failed): still not explored (bug C: a run whose candidates were all
    // blacklisted used to end "explored"; it ends "stuck").
    GoalBook blacklisted(m.grid.geometry(), 0.5);
    blacklisted.blacklist(blacklisted.entry(m.grid.geometry().cellCenter(Index(45, 30))));
    EXPECT_EQ(m.reasons(blacklisted), (Reasons{{"blacklisted", 1}}));
    EXPECT_FALSE(nothingLeftToExplore(m.reasons(blacklisted)));

    // Scanned from its goal in vain (given up), or too little to gain: explored.
    GoalBook blocked(m.grid.geometry(), 0.5);
    blocked.block(m.frontiers.clusters[0].cells);
    EXPECT_EQ(m.reasons(blocked), (Reasons{{"unobservable", 1}}));
    EXPECT_TRUE(nothingLeftToExplore(m.reasons(blocked)));
    EXPECT_EQ(m.reasons(book, 1e9), (Reasons{{"low_information", 1}}));
    EXPECT_TRUE(nothingLeftToExplore(m.reasons(book, 1e9)));

    // Behind a closed wall: unreachable, explored.
    HalfKnown closed(false);
    EXPECT_EQ(closed.reasons(book), (Reasons{{"unreachable", 1}}));
    EXPECT_TRUE(nothingLeftToExplore(closed.reasons(book)));
}

namespace
{
    /** A backend that has a goal (at the cluster's centroid, at a fixed distance) only for the clusters listed. */
    class ListedClusters final : public PlannerBackend
    {
    public:
        ListedClusters(std::string name, std::vector<std::size_t> clusters, double distance)
          : name_(std::move(name)), clusters_(std::move(clusters)), distance_(distance)
        {
        }
        std::string name() const override
        {
            return name_;
        }
        bool computeDistances(const Position &, bool) override
        {
            ++searches;
            return true;
        }
        GoalChoice goalFor(const FrontierCluster &cluster, const GoalFilter &) override
        {
            GoalChoice choice;
            for (const std::size_t i : clusters_)
                if (cluster.centroid.isApprox(centroids.at(i)))
                {
                    planners::TargetCandidate c;
                    c.position = cluster.centroid;
                    c.distance = distance_;
                    choice.goal = c;
                }
            return choice;
        }
        std::optional<std::vector<Position>> plan(const Position &, const planners::TargetCandidate &) override
        {
            return std::nullopt;
        }
        bool failureIsFinal() const override
        {
            return false;
        }

        std::vector<Position> centroids;
        int searches{0};

    private:
        std::string name_;
        std::vector<std::size_t> clusters_;
        double distance_;
    };
}  // namespace

TEST(Candidates, TheGridCompletesTheClustersTheRunsPlannerHasNoGoalFor)
{
    GridGeometry g;
    g.resolution = 0.1;
    g.width = 40;
    g.height = 40;
    FrontierResult frontiers;
    std::vector<Position> centroids;
    for (int k = 0; k < 3; ++k)
    {
        FrontierCluster c;
        c.cells = {Index(5 + 10 * k, 5), Index(5 + 10 * k, 6)};
        c.centroid = g.cellCenter(Index(5 + 10 * k, 5));
        centroids.push_back(c.centroid);
        frontiers.clusters.push_back(c);
    }
    GoalBook book(g, 0.3);
    SemanticMap semantic(std::make_unique<GeometricLabeller>());
    GoalFilter filter;
    ListedClusters primary("srm", {0, 2}, 1.0), grid("grid", {0, 1, 2}, 2.0);
    primary.centroids = grid.centroids = centroids;

    std::vector<planners::TargetCandidate> candidates =
        frontierCandidates(frontiers, primary, Position(0.1, 0.1), false, filter, book, semantic, g);
    ASSERT_EQ(candidates.size(), 2u);
    // Cluster 1 has no goal on the run's planner: the grid offers it; clusters 0 and 2 keep the planner's goals.
    EXPECT_EQ(completeCandidates(candidates, frontiers, grid, Position(0.1, 0.1), filter, book, semantic, g),
              (std::vector<std::size_t>{1}));
    ASSERT_EQ(candidates.size(), 3u);
    EXPECT_EQ(candidates[2].cluster, 1u);
    EXPECT_DOUBLE_EQ(candidates[2].distance, 2.0);
    EXPECT_DOUBLE_EQ(candidates[0].distance, 1.0);
    EXPECT_DOUBLE_EQ(candidates[1].distance, 1.0);
    EXPECT_EQ(grid.searches, 1);

    // Every cluster covered: nothing added, and no search.
    EXPECT_TRUE(completeCandidates(candidates, frontiers, grid, Position(0.1, 0.1), filter, book, semantic, g).empty());
    EXPECT_EQ(grid.searches, 1);
}
