/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/World.h"

using srm::GridGeometry;
using srm::Index;
using srm::LabelMap;
using srm::MapFile;
using srm::PlaceType;
using srm::Pose2D;
using srm::Position;
using srm::evaluation::ScriptedTour;
using srm::evaluation::ScriptedTourOptions;
using srm::evaluation::World;

namespace
{
    constexpr std::int8_t kFree = 0, kOccupied = 100;

    template <typename E, typename F>
    void expectThrowContaining(F &&f, const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception thrown";
        }
        catch (const E &e)
        {
            const std::string message = e.what();
            for (const auto &p : parts)
                EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
        }
    }

    /** Embedded map at 0.1 m (fast) as a world. */
    World embeddedWorld(const std::string &name, double resolution = 0.1)
    {
        const auto r = srm::evaluation::renderEmbeddedMap(name, resolution);
        return World(r.map, r.labels, r.name, r.start);
    }

    /** A w x h map of free cells at \a res with a one-cell wall border. */
    MapFile boxMap(int w, int h, double res)
    {
        MapFile m;
        m.geometry.resolution = res;
        m.geometry.width = w;
        m.geometry.height = h;
        m.data.assign(m.geometry.cellCount(), kFree);
        for (int x = 0; x < w; ++x)
        {
            m.data[m.geometry.linear(Index(x, 0))] = kOccupied;
            m.data[m.geometry.linear(Index(x, h - 1))] = kOccupied;
        }
        for (int y = 0; y < h; ++y)
        {
            m.data[m.geometry.linear(Index(0, y))] = kOccupied;
            m.data[m.geometry.linear(Index(w - 1, y))] = kOccupied;
        }
        return m;
    }

    void wallColumn(MapFile &m, int x, int y0, int y1)
    {
        for (int y = y0; y <= y1; ++y)
            m.data[m.geometry.linear(Index(x, y))] = kOccupied;
    }

    void wallRow(MapFile &m, int y, int x0, int x1)
    {
        for (int x = x0; x <= x1; ++x)
            m.data[m.geometry.linear(Index(x, y))] = kOccupied;
    }

    /** Samples of the segment a-b every \a step metres, both ends included, that lie in an obstacle cell. */
    int obstacleSamples(const World &world, const Position &a, const Position &b, double step = 0.005)
    {
        const double len = (b - a).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
        int bad = 0;
        for (int k = 0; k <= n; ++k)
            bad += world.isObstacle(Position(a + (b - a) * (static_cast<double>(k) / n))) ? 1 : 0;
        return bad;
    }

    /** The properties every tour must have. */
    void expectWellFormed(const World &world, const ScriptedTour &tour)
    {
        const ScriptedTourOptions &o = tour.options();
        const auto &poses = tour.poses();
        ASSERT_FALSE(poses.empty());
        ASSERT_FALSE(tour.waypoints().empty());
        EXPECT_EQ(tour.waypoints().front().poseIndex, 0u);
        EXPECT_EQ(tour.waypoints().front().position, poses.front().position());

        double chords = 0.0;
        for (std::size_t i = 0; i < poses.size(); ++i)
        {
            EXPECT_TRUE(std::isfinite(poses[i].yaw));
            EXPECT_TRUE(world.discFits(poses[i].position(), o.robotRadius))
                << "pose " << i << " (" << poses[i].x << ", " << poses[i].y << ")";
            if (i == 0)
                continue;
            const double d = (poses[i].position() - poses[i - 1].position()).norm();
            chords += d;
            EXPECT_LE(d, o.scanSpacing + 1e-9) << "poses " << i - 1 << " and " << i;
            EXPECT_EQ(obstacleSamples(world, poses[i - 1].position(), poses[i].position()), 0)
                << "segment " << i - 1 << " - " << i << " crosses an obstacle";
        }
        // Poses lie on the path, so the chords are at most its length; they cut its corners only a little.
        EXPECT_LE(chords, tour.length() + 1e-9);
        if (tour.length() > 10.0)
        {
            EXPECT_GE(chords, 0.9 * tour.length());
        }

        double pathLength = 0.0;
        for (std::size_t i = 1; i < tour.path().size(); ++i)
        {
            pathLength += (tour.path()[i] - tour.path()[i - 1]).norm();
            EXPECT_EQ(obstacleSamples(world, tour.path()[i - 1], tour.path()[i]), 0);
        }
        EXPECT_NEAR(pathLength, tour.length(), 1e-6);

        std::size_t lastIndex = 0;
        double lastDistance = 0.0;
        for (const auto &w : tour.waypoints())
        {
            ASSERT_LT(w.poseIndex, poses.size());
            EXPECT_EQ(poses[w.poseIndex].position(), w.position) << "waypoint of region " << w.region << " not a pose";
            EXPECT_GE(w.poseIndex, lastIndex);
            EXPECT_GE(w.distance, lastDistance);
            EXPECT_TRUE(world.discFits(w.position, o.robotRadius));
            lastIndex = w.poseIndex;
            lastDistance = w.distance;
        }
        EXPECT_EQ(tour.waypoints().back().poseIndex, poses.size() - 1);
        EXPECT_NEAR(tour.waypoints().back().distance, tour.length(), 1e-9);
    }

    bool samePoses(const std::vector<Pose2D> &a, const std::vector<Pose2D> &b)
    {
        if (a.size() != b.size())
            return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].yaw != b[i].yaw)
                return false;
        return true;
    }
}  // namespace

TEST(ScriptedTour, EmbeddedMapsWellFormed)
{
    for (const std::string &name : srm::evaluation::embeddedMapNames())
    {
        SCOPED_TRACE(name);
        const World world = embeddedWorld(name);
        const ScriptedTour tour(world);
        EXPECT_EQ(tour.worldName(), name);
        EXPECT_FALSE(tour.usesLattice());
        expectWellFormed(world, tour);
        EXPECT_EQ(tour.poses().front().x, world.start()->x);
        EXPECT_EQ(tour.poses().front().yaw, world.start()->yaw);
    }
}

TEST(ScriptedTour, VisitsEveryRegionOnce)
{
    for (const std::string &name : srm::evaluation::embeddedMapNames())
    {
        SCOPED_TRACE(name);
        const World world = embeddedWorld(name);
        const ScriptedTour tour(world);
        std::set<int> visited;
        for (std::size_t k = 1; k < tour.waypoints().size(); ++k)
        {
            const auto &w = tour.waypoints()[k];
            EXPECT_TRUE(visited.insert(w.region).second) << "region " << w.region << " visited twice";
            // The viewpoint lies in its region.
            EXPECT_EQ(world.regionAt(w.position), w.region);
        }
        EXPECT_EQ(tour.waypoints().front().region, 0);
        std::set<int> all;
        for (const auto &r : world.labels()->regions)
            all.insert(r.id);
        EXPECT_EQ(visited, all);  // the test maps are connected: every region is reachable
    }
}

TEST(ScriptedTour, Deterministic)
{
    const World world = embeddedWorld("map2");
    const ScriptedTour a(world), b(world);
    EXPECT_TRUE(samePoses(a.poses(), b.poses()));
    ASSERT_EQ(a.waypoints().size(), b.waypoints().size());
    for (std::size_t i = 0; i < a.waypoints().size(); ++i)
    {
        EXPECT_EQ(a.waypoints()[i].region, b.waypoints()[i].region);
        EXPECT_EQ(a.waypoints()[i].poseIndex, b.waypoints()[i].poseIndex);
    }
    EXPECT_EQ(a.length(), b.length());

    // An identical world built a second time gives the same tour.
    const World again = embeddedWorld("map2");
    EXPECT_TRUE(samePoses(a.poses(), ScriptedTour(again).poses()));
}

TEST(ScriptedTour, FullResolutionMap)
{
    const World world = embeddedWorld("map3", 0.05);
    const ScriptedTour tour(world);
    expectWellFormed(world, tour);
    EXPECT_EQ(tour.waypoints().size(), world.labels()->regions.size() + 1);
}

TEST(ScriptedTour, ScanSpacingAndRadius)
{
    const World world = embeddedWorld("map1");
    ScriptedTourOptions o;
    o.scanSpacing = 0.6;
    o.robotRadius = 0.3;
    const ScriptedTour coarse(world, o);
    expectWellFormed(world, coarse);
    const ScriptedTour fine(world);
    EXPECT_LT(coarse.poses().size(), fine.poses().size());
    // At least one pose per spacing along the path, plus the start.
    EXPECT_GE(coarse.poses().size(), static_cast<std::size_t>(std::ceil(coarse.length() / o.scanSpacing)));
}

TEST(ScriptedTour, GreedyByPathDistanceNotEuclidean)
{
    // 10 m x 4 m at 0.1 m. A wall at y = 2.0 .. 2.1 m from the left, open only at x = 9.0 .. 9.9 m, splits the map:
    // region 1 top left (the start's), region 3 top right, region 2 the whole bottom half. Region 2's viewpoint is
    // nearer to region 1's in a straight line than region 3's, but by path it lies beyond region 3.
    MapFile m = boxMap(100, 40, 0.1);
    wallRow(m, 20, 0, 89);
    LabelMap labels;
    labels.geometry = m.geometry;
    labels.cells.assign(m.geometry.cellCount(), 0);
    labels.regions = {
        {1, "top_left", PlaceType::Room}, {2, "bottom", PlaceType::Room}, {3, "top_right", PlaceType::Room}};
    for (int y = 1; y < 39; ++y)
        for (int x = 1; x < 99; ++x)
        {
            const std::size_t i = m.geometry.linear(Index(x, y));
            if (m.data[i] == kFree)
                labels.cells[i] = y <= 20 ? 2 : (x < 50 ? 1 : 3);
        }
    const World world(m, labels, "split", Pose2D{1.0, 3.0, 0.0});
    const ScriptedTour tour(world);
    expectWellFormed(world, tour);
    ASSERT_EQ(tour.waypoints().size(), 4u);
    EXPECT_EQ(tour.waypoints()[1].region, 1);
    EXPECT_EQ(tour.waypoints()[2].region, 3);
    EXPECT_EQ(tour.waypoints()[3].region, 2);
    const Position a = tour.waypoints()[1].position;
    EXPECT_LT((tour.waypoints()[3].position - a).norm(), (tour.waypoints()[2].position - a).norm());
    // The leg to the bottom region goes through the opening.
    bool throughOpening = false;
    for (const auto &p : tour.poses())
        throughOpening = throughOpening || (p.y > 1.9 && p.y < 2.2 && p.x > 9.0);
    EXPECT_TRUE(throughOpening);
}

TEST(ScriptedTour, LatticeFallbackWithoutLabels)
{
    MapFile m = boxMap(80, 60, 0.1);  // 8 m x 6 m room
    wallColumn(m, 40, 0, 40);         // a wall from the bottom, open above y = 4.1 m
    const World world(m, std::nullopt, "box", Pose2D{1.0, 1.0, 0.0});
    ScriptedTourOptions o;
    o.latticeSpacing = 2.0;
    const ScriptedTour tour(world, o);
    EXPECT_TRUE(tour.usesLattice());
    expectWellFormed(world, tour);
    // Lattice nodes at 1, 3, 5, 7 m x 1, 3, 5 m: all fit except those on the wall (none: the wall is at 4 m).
    EXPECT_EQ(tour.waypoints().size(), 1u + 12u);
    for (std::size_t k = 1; k < tour.waypoints().size(); ++k)
        EXPECT_EQ(tour.waypoints()[k].region, 0);
    // Both sides of the wall are visited.
    bool left = false, right = false;
    for (const auto &w : tour.waypoints())
    {
        left = left || w.position.x() < 4.0;
        right = right || w.position.x() > 4.1;
    }
    EXPECT_TRUE(left && right);

    // useLabels = false forces the lattice on a labelled world.
    const World labelled = embeddedWorld("map4");
    ScriptedTourOptions noLabels;
    noLabels.useLabels = false;
    noLabels.latticeSpacing = 3.0;
    const ScriptedTour lattice(labelled, noLabels);
    EXPECT_TRUE(lattice.usesLattice());
    expectWellFormed(labelled, lattice);
}

TEST(ScriptedTour, UnreachableRegionSkipped)
{
    MapFile m = boxMap(60, 30, 0.1);
    wallColumn(m, 30, 0, 29);  // a closed wall: the right half cannot be reached
    LabelMap labels;
    labels.geometry = m.geometry;
    labels.cells.assign(m.geometry.cellCount(), 0);
    labels.regions = {{1, "left", PlaceType::Room}, {2, "right", PlaceType::Room}};
    for (int y = 1; y < 29; ++y)
        for (int x = 1; x < 59; ++x)
            if (x != 30)
                labels.cells[m.geometry.linear(Index(x, y))] = x < 30 ? 1 : 2;
    const World world(m, labels, "split", Pose2D{1.0, 1.5, 0.0});
    const ScriptedTour tour(world);
    expectWellFormed(world, tour);
    ASSERT_EQ(tour.waypoints().size(), 2u);
    EXPECT_EQ(tour.waypoints()[1].region, 1);
    // The viewpoint is the centre of the region's free space: cells x 1 .. 29, y 1 .. 28 -> (1.5, 1.5) m.
    EXPECT_NEAR(tour.waypoints()[1].position.x(), 1.5, 0.051);
    EXPECT_NEAR(tour.waypoints()[1].position.y(), 1.5, 0.051);
}

TEST(ScriptedTour, PoseCountAt)
{
    const World world = embeddedWorld("map1");
    const ScriptedTour tour(world);
    const std::size_t n = tour.poses().size();
    EXPECT_EQ(tour.poseCountAt(0.0), 0u);
    EXPECT_EQ(tour.poseCountAt(1.0), n);
    EXPECT_EQ(tour.poseCountAt(0.5), (n + 1) / 2);
    EXPECT_EQ(tour.poseCountAt(1e-9), 1u);
    expectThrowContaining<srm::InvalidArgument>([&] { tour.poseCountAt(1.5); }, {"fraction", "1.5"});
    expectThrowContaining<srm::InvalidArgument>([&] { tour.poseCountAt(-0.1); }, {"fraction"});
    expectThrowContaining<srm::InvalidArgument>([&] { tour.poseCountAt(std::nan("")); }, {"fraction"});
}

TEST(ScriptedTour, StartDoesNotFit)
{
    const World world = embeddedWorld("map1");
    // In a wall: the outer wall's lower-left corner region.
    const Position wall = world.geometry().origin + Position(0.55, 0.55);
    ASSERT_TRUE(world.isObstacle(wall));
    expectThrowContaining<srm::InvalidArgument>(
        [&] {
            (void)ScriptedTour(world, Pose2D{wall.x(), wall.y(), 0.0});
        },
        {"does not fit", "start"});
    // Free, but too close to a wall for the disc.
    const Pose2D s = *world.start();
    ScriptedTourOptions huge;
    huge.robotRadius = 5.0;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)ScriptedTour(world, s, huge); }, {"does not fit", "5"});
    expectThrowContaining<srm::InvalidArgument>(
        [&] {
            (void)ScriptedTour(world, Pose2D{std::nan(""), 1.0, 0.0});
        },
        {"finite"});
}

TEST(ScriptedTour, WorldWithoutStart)
{
    const MapFile m = boxMap(20, 20, 0.1);
    const World world(m);
    expectThrowContaining<srm::InvalidArgument>([&] { (void)ScriptedTour(world); }, {"no start"});
    const ScriptedTour tour(world, Pose2D{1.0, 1.0, 0.3});
    EXPECT_TRUE(tour.usesLattice());
    expectWellFormed(world, tour);
}

TEST(ScriptedTour, InvalidOptions)
{
    const World world = embeddedWorld("map1");
    ScriptedTourOptions o;
    o.robotRadius = -0.1;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)ScriptedTour(world, o); }, {"robotRadius", "-0.1"});
    o = ScriptedTourOptions();
    o.scanSpacing = 0.0;
    expectThrowContaining<srm::InvalidArgument>([&] { (void)ScriptedTour(world, o); }, {"scanSpacing", "0"});
    o = ScriptedTourOptions();
    o.latticeSpacing = std::numeric_limits<double>::infinity();
    expectThrowContaining<srm::InvalidArgument>([&] { (void)ScriptedTour(world, o); }, {"latticeSpacing", "inf"});
}

TEST(ScriptedTour, ZeroRadiusAndStartOnWaypoint)
{
    // Radius 0 (a point robot): a single room whose viewpoint is the start cell's centre.
    MapFile m = boxMap(21, 21, 0.1);
    LabelMap labels;
    labels.geometry = m.geometry;
    labels.cells.assign(m.geometry.cellCount(), 0);
    labels.regions = {{1, "room", PlaceType::Room}};
    for (int y = 1; y < 20; ++y)
        for (int x = 1; x < 20; ++x)
            labels.cells[m.geometry.linear(Index(x, y))] = 1;
    const Position c = m.geometry.cellCenter(Index(10, 10));
    const World world(m, labels, "one", Pose2D{c.x(), c.y(), 0.0});
    ScriptedTourOptions o;
    o.robotRadius = 0.0;
    const ScriptedTour tour(world, o);
    ASSERT_EQ(tour.waypoints().size(), 2u);
    // The room's centre cell (10, 10) is the start's cell: a leg of zero length, no extra pose.
    EXPECT_EQ(tour.poses().size(), 1u);
    EXPECT_EQ(tour.waypoints()[1].poseIndex, 0u);
    EXPECT_EQ(tour.length(), 0.0);
    expectWellFormed(world, tour);
}
