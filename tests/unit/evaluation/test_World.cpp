/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/evaluation/World.h"

using srm::CellState;
using srm::evaluation::isMapArgument;
using srm::evaluation::loadMapArgument;
using srm::GridGeometry;
using srm::Index;
using srm::LabelMap;
using srm::MapFile;
using srm::PlaceType;
using srm::Pose2D;
using srm::Position;
using srm::evaluation::World;

namespace
{
    constexpr std::int8_t kFree = 0, kOccupied = 100, kUnknown = -1;

    MapFile makeMap(int w, int h, double res, Position origin, std::int8_t fill = kFree)
    {
        MapFile m;
        m.geometry.resolution = res;
        m.geometry.origin = origin;
        m.geometry.width = w;
        m.geometry.height = h;
        m.data.assign(m.geometry.cellCount(), fill);
        return m;
    }

    void set(MapFile &m, int x, int y, std::int8_t v)
    {
        m.data[m.geometry.linear(Index(x, y))] = v;
    }

    /** 10 x 8 cells at 0.1 m from (-0.5, 0.2): unknown left column, occupied top row, one occupied cell. */
    MapFile smallMap()
    {
        MapFile m = makeMap(10, 8, 0.1, Position(-0.5, 0.2));
        for (int y = 0; y < 8; ++y)
            set(m, 0, y, kUnknown);
        for (int x = 1; x < 10; ++x)
            set(m, x, 7, kOccupied);
        set(m, 5, 3, kOccupied);
        return m;
    }

    LabelMap labelsFor(const MapFile &m)
    {
        LabelMap l;
        l.geometry = m.geometry;
        l.cells.assign(m.geometry.cellCount(), 0);
        for (int y = 0; y < m.geometry.height; ++y)
            for (int x = 1; x < m.geometry.width; ++x)
                l.cells[m.geometry.linear(Index(x, y))] = x < 5 ? 1 : (x < 8 ? 2 : 3);  // id 3 has no entry
        l.regions = {{1, "kitchen", PlaceType::Room}, {2, "corridor", PlaceType::Connection}};
        return l;
    }

    template <class F>
    void expectInvalidArgument(F &&f, const std::vector<std::string> &fragments)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception thrown";
        }
        catch (const srm::InvalidArgument &e)
        {
            for (const auto &s : fragments)
                EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << "'" << s << "' not in: " << e.what();
        }
    }

    /** Exact reference for discFits: distance from the centre to every obstacle square. */
    bool discFitsBruteForce(const World &w, const Position &c, double r)
    {
        const GridGeometry &g = w.geometry();
        if (w.isObstacle(c))
            return false;
        const Position hi = g.maxCorner();
        if (c.x() - r < g.origin.x() || c.y() - r < g.origin.y() || c.x() + r > hi.x() || c.y() + r > hi.y())
            return false;
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                if (!w.isObstacle(Index(x, y)))
                    continue;
                const Position lo = g.cellCenter(Index(x, y)) - Position(0.5, 0.5) * g.resolution;
                const double dx = std::max({lo.x() - c.x(), 0.0, c.x() - lo.x() - g.resolution});
                const double dy = std::max({lo.y() - c.y(), 0.0, c.y() - lo.y() - g.resolution});
                if (dx * dx + dy * dy < r * r)
                    return false;
            }
        return true;
    }
}  // namespace

TEST(World, ObstaclesAreOccupiedUnknownAndOutside)
{
    const World w(smallMap(), {}, "small", Pose2D{0.1, 0.5, 0.3});
    EXPECT_EQ(w.name(), "small");
    ASSERT_TRUE(w.start().has_value());
    EXPECT_EQ(w.start()->yaw, 0.3);
    EXPECT_EQ(w.geometry().width, 10);

    EXPECT_TRUE(w.isObstacle(Index(0, 3)));  // unknown
    EXPECT_EQ(w.state(Index(0, 3)), CellState::Unknown);
    EXPECT_TRUE(w.isObstacle(Index(4, 7)));  // occupied
    EXPECT_EQ(w.state(Index(4, 7)), CellState::Occupied);
    EXPECT_TRUE(w.isObstacle(Index(5, 3)));
    EXPECT_FALSE(w.isObstacle(Index(4, 3)));
    EXPECT_TRUE(w.isFree(Index(4, 3)));
    EXPECT_EQ(w.state(Index(4, 3)), CellState::Free);
    // Outside the grid: obstacle, state unknown.
    EXPECT_TRUE(w.isObstacle(Index(-1, 3)));
    EXPECT_TRUE(w.isObstacle(Index(10, 3)));
    EXPECT_TRUE(w.isObstacle(Index(3, 8)));
    EXPECT_EQ(w.state(Index(3, -1)), CellState::Unknown);

    // Positions: cell (4, 3) spans x [-0.1, 0.0), y [0.5, 0.6).
    EXPECT_TRUE(w.isFree(Position(-0.05, 0.55)));
    EXPECT_TRUE(w.isObstacle(Position(0.05, 0.55)));   // cell (5, 3)
    EXPECT_TRUE(w.isObstacle(Position(-0.45, 0.55)));  // unknown column
    EXPECT_TRUE(w.isObstacle(Position(-0.51, 0.55)));  // outside
    EXPECT_TRUE(w.isObstacle(Position(0.2, 1.0)));     // outside (top edge is y = 1.0)
    EXPECT_FALSE(w.isFree(Position(std::nan(""), 0.5)));

    // Masks and areas: 80 cells, 8 unknown, 9 + 1 occupied, 62 free.
    ASSERT_EQ(w.obstacleMask().size(), 80u);
    EXPECT_EQ(std::count(w.obstacleMask().begin(), w.obstacleMask().end(), 1), 18);
    EXPECT_EQ(w.freeCellCount(), 62u);
    EXPECT_NEAR(w.freeArea(), 0.62, 1e-12);
    EXPECT_NEAR(w.knownArea(), 0.72, 1e-12);
}

TEST(World, IntermediateOccupancyFollowsTheMapThresholds)
{
    MapFile m = makeMap(3, 1, 0.5, Position(0.0, 0.0));
    set(m, 0, 0, 10);  // <= free_thresh 0.196 -> free
    set(m, 1, 0, 50);  // in between -> unknown -> obstacle
    set(m, 2, 0, 70);  // >= occupied_thresh 0.65 -> occupied
    const World w(m);
    EXPECT_TRUE(w.isFree(Index(0, 0)));
    EXPECT_EQ(w.state(Index(1, 0)), CellState::Unknown);
    EXPECT_TRUE(w.isObstacle(Index(1, 0)));
    EXPECT_EQ(w.state(Index(2, 0)), CellState::Occupied);
    EXPECT_NEAR(w.freeArea(), 0.25, 1e-12);
    EXPECT_NEAR(w.knownArea(), 0.5, 1e-12);
}

TEST(World, Labels)
{
    const MapFile m = smallMap();
    const World w(m, labelsFor(m));
    ASSERT_TRUE(w.labels().has_value());
    EXPECT_EQ(w.regionAt(Position(-0.35, 0.45)), 1);  // cell (1, 2)
    EXPECT_EQ(w.placeTypeAt(Position(-0.35, 0.45)), PlaceType::Room);
    EXPECT_EQ(w.regionAt(Position(0.15, 0.45)), 2);  // cell (6, 2)
    EXPECT_EQ(w.placeTypeAt(Position(0.15, 0.45)), PlaceType::Connection);
    EXPECT_EQ(w.regionAt(Position(0.35, 0.45)), 3);  // cell (8, 2): id without an entry
    EXPECT_FALSE(w.placeTypeAt(Position(0.35, 0.45)).has_value());
    EXPECT_EQ(w.regionAt(Position(-0.45, 0.45)), 0);  // no region
    EXPECT_FALSE(w.placeTypeAt(Position(-0.45, 0.45)).has_value());
    EXPECT_EQ(w.regionAt(Position(-0.6, 0.45)), 0);  // outside
    EXPECT_FALSE(w.placeTypeAt(Position(5.0, 5.0)).has_value());

    const World unlabelled(m);
    EXPECT_FALSE(unlabelled.labels().has_value());
    EXPECT_EQ(unlabelled.regionAt(Position(-0.35, 0.45)), 0);
    EXPECT_FALSE(unlabelled.placeTypeAt(Position(-0.35, 0.45)).has_value());
}

TEST(World, InvalidInputsThrowWithTheValues)
{
    const MapFile m = smallMap();
    LabelMap shifted = labelsFor(m);
    shifted.geometry.origin.x() = -0.4;
    expectInvalidArgument([&] { World w(m, shifted); }, {"label", "-0.4", "-0.5"});
    LabelMap coarse = labelsFor(m);
    coarse.geometry.resolution = 0.2;
    expectInvalidArgument([&] { World w(m, coarse); }, {"label", "0.2"});
    LabelMap shortLabels = labelsFor(m);
    shortLabels.cells.pop_back();
    expectInvalidArgument([&] { World w(m, shortLabels); }, {"79", "80"});

    MapFile shortData = m;
    shortData.data.resize(5);
    expectInvalidArgument([&] { World w(shortData); }, {"5", "80"});
    MapFile badResolution = m;
    badResolution.geometry.resolution = 0.0;
    expectInvalidArgument([&] { World w(badResolution); }, {"resolution"});
    MapFile empty = makeMap(0, 4, 0.1, Position(0.0, 0.0));
    expectInvalidArgument([&] { World w(empty); }, {"0 x 4"});
    expectInvalidArgument([&] { World w(m, {}, "x", Pose2D{std::nan(""), 0.0, 0.0}); }, {"start", "nan"});
}

TEST(World, ClearanceIsTheDistanceToTheNearestObstacleCell)
{
    MapFile m = makeMap(100, 100, 0.05, Position(1.0, 1.0));
    set(m, 40, 50, kOccupied);
    const World w(m);
    const Position obstacleCentre = w.geometry().cellCenter(Index(40, 50));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(1.0, 6.0);
    for (int i = 0; i < 500; ++i)
    {
        const Position p(u(rng), u(rng));
        const Index c = *w.geometry().worldToCell(p);
        const double expected = std::min(3.0, (w.geometry().cellCenter(c) - obstacleCentre).norm());
        EXPECT_NEAR(w.clearance(p), expected, 1e-12);
    }
    EXPECT_EQ(w.clearance(obstacleCentre), 0.0);
    EXPECT_EQ(w.clearance(Position(0.99, 3.0)), 0.0);  // outside the grid
    EXPECT_EQ(w.distanceField().maxDistance(), 3.0);
    EXPECT_EQ(w.clearance(Position(5.9, 5.9)), 3.0);  // truncated
}

TEST(World, DiscFitsHandCases)
{
    // 20 x 20 cells of 0.1 m from the origin; an occupied cell (10, 10) spans [1.0, 1.1) x [1.0, 1.1).
    MapFile m = makeMap(20, 20, 0.1, Position(0.0, 0.0));
    set(m, 10, 10, kOccupied);
    const World w(m);
    EXPECT_TRUE(w.discFits(Position(0.5, 0.5), 0.0));
    EXPECT_TRUE(w.discFits(Position(0.5, 0.5), 0.5));     // touches the grid border
    EXPECT_FALSE(w.discFits(Position(0.5, 0.5), 0.501));  // crosses it
    EXPECT_FALSE(w.discFits(Position(1.95, 0.5), 0.1));
    EXPECT_TRUE(w.discFits(Position(0.75, 1.05), 0.25));  // touches the obstacle's left side
    EXPECT_FALSE(w.discFits(Position(0.75, 1.05), 0.2501));
    // Diagonal to the obstacle's lower-left corner (1.0, 1.0): distance sqrt(2) * 0.2.
    const double diagonal = std::sqrt(2.0) * 0.2;
    EXPECT_TRUE(w.discFits(Position(0.8, 0.8), diagonal - 1e-9));
    EXPECT_FALSE(w.discFits(Position(0.8, 0.8), diagonal + 1e-9));
    EXPECT_FALSE(w.discFits(Position(1.05, 1.05), 0.0));  // centre in the obstacle
    EXPECT_FALSE(w.discFits(Position(-0.1, 1.0), 0.0));   // centre outside
    EXPECT_TRUE(w.discFits(Position(1.5, 1.5), 0.4));
    expectInvalidArgument([&] { (void)w.discFits(Position(0.5, 0.5), -0.1); }, {"radius", "-0.1"});
    EXPECT_THROW((void)w.discFits(Position(0.5, 0.5), std::nan("")), srm::InvalidArgument);
}

TEST(World, DiscFitsMatchesBruteForceOnRandomMaps)
{
    std::mt19937 rng(99);
    for (int trial = 0; trial < 6; ++trial)
    {
        MapFile m = makeMap(40, 30, 0.05, Position(-1.0, 0.5));
        std::bernoulli_distribution occupied(0.03), unknown(0.01);
        for (auto &v : m.data)
            v = occupied(rng) ? kOccupied : (unknown(rng) ? kUnknown : kFree);
        const World w(m);
        std::uniform_real_distribution<double> ux(-1.05, 1.05), uy(0.45, 2.05), ur(0.0, 0.4);
        int fits = 0;
        for (int i = 0; i < 1500; ++i)
        {
            const Position c(ux(rng), uy(rng));
            const double r = i % 10 == 0 ? 3.5 * ur(rng) : ur(rng);  // some large radii
            const bool expected = discFitsBruteForce(w, c, r);
            fits += expected ? 1 : 0;
            ASSERT_EQ(w.discFits(c, r), expected) << "centre (" << c.x() << ", " << c.y() << "), radius " << r;
        }
        EXPECT_GT(fits, 50);  // both outcomes exercised
        EXPECT_LT(fits, 1450);
    }
}

TEST(World, LoadFromFiles)
{
    // Needs srm::saveMap / srm::loadMap (MapIO.cpp, written by another module).
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("srm_test_world_load_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir);
    const MapFile m = smallMap();
    const std::string yaml = (dir / "tiny_world.yaml").string();
    srm::saveMap(yaml, m);
    const std::string labelsYaml = (dir / "tiny_world_labels.yaml").string();
    LabelMap labels = labelsFor(m);
    labels.regions.push_back({3, "office", PlaceType::Room});  // saveLabelMap wants every id listed
    srm::saveLabelMap(labelsYaml, labels);

    const World w = World::load(yaml);
    EXPECT_EQ(w.name(), "tiny_world");
    EXPECT_FALSE(w.labels().has_value());
    EXPECT_EQ(w.geometry().width, 10);
    EXPECT_EQ(w.geometry().height, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 10; ++x)
            EXPECT_EQ(w.isObstacle(Index(x, y)), m.state(Index(x, y)) != CellState::Free) << x << ", " << y;

    const World labelled = World::load(yaml, labelsYaml);
    EXPECT_EQ(labelled.regionAt(Position(-0.35, 0.45)), 1);
    EXPECT_EQ(labelled.placeTypeAt(Position(0.15, 0.45)), PlaceType::Connection);
    EXPECT_EQ(labelled.placeTypeAt(Position(0.35, 0.45)), PlaceType::Room);

    EXPECT_THROW(World::load((dir / "missing.yaml").string()), srm::FileError);
    std::filesystem::remove_all(dir);
}

TEST(World, LoadMapArgumentTakesEmbeddedTiledAndYamlMaps)
{
    EXPECT_TRUE(isMapArgument("map1"));
    EXPECT_TRUE(isMapArgument("tiled:map3:2x1"));
    EXPECT_TRUE(isMapArgument("some/where.yaml"));
    EXPECT_TRUE(isMapArgument("w.yml"));
    EXPECT_FALSE(isMapArgument("map9"));
    EXPECT_FALSE(isMapArgument("map1.png"));
    EXPECT_FALSE(isMapArgument(".yaml"));

    const World embedded = loadMapArgument("map1", 0.1);
    EXPECT_EQ(embedded.name(), "map1");
    EXPECT_DOUBLE_EQ(embedded.geometry().resolution, 0.1);
    EXPECT_TRUE(embedded.labels().has_value());
    EXPECT_TRUE(embedded.start().has_value());
    const World tiled = loadMapArgument("tiled:map1:2x1", 0.1);
    EXPECT_EQ(tiled.name(), "tiled:map1:2x1");
    EXPECT_GT(tiled.geometry().width, embedded.geometry().width);

    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("srm_test_map_argument_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir);
    const std::string yaml = (dir / "tiny_world.yaml").string();
    srm::saveMap(yaml, smallMap());
    EXPECT_EQ(loadMapArgument(yaml).name(), "tiny_world");
    EXPECT_THROW(loadMapArgument((dir / "missing.yaml").string()), srm::FileError);
    std::filesystem::remove_all(dir);

    auto message = [](const std::string &map, const std::string &labels)
    {
        try
        {
            loadMapArgument(map, 0.05, labels);
        }
        catch (const srm::InvalidArgument &e)
        {
            return std::string(e.what());
        }
        return std::string("no exception");
    };
    EXPECT_NE(message("map9", "").find("'map9'"), std::string::npos);
    EXPECT_NE(message("map1", "l.yaml").find("own label layer"), std::string::npos);
    EXPECT_NE(message("tiled:map1:2x1", "l.yaml").find("own label layer"), std::string::npos);
}
