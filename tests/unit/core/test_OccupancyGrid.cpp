#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <utility>
#include <set>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"

using srm::CellState;
using srm::GridGeometry;
using srm::Index;
using srm::LaserScan;
using srm::OccupancyGrid;
using srm::Position;

namespace
{
    GridGeometry geometry(int w = 100, int h = 80, double res = 0.05)
    {
        GridGeometry g;
        g.width = w;
        g.height = h;
        g.resolution = res;
        g.origin = Position(-1.0, -1.0);
        return g;
    }

    LaserScan singleBeam(double x, double y, double angle, double range, double maxRange = 4.0)
    {
        LaserScan s;
        s.pose = {x, y, 0.0};
        s.angleMin = angle;
        s.angleIncrement = 0.0;
        s.maxRange = maxRange;
        s.ranges = {range};
        return s;
    }

    LaserScan randomScan(std::mt19937 &gen, const GridGeometry &g)
    {
        std::uniform_real_distribution<double> ux(g.origin.x(), g.maxCorner().x());
        std::uniform_real_distribution<double> uy(g.origin.y(), g.maxCorner().y());
        std::uniform_real_distribution<double> ur(0.0, 5.0), ua(-M_PI, M_PI);
        LaserScan s;
        s.pose = {ux(gen), uy(gen), ua(gen)};
        s.angleMin = -M_PI;
        s.angleIncrement = 2.0 * M_PI / 90.0;
        s.maxRange = 4.0;
        for (int b = 0; b < 90; ++b)
            s.ranges.push_back(ur(gen));  // some beyond maxRange: no return
        return s;
    }
}  // namespace

TEST(OccupancyGrid, StartsUnknownWithOneBitPerCell)
{
    OccupancyGrid grid(geometry());
    EXPECT_EQ(grid.count(CellState::Unknown), 8000u);
    EXPECT_EQ(grid.count(CellState::Free), 0u);
    EXPECT_DOUBLE_EQ(grid.entropy(), 8000.0);
    EXPECT_DOUBLE_EQ(grid.recomputeEntropy(), 8000.0);
    EXPECT_DOUBLE_EQ(grid.probabilityAt(Index(3, 4)), 0.5);
}

TEST(OccupancyGrid, RejectsBadGeometryAndModel)
{
    auto g = geometry();
    g.resolution = 0.0;
    EXPECT_THROW(OccupancyGrid{g}, srm::InvalidArgument);
    g = geometry(0, 10);
    EXPECT_THROW(OccupancyGrid{g}, srm::InvalidArgument);
    srm::SensorModel m;
    m.probHit = 0.4;
    try
    {
        OccupancyGrid grid(geometry(), m);
        FAIL() << "expected InvalidArgument";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("probHit = 0.4"), std::string::npos) << e.what();
    }
}

TEST(OccupancyGrid, SingleObservationDecidesStateAndClampingHolds)
{
    OccupancyGrid grid(geometry());
    const Index c(10, 10);
    grid.updateCell(c, true);
    EXPECT_EQ(grid.state(c), CellState::Occupied);
    EXPECT_NEAR(grid.probabilityAt(c), 0.7, 1e-6);
    for (int k = 0; k < 50; ++k)
        grid.updateCell(c, true);
    EXPECT_NEAR(grid.probabilityAt(c), 0.971, 1e-6);
    const Index d(11, 10);
    grid.updateCell(d, false);
    EXPECT_EQ(grid.state(d), CellState::Free);
    EXPECT_NEAR(grid.probabilityAt(d), 0.4, 1e-6);
    for (int k = 0; k < 50; ++k)
        grid.updateCell(d, false);
    EXPECT_NEAR(grid.probabilityAt(d), 0.1192, 1e-6);
    EXPECT_EQ(grid.count(CellState::Occupied), 1u);
    EXPECT_EQ(grid.count(CellState::Free), 1u);
}

TEST(OccupancyGrid, BeamClearsCellsAndMarksItsEnd)
{
    OccupancyGrid grid(geometry());
    // From (0.025, 0.025), in cell (20, 20) of a grid with origin (-1, -1), along +x, hit at 1.0 m: the end point
    // lies at x = 1.025, in cell 40.
    const auto update = grid.integrateScan(singleBeam(0.025, 0.025, 0.0, 1.0));
    const int y = 20;
    for (int x = 20; x < 40; ++x)
        EXPECT_EQ(grid.state(Index(x, y)), CellState::Free) << x;
    EXPECT_EQ(grid.state(Index(40, y)), CellState::Occupied);
    EXPECT_EQ(grid.state(Index(41, y)), CellState::Unknown);
    EXPECT_EQ(grid.state(Index(19, y)), CellState::Unknown);
    EXPECT_EQ(grid.state(Index(30, y + 1)), CellState::Unknown);
    EXPECT_EQ(update.cellsUpdated, 21u);
    EXPECT_EQ(update.obstacleChanges, 1u);
    EXPECT_TRUE((update.obstacleMin == Index(40, y)).all());
    EXPECT_TRUE((update.obstacleMax == Index(40, y)).all());
    EXPECT_EQ(update.stateChanges, 21u);
    ASSERT_EQ(update.changedCells.size(), 21u);
    for (const auto i : update.changedCells)
        EXPECT_NE(grid.state(grid.geometry().fromLinear(i)), CellState::Unknown);
}

TEST(OccupancyGrid, AReturnPushedPastAClippedCellDoesNotClearIt)
{
    // A grazing beam that only clips a cell (a chord under 2 cm), with a return 1 cm past that chord (range noise
    // pushing a wall's return past the wall cell): the clipped cell lies within missMargin (3 cm) before the return
    // and must not be cleared; without the margin (the plain model) it is. The cells are found with
    // traverseSegment(), the grid's own traversal.
    const GridGeometry g = geometry();
    const Position origin(0.0123, 0.0171);
    const double angle = 0.3;
    const Position dir(std::cos(angle), std::sin(angle));
    std::optional<std::pair<Index, double>> clipped;  // the cell and where the beam leaves it [m]
    srm::traverseSegment(g, origin, origin + 3.0 * dir, [&](const Index &c, double t0, double t1) {
        if (t0 * 3.0 > 0.5 && (t1 - t0) * 3.0 < 0.02)
        {
            clipped = std::make_pair(c, t1 * 3.0);
            return false;
        }
        return true;
    });
    ASSERT_TRUE(clipped) << "no clipped cell on the beam";
    const double range = clipped->second + 0.01;

    OccupancyGrid withMargin(g);
    withMargin.integrateScan(singleBeam(origin.x(), origin.y(), angle, range));
    EXPECT_EQ(withMargin.state(clipped->first), CellState::Unknown);
    EXPECT_EQ(withMargin.state(*g.worldToCell(origin + 0.3 * dir)), CellState::Free);   // far before the return
    EXPECT_EQ(withMargin.state(*g.worldToCell(origin + range * dir)), CellState::Occupied);

    srm::SensorModel plain;
    plain.missMargin = 0.0;
    OccupancyGrid without(g, plain);
    without.integrateScan(singleBeam(origin.x(), origin.y(), angle, range));
    EXPECT_EQ(without.state(clipped->first), CellState::Free);

    srm::SensorModel bad;
    bad.missMargin = -0.01;
    EXPECT_THROW(OccupancyGrid(g, bad), srm::InvalidArgument);
}

TEST(OccupancyGrid, BeamWithoutReturnMarksNoObstacle)
{
    OccupancyGrid grid(geometry());
    grid.integrateScan(singleBeam(0.025, 0.025, 0.0, std::numeric_limits<double>::infinity(), 1.0));
    EXPECT_EQ(grid.count(CellState::Occupied), 0u);
    EXPECT_EQ(grid.state(Index(40, 20)), CellState::Free);  // the cell holding the max-range end
    EXPECT_EQ(grid.state(Index(41, 20)), CellState::Unknown);
    grid.integrateScan(singleBeam(0.025, 0.025, 0.0, 1.5, 1.0));  // range >= maxRange: no return either
    EXPECT_EQ(grid.count(CellState::Occupied), 0u);
}

TEST(OccupancyGrid, HitIsNotClearedByAnotherBeamOfTheSameScan)
{
    OccupancyGrid grid(geometry());
    LaserScan s = singleBeam(0.025, 0.025, 0.0, 0.5);
    // A second, longer beam along the same line passes through the first beam's end cell.
    s.angleIncrement = 0.0;
    s.ranges = {0.5, 1.0};
    grid.integrateScan(s);
    // Ends at x = 0.525 (cell 30) and x = 1.025 (cell 40).
    EXPECT_EQ(grid.state(Index(30, 20)), CellState::Occupied);
    EXPECT_NEAR(grid.probabilityAt(Index(30, 20)), 0.7, 1e-6);
    EXPECT_EQ(grid.state(Index(40, 20)), CellState::Occupied);
    // Cells between are updated once (one miss) although two beams cross them.
    EXPECT_NEAR(grid.probabilityAt(Index(25, 20)), 0.4, 1e-6);
}

TEST(OccupancyGrid, PartsOfBeamsOutsideTheGridAreIgnored)
{
    OccupancyGrid grid(geometry(20, 20, 0.1));
    EXPECT_NO_THROW(grid.integrateScan(singleBeam(-3.0, 0.0, 0.0, 10.0, 20.0)));
    EXPECT_EQ(grid.count(CellState::Occupied), 0u);  // the end lies outside
    EXPECT_EQ(grid.count(CellState::Free), 20u);     // one row crossed
    EXPECT_NEAR(grid.entropy(), grid.recomputeEntropy(), 1e-9);
}

TEST(OccupancyGrid, IncrementalEntropyMatchesRecomputation)
{
    const auto g = geometry(160, 120, 0.05);
    OccupancyGrid grid(g);
    std::mt19937 gen(42);
    for (int k = 0; k < 500; ++k)
    {
        grid.integrateScan(randomScan(gen, g));
        if (k % 50 == 49)
        {
            const double full = grid.recomputeEntropy();
            EXPECT_LT(std::abs(grid.entropy() - full) / full, 1e-9) << "after scan " << k;
        }
    }
    const double full = grid.recomputeEntropy();
    EXPECT_LT(std::abs(grid.entropy() - full) / full, 1e-9);
    EXPECT_LT(grid.entropy(), 160.0 * 120.0);
    // Counts agree with a full recount.
    std::size_t free = 0, occ = 0, unk = 0;
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
        {
            const auto s = grid.state(Index(x, y));
            free += s == CellState::Free;
            occ += s == CellState::Occupied;
            unk += s == CellState::Unknown;
        }
    EXPECT_EQ(free, grid.count(CellState::Free));
    EXPECT_EQ(occ, grid.count(CellState::Occupied));
    EXPECT_EQ(unk, grid.count(CellState::Unknown));
}

TEST(OccupancyGrid, SetLogOddsKeepsEntropy)
{
    OccupancyGrid grid(geometry(10, 10, 0.1));
    grid.setLogOdds(Index(1, 1), 100.0);  // clamped
    EXPECT_NEAR(grid.probabilityAt(Index(1, 1)), 0.971, 1e-6);
    grid.setLogOdds(Index(2, 1), -0.3);
    EXPECT_NEAR(grid.entropy(), grid.recomputeEntropy(), 1e-12);
}

TEST(OccupancyGrid, FrontierPredicateFourAndEightConnected)
{
    OccupancyGrid grid(geometry(10, 10, 0.1));
    // A 3x3 free block at (4..6, 4..6) with everything else unknown.
    for (int y = 4; y <= 6; ++y)
        for (int x = 4; x <= 6; ++x)
            grid.updateCell(Index(x, y), false);
    EXPECT_TRUE(grid.isFrontier(Index(4, 4)));
    EXPECT_TRUE(grid.isFrontier(Index(5, 4)));
    EXPECT_FALSE(grid.isFrontier(Index(5, 5)));  // interior
    EXPECT_FALSE(grid.isFrontier(Index(3, 3)));  // unknown itself
    // Fill the 4-neighbours of (5,5)'s ring: now make a free cell whose only unknown neighbour is diagonal.
    OccupancyGrid g2(geometry(3, 3, 0.1));
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x)
            if (!(x == 2 && y == 2))
                g2.updateCell(Index(x, y), !(x == 1 && y == 1) ? true : false);
    // (1,1) is free; its 4-neighbours are occupied; (2,2) is unknown and diagonal.
    EXPECT_FALSE(g2.isFrontier(Index(1, 1), srm::Connectivity::Four));
    EXPECT_TRUE(g2.isFrontier(Index(1, 1), srm::Connectivity::Eight));
    // The map border is not a frontier.
    OccupancyGrid g3(geometry(3, 3, 0.1));
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x)
            g3.updateCell(Index(x, y), false);
    EXPECT_FALSE(g3.isFrontier(Index(0, 0), srm::Connectivity::Eight));
    EXPECT_FALSE(g3.isFrontier(Index(-1, 0)));
}

namespace
{
    // Independent reference of informationGain: rays sampled densely instead of traversed cell by cell.
    double referenceGain(const OccupancyGrid &grid, const Position &x, const srm::GainRays &rays)
    {
        const auto &g = grid.geometry();
        const auto &m = grid.sensorModel();
        std::set<std::size_t> seen;
        double gain = 0.0;
        const double step = rays.fov / rays.beams;
        for (int b = 0; b < rays.beams; ++b)
        {
            const double a = rays.yaw - M_PI + b * step;
            const int n = 40000;
            for (int k = 0; k <= n; ++k)
            {
                const Position p = x + rays.maxRange * (static_cast<double>(k) / n) * Position(std::cos(a), std::sin(a));
                const auto c = g.worldToCell(p);
                if (!c)
                    break;
                const std::size_t i = g.linear(*c);
                if (seen.insert(i).second)
                {
                    const double l = grid.logOddsAt(*c);
                    const double lo = srm::logOdds(m.clampingMin), hi = srm::logOdds(m.clampingMax);
                    const double p0 = srm::probability(l);
                    const double ph = srm::probability(std::clamp(l + srm::logOdds(m.probHit), lo, hi));
                    const double pm = srm::probability(std::clamp(l + srm::logOdds(m.probMiss), lo, hi));
                    gain += srm::binaryEntropy(p0) - p0 * srm::binaryEntropy(ph) - (1 - p0) * srm::binaryEntropy(pm);
                }
                if (grid.state(*c) == CellState::Occupied)
                    break;
            }
        }
        return gain;
    }
}  // namespace

TEST(OccupancyGrid, InformationGainMatchesDenseReference)
{
    const auto g = geometry(120, 120, 0.05);
    OccupancyGrid grid(g);
    // A wall at x = 1.0 .. 1.05 (cells 40) from y = -1 to 5; scanned free space to its left.
    for (int y = 0; y < 120; ++y)
        grid.setLogOdds(Index(40, y), 3.0);
    for (int y = 30; y < 70; ++y)
        for (int x = 10; x < 40; ++x)
            grid.updateCell(Index(x, y), false);
    srm::GainRays rays;
    rays.beams = 72;
    rays.maxRange = 3.0;
    // Off the cell corners: a ray through exact corners visits a side cell there that dense sampling would not see.
    const Position x(0.3123, 1.2781);
    const double got = grid.informationGain(x, rays);
    const double ref = referenceGain(grid, x, rays);
    EXPECT_GT(got, 0.0);
    // Dense sampling can miss cells clipped by a hair; agreement within 1%.
    EXPECT_NEAR(got, ref, 0.01 * ref);
    // Nothing behind the wall counts: moving the unknown region behind the wall to free changes nothing.
    OccupancyGrid behind = grid;
    for (int y = 0; y < 120; ++y)
        for (int x2 = 41; x2 < 120; ++x2)
            behind.updateCell(Index(x2, y), false);
    EXPECT_DOUBLE_EQ(behind.informationGain(x, rays), got);
}

TEST(OccupancyGrid, InformationGainFallsAfterScanningThere)
{
    const auto g = geometry(120, 120, 0.05);
    OccupancyGrid grid(g);
    const Position x(2.0, 2.0);
    srm::GainRays rays;
    rays.maxRange = 2.0;
    const double before = grid.informationGain(x, rays);
    LaserScan s;
    s.pose = {x.x(), x.y(), 0.0};
    s.angleMin = -M_PI;
    s.angleIncrement = 2.0 * M_PI / 720;
    s.maxRange = 2.0;
    s.ranges.assign(720, std::numeric_limits<double>::infinity());
    grid.integrateScan(s);
    const double after = grid.informationGain(x, rays);
    EXPECT_LT(after, 0.9 * before);
    EXPECT_EQ(grid.informationGain(Position(100.0, 100.0), rays), 0.0);  // outside the grid

    // Scanned many times, the cells sit at the clamping bound: one more observation raises their expected entropy,
    // so the plain gain turns negative; the clamped gain counts those cells as 0 and the unknown rim beyond the
    // scanned disc alone.
    for (int k = 0; k < 30; ++k)
        grid.integrateScan(s);
    srm::GainRays longer = rays;
    longer.maxRange = 2.5;
    EXPECT_LT(grid.informationGain(x, rays), 0.0);
    srm::GainRays clamped = longer;
    clamped.clampNegative = true;
    const double rim = grid.informationGain(x, clamped);
    EXPECT_GT(rim, 0.0);
    EXPECT_GT(rim, grid.informationGain(x, longer));
    clamped.maxRange = 2.0;
    EXPECT_GE(grid.informationGain(x, clamped), 0.0);
    EXPECT_LT(grid.informationGain(x, clamped), 0.05 * before);
}

TEST(OccupancyGrid, FromMapSetsKnownCells)
{
    srm::MapFile map;
    map.geometry = geometry(4, 3, 0.1);
    map.data = {0, 0, 100, -1, 0, 100, -1, -1, 100, 0, 0, 0};
    OccupancyGrid grid = OccupancyGrid::fromMap(map);
    EXPECT_EQ(grid.state(Index(0, 0)), CellState::Free);
    EXPECT_EQ(grid.state(Index(2, 0)), CellState::Occupied);
    EXPECT_EQ(grid.state(Index(3, 0)), CellState::Unknown);
    EXPECT_EQ(grid.count(CellState::Free), 6u);
    EXPECT_EQ(grid.count(CellState::Occupied), 3u);
    EXPECT_EQ(grid.count(CellState::Unknown), 3u);
    EXPECT_NEAR(grid.entropy(), grid.recomputeEntropy(), 1e-12);
}
