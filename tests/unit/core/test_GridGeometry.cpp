#include <gtest/gtest.h>

#include <limits>

#include "srm/GridGeometry.h"

using srm::GridGeometry;
using srm::Index;
using srm::Position;

namespace
{
    GridGeometry makeGeometry()
    {
        GridGeometry g;
        g.resolution = 0.1;
        g.origin = Position(-1.0, 2.0);
        g.width = 30;
        g.height = 20;
        return g;
    }
}  // namespace

TEST(GridGeometry, WorldToCellInside)
{
    const auto g = makeGeometry();
    const auto c = g.worldToCell(Position(-0.95, 2.05));
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ((*c).x(), 0);
    EXPECT_EQ((*c).y(), 0);
    const auto d = g.worldToCell(Position(1.95, 3.95));
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ((*d).x(), 29);
    EXPECT_EQ((*d).y(), 19);
}

TEST(GridGeometry, WorldToCellOutsideReportsNothing)
{
    const auto g = makeGeometry();
    EXPECT_FALSE(g.worldToCell(Position(-1.01, 2.5)).has_value());
    EXPECT_FALSE(g.worldToCell(Position(0.0, 1.99)).has_value());
    EXPECT_FALSE(g.worldToCell(Position(2.0, 3.0)).has_value());  // upper bound is exclusive
    EXPECT_FALSE(g.worldToCell(Position(0.0, 4.0)).has_value());
    EXPECT_FALSE(g.worldToCell(Position(std::numeric_limits<double>::quiet_NaN(), 3.0)).has_value());
    EXPECT_FALSE(g.worldToCell(Position(std::numeric_limits<double>::infinity(), 3.0)).has_value());
    EXPECT_FALSE(g.worldToCell(Position(1e300, 3.0)).has_value());
}

TEST(GridGeometry, CellCenterRoundTrip)
{
    const auto g = makeGeometry();
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
        {
            const auto c = g.worldToCell(g.cellCenter(Index(x, y)));
            ASSERT_TRUE(c.has_value());
            EXPECT_TRUE(((*c) == Index(x, y)).all());
            EXPECT_TRUE((g.fromLinear(g.linear(Index(x, y))) == Index(x, y)).all());
        }
}

TEST(GridGeometry, ContainsAndArea)
{
    const auto g = makeGeometry();
    EXPECT_TRUE(g.contains(Index(0, 0)));
    EXPECT_TRUE(g.contains(Index(29, 19)));
    EXPECT_FALSE(g.contains(Index(30, 0)));
    EXPECT_FALSE(g.contains(Index(0, -1)));
    EXPECT_EQ(g.cellCount(), 600u);
    EXPECT_NEAR(g.cellArea(), 0.01, 1e-15);
    EXPECT_NEAR(g.maxCorner().x(), 2.0, 1e-12);
    EXPECT_NEAR(g.maxCorner().y(), 4.0, 1e-12);
}
