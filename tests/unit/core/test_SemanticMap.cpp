// Unit tests of the semantic map M_s: GroundTruthLabeller, GeometricLabeller (crafted grids with known answers) and
// SemanticMap (road-map vertex labels, frontier cluster labels).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <string>

#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/SemanticMap.h"

using srm::CellState;
using srm::GeometricLabeller;
using srm::GeometricLabellerOptions;
using srm::GroundTruthLabeller;
using srm::Index;
using srm::LabelMap;
using srm::OccupancyGrid;
using srm::PlaceType;
using srm::Position;

namespace
{
    constexpr double res = 0.05;

    /// A grid of width x height metres, all Unknown.
    OccupancyGrid makeGrid(double width, double height)
    {
        srm::GridGeometry g;
        g.resolution = res;
        g.width = static_cast<int>(std::lround(width / res));
        g.height = static_cast<int>(std::lround(height / res));
        return OccupancyGrid(g);
    }

    /// Set the cells whose centres lie in [x0, x1] x [y0, y1] [m] to \a state (Free or Occupied).
    void fill(OccupancyGrid &grid, double x0, double y0, double x1, double y1, CellState state)
    {
        const srm::GridGeometry &g = grid.geometry();
        const double value = state == CellState::Free ? srm::logOdds(0.1) : srm::logOdds(0.98);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const Position c = g.cellCenter(Index(x, y));
                if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1)
                    grid.setLogOdds(Index(x, y), value);
            }
    }

    /// Two 4.8 m x 4.8 m rooms side by side (x in [0.1, 4.9] and [5.1, 9.9]), joined by a 0.9 m door in the
    /// 0.2 m wall at x = 5. \a rightKnown false: the right room is still Unknown (only the door is seen).
    OccupancyGrid twoRooms(bool rightKnown = true)
    {
        OccupancyGrid grid = makeGrid(10.0, 5.0);
        fill(grid, 0.0, 0.0, 10.0, 5.0, CellState::Occupied);
        fill(grid, 0.1, 0.1, 4.9, 4.9, CellState::Free);
        if (rightKnown)
            fill(grid, 5.1, 0.1, 9.9, 4.9, CellState::Free);
        else
            fill(grid, 5.1, 0.1, 9.9, 4.9, CellState::Unknown);
        fill(grid, 4.9, 2.05, 5.1, 2.95, CellState::Free);  // the door
        return grid;
    }

    void expectMessageNames(const std::function<void()> &f, const std::string &field)
    {
        try
        {
            f();
            ADD_FAILURE() << "no exception for " << field;
        }
        catch (const srm::InvalidArgument &e)
        {
            EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        }
    }

    /// A label layer over a 10 m x 1 m strip: 10 regions of 1 m each, ids 1..10, even ids connections.
    LabelMap stripLabels()
    {
        LabelMap l;
        l.geometry.resolution = res;
        l.geometry.width = 200;
        l.geometry.height = 20;
        l.cells.resize(l.geometry.cellCount());
        for (int y = 0; y < l.geometry.height; ++y)
            for (int x = 0; x < l.geometry.width; ++x)
                l.cells[l.geometry.linear(Index(x, y))] = static_cast<std::uint16_t>(x / 20 + 1);
        for (int id = 1; id <= 10; ++id)
            l.regions.push_back({id, "r" + std::to_string(id), id % 2 == 0 ? PlaceType::Connection : PlaceType::Room});
        return l;
    }

    OccupancyGrid stripGrid()
    {
        OccupancyGrid grid = makeGrid(10.0, 1.0);
        fill(grid, 0.0, 0.0, 10.0, 1.0, CellState::Free);
        return grid;
    }
}  // namespace

// ------------------------------------------------------------------------------------------------------------------
// GeometricLabeller

TEST(GeometricLabeller, TwoRoomsJoinedByADoorAreTwoRooms)
{
    GeometricLabeller labeller;
    labeller.segment(twoRooms());
    EXPECT_EQ(labeller.labels().regions.size(), 2u);
    const auto left = labeller.labelAt(Position(2.5, 2.5));
    const auto right = labeller.labelAt(Position(7.5, 2.5));
    ASSERT_TRUE(left && right);
    EXPECT_NE(left->regionId, right->regionId);
    EXPECT_EQ(left->type, PlaceType::Room);
    EXPECT_EQ(right->type, PlaceType::Room);
    EXPECT_GE(left->regionId, 1);
    // Walls, positions outside the grid and unknown cells have no label.
    EXPECT_FALSE(labeller.labelAt(Position(5.0, 1.0)));
    EXPECT_FALSE(labeller.labelAt(Position(-1.0, 1.0)));
    EXPECT_EQ(labeller.name(), "geometric");
}

TEST(GeometricLabeller, LongCorridorIsAConnectionAndItsRoomsAreRooms)
{
    // A 1.6 m x 16 m corridor (y in [4.1, 5.7]) with three 4 m x 4 m rooms south of it, each behind a 0.9 m door.
    OccupancyGrid grid = makeGrid(16.4, 6.0);
    fill(grid, 0.0, 0.0, 16.4, 6.0, CellState::Occupied);
    fill(grid, 0.2, 4.1, 16.2, 5.7, CellState::Free);
    const double roomX[3] = {0.2, 5.0, 10.0};
    for (const double x : roomX)
    {
        fill(grid, x, 0.0, x + 4.0, 3.9, CellState::Free);
        fill(grid, x + 1.5, 3.9, x + 2.4, 4.1, CellState::Free);
    }
    GeometricLabeller labeller;
    labeller.segment(grid);
    EXPECT_EQ(labeller.labels().regions.size(), 4u);
    const auto corridor = labeller.labelAt(Position(8.0, 4.9));
    ASSERT_TRUE(corridor);
    EXPECT_EQ(corridor->type, PlaceType::Connection);
    std::set<int> ids{corridor->regionId};
    for (const double x : roomX)
    {
        const auto room = labeller.labelAt(Position(x + 2.0, 2.0));
        ASSERT_TRUE(room);
        EXPECT_EQ(room->type, PlaceType::Room);
        ids.insert(room->regionId);
    }
    EXPECT_EQ(ids.size(), 4u);
}

TEST(GeometricLabeller, IdsStayStableWhenTheMapGrows)
{
    GeometricLabeller labeller;
    labeller.segment(twoRooms(false));
    const auto before = labeller.labelAt(Position(2.5, 2.5));
    ASSERT_TRUE(before);
    EXPECT_FALSE(labeller.labelAt(Position(7.5, 2.5)));

    labeller.segment(twoRooms(true));
    const auto after = labeller.labelAt(Position(2.5, 2.5));
    const auto right = labeller.labelAt(Position(7.5, 2.5));
    ASSERT_TRUE(after && right);
    EXPECT_EQ(after->regionId, before->regionId);
    EXPECT_NE(right->regionId, before->regionId);

    // Re-segmenting the same map changes nothing.
    labeller.segment(twoRooms(true));
    EXPECT_EQ(labeller.labelAt(Position(2.5, 2.5))->regionId, before->regionId);
    EXPECT_EQ(labeller.labelAt(Position(7.5, 2.5))->regionId, right->regionId);
}

TEST(GeometricLabeller, UpdateSegmentsOnTheFirstCallThenEveryFewCalls)
{
    GeometricLabellerOptions options;
    options.updateEvery = 3;
    GeometricLabeller labeller(options);
    const OccupancyGrid unknown = makeGrid(10.0, 5.0);
    const OccupancyGrid known = twoRooms();
    labeller.update(unknown);  // call 1: segments (nothing is free)
    EXPECT_TRUE(labeller.labels().regions.empty());
    labeller.update(known);  // calls 2, 3: skipped
    labeller.update(known);
    EXPECT_FALSE(labeller.labelAt(Position(2.5, 2.5)));
    labeller.update(known);  // call 4: segments
    EXPECT_TRUE(labeller.labelAt(Position(2.5, 2.5)));
}

TEST(GeometricLabeller, SmallPocketsMergeIntoTheirNeighbour)
{
    // A 1.3 m x 1.3 m alcove behind a 0.6 m opening: its own seed (clearance 0.65 m), but smaller than
    // minRegionArea (2 m^2).
    OccupancyGrid g2 = makeGrid(7.0, 5.0);
    fill(g2, 0.0, 0.0, 7.0, 5.0, CellState::Occupied);
    fill(g2, 0.1, 0.1, 4.9, 4.9, CellState::Free);
    fill(g2, 4.9, 2.2, 5.1, 2.8, CellState::Free);
    fill(g2, 5.1, 1.85, 6.4, 3.15, CellState::Free);  // the alcove
    GeometricLabeller labeller;
    labeller.segment(g2);
    EXPECT_EQ(labeller.labels().regions.size(), 1u);
    const auto room = labeller.labelAt(Position(2.5, 2.5));
    const auto alcove = labeller.labelAt(Position(5.7, 2.5));
    ASSERT_TRUE(room && alcove);
    EXPECT_EQ(room->regionId, alcove->regionId);

    // Without merging the alcove is a region of its own.
    GeometricLabellerOptions keep;
    keep.minRegionArea = 0.0;
    GeometricLabeller unmerged(keep);
    unmerged.segment(g2);
    EXPECT_EQ(unmerged.labels().regions.size(), 2u);
    EXPECT_NE(unmerged.labelAt(Position(2.5, 2.5))->regionId, unmerged.labelAt(Position(5.7, 2.5))->regionId);
}

TEST(GeometricLabeller, BadOptionsThrowNamingTheField)
{
    const auto check = [](auto set, const std::string &field) {
        GeometricLabellerOptions o;
        set(o);
        expectMessageNames([&] { o.validate(); }, field);
        expectMessageNames([&] { GeometricLabeller labeller(o); }, field);
    };
    check([](GeometricLabellerOptions &o) { o.updateEvery = 0; }, "updateEvery");
    check([](GeometricLabellerOptions &o) { o.doorWidth = 0.0; }, "doorWidth");
    check([](GeometricLabellerOptions &o) { o.doorWidth = std::nan(""); }, "doorWidth");
    check([](GeometricLabellerOptions &o) { o.minRegionArea = -1.0; }, "minRegionArea");
    check([](GeometricLabellerOptions &o) { o.corridorWidth = -0.5; }, "corridorWidth");
    check([](GeometricLabellerOptions &o) { o.corridorElongation = 1.0; }, "corridorElongation");
    check([](GeometricLabellerOptions &o) { o.connectionDegree = 1; }, "connectionDegree");
    EXPECT_NO_THROW(GeometricLabellerOptions().validate());
}

TEST(ClassifyRegions, GivesTypesByShape)
{
    // The two-rooms grid with a ground truth that splits it at the wall: two rooms.
    const OccupancyGrid grid = twoRooms();
    LabelMap l;
    l.geometry = grid.geometry();
    l.cells.assign(l.geometry.cellCount(), 0);
    for (std::size_t i = 0; i < l.cells.size(); ++i)
        l.cells[i] = static_cast<std::uint16_t>(l.geometry.cellCenter(l.geometry.fromLinear(i)).x() < 5.0 ? 3 : 7);
    const auto regions = srm::classifyRegions(grid, l);
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_EQ(regions[0].id, 3);
    EXPECT_EQ(regions[1].id, 7);
    EXPECT_EQ(regions[0].type, PlaceType::Room);
    EXPECT_EQ(regions[1].type, PlaceType::Room);
    LabelMap wrong = l;
    wrong.geometry.width -= 1;
    EXPECT_THROW(srm::classifyRegions(grid, wrong), srm::InvalidArgument);
}

// ------------------------------------------------------------------------------------------------------------------
// GroundTruthLabeller

TEST(GroundTruthLabeller, RateZeroGivesTheGroundTruth)
{
    GroundTruthLabeller labeller(stripLabels(), 0.0, 7);
    EXPECT_EQ(labeller.name(), "ground-truth");
    EXPECT_FALSE(labeller.labelAt(Position(0.5, 0.5)));  // nothing observed yet
    labeller.update(stripGrid());
    for (int id = 1; id <= 10; ++id)
    {
        const auto label = labeller.labelAt(Position(id - 0.5, 0.5));
        ASSERT_TRUE(label);
        EXPECT_EQ(label->regionId, id);
        EXPECT_EQ(label->type, id % 2 == 0 ? PlaceType::Connection : PlaceType::Room);
    }
    EXPECT_FALSE(labeller.labelAt(Position(10.5, 0.5)));
}

TEST(GroundTruthLabeller, RateOneFlipsEveryRegion)
{
    GroundTruthLabeller labeller(stripLabels(), 1.0, 7);
    labeller.update(stripGrid());
    for (int id = 1; id <= 10; ++id)
    {
        const auto label = labeller.labelAt(Position(id - 0.5, 0.5));
        ASSERT_TRUE(label);
        EXPECT_EQ(label->type, id % 2 == 0 ? PlaceType::Room : PlaceType::Connection);
    }
}

TEST(GroundTruthLabeller, HalfRateFlipsWholeRegionsDeterministically)
{
    const auto flips = [](std::uint_fast32_t seed) {
        GroundTruthLabeller labeller(stripLabels(), 0.5, seed);
        labeller.update(stripGrid());
        std::string s;
        for (int id = 1; id <= 10; ++id)
        {
            const auto a = labeller.labelAt(Position(id - 0.9, 0.5));
            const auto b = labeller.labelAt(Position(id - 0.1, 0.5));
            EXPECT_EQ(a->type, b->type);  // a region flips as a whole
            s += (a->type == PlaceType::Connection) == (id % 2 == 0) ? '.' : 'x';
        }
        return s;
    };
    EXPECT_EQ(flips(3), flips(3));
    EXPECT_NE(flips(3).find('x'), std::string::npos);
    EXPECT_NE(flips(3).find('.'), std::string::npos);
}

TEST(GroundTruthLabeller, OnlyObservedFreeCellsAreLabelled)
{
    GroundTruthLabeller labeller(stripLabels());
    OccupancyGrid grid = makeGrid(10.0, 1.0);
    fill(grid, 0.0, 0.0, 5.0, 1.0, CellState::Free);
    fill(grid, 2.0, 0.0, 3.0, 1.0, CellState::Occupied);
    labeller.update(grid);
    EXPECT_TRUE(labeller.labelAt(Position(1.5, 0.5)));
    EXPECT_FALSE(labeller.labelAt(Position(2.5, 0.5)));  // occupied
    EXPECT_FALSE(labeller.labelAt(Position(7.5, 0.5)));  // unknown
}

TEST(GroundTruthLabeller, BadInputThrows)
{
    expectMessageNames([] { GroundTruthLabeller l(stripLabels(), -0.1); }, "misclassificationRate");
    expectMessageNames([] { GroundTruthLabeller l(stripLabels(), 1.5); }, "misclassificationRate");
    expectMessageNames([] { GroundTruthLabeller l(stripLabels(), std::nan("")); }, "misclassificationRate");
    LabelMap bad = stripLabels();
    bad.cells.pop_back();
    EXPECT_THROW(GroundTruthLabeller l(bad), srm::InvalidArgument);
}

// ------------------------------------------------------------------------------------------------------------------
// SemanticMap

TEST(SemanticMap, NullLabellerThrows)
{
    expectMessageNames([] { srm::SemanticMap m(nullptr); }, "labeller");
}

TEST(SemanticMap, UpdateLabelsTheRoadMapVertices)
{
    srm::SemanticMap map(std::make_unique<GeometricLabeller>());
    srm::RoadMap roadMap;
    const std::size_t left = roadMap.addVertex(Position(2.5, 2.5));
    const std::size_t right = roadMap.addVertex(Position(7.5, 2.5));
    const std::size_t wall = roadMap.addVertex(Position(5.0, 1.0));
    roadMap.vertex(wall).label = PlaceType::Connection;
    roadMap.vertex(wall).roomId = 42;
    map.update(twoRooms(), roadMap);
    EXPECT_EQ(map.labeller().name(), "geometric");
    EXPECT_EQ(roadMap.vertex(left).label, PlaceType::Room);
    EXPECT_GE(roadMap.vertex(left).roomId, 1);
    EXPECT_GE(roadMap.vertex(right).roomId, 1);
    EXPECT_NE(roadMap.vertex(left).roomId, roadMap.vertex(right).roomId);
    EXPECT_EQ(roadMap.vertex(left).roomId, map.labelAt(Position(2.5, 2.5))->regionId);
    // Without a label a vertex keeps its own.
    EXPECT_EQ(roadMap.vertex(wall).label, PlaceType::Connection);
    EXPECT_EQ(roadMap.vertex(wall).roomId, 42);
}

TEST(SemanticMap, LabelOfAClusterIsItsMostCommonLabel)
{
    srm::SemanticMap map(std::make_unique<GroundTruthLabeller>(stripLabels()));
    srm::RoadMap roadMap;
    map.update(stripGrid(), roadMap);
    const srm::GridGeometry g = stripLabels().geometry;
    srm::FrontierCluster cluster;
    // Two cells in region 1 (x 0..19), three in region 2 (x 20..39).
    cluster.cells = {Index(1, 0), Index(2, 0), Index(25, 0), Index(26, 0), Index(27, 0)};
    auto label = map.labelOf(cluster, g);
    ASSERT_TRUE(label);
    EXPECT_EQ(label->regionId, 2);
    EXPECT_EQ(label->type, PlaceType::Connection);
    // A tie goes to the smaller id.
    cluster.cells = {Index(45, 0), Index(46, 0), Index(25, 0), Index(26, 0)};
    label = map.labelOf(cluster, g);
    ASSERT_TRUE(label);
    EXPECT_EQ(label->regionId, 2);
    // No labelled cell: nothing.
    cluster.cells = {Index(500, 0), Index(-3, 2)};
    EXPECT_FALSE(map.labelOf(cluster, g));
    cluster.cells.clear();
    EXPECT_FALSE(map.labelOf(cluster, g));
}

TEST(SemanticMap, MovesKeepTheLabeller)
{
    srm::SemanticMap a(std::make_unique<GroundTruthLabeller>(stripLabels()));
    srm::SemanticMap b(std::move(a));
    EXPECT_EQ(b.labeller().name(), "ground-truth");
}
