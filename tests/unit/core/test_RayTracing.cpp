#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "srm/RayTracing.h"

using srm::GridGeometry;
using srm::Index;
using srm::Position;

namespace
{
    GridGeometry grid(int w, int h, double res, Position origin = Position(0.0, 0.0))
    {
        GridGeometry g;
        g.width = w;
        g.height = h;
        g.resolution = res;
        g.origin = origin;
        return g;
    }

    std::vector<std::pair<int, int>> traverse(const GridGeometry &g, const Position &a, const Position &b)
    {
        std::vector<std::pair<int, int>> cells;
        srm::traverseSegment(g, a, b, [&](const Index &c, double, double) {
            cells.emplace_back(c.x(), c.y());
            return true;
        });
        return cells;
    }

    // Independent reference: the cells that contain points sampled densely along the segment.
    std::set<std::pair<int, int>> sampled(const GridGeometry &g, const Position &a, const Position &b)
    {
        std::set<std::pair<int, int>> cells;
        const int n = 200000;
        for (int k = 0; k <= n; ++k)
        {
            const Position p = a + (b - a) * (static_cast<double>(k) / n);
            if (auto c = g.worldToCell(p))
                cells.emplace((*c).x(), (*c).y());
        }
        return cells;
    }
}  // namespace

TEST(RayTracing, HorizontalSegment)
{
    const auto g = grid(10, 10, 1.0);
    const auto cells = traverse(g, Position(0.5, 2.5), Position(5.5, 2.5));
    ASSERT_EQ(cells.size(), 6u);
    for (int i = 0; i < 6; ++i)
        EXPECT_EQ(cells[static_cast<std::size_t>(i)], std::make_pair(i, 2));
}

TEST(RayTracing, SingleCellSegment)
{
    const auto g = grid(10, 10, 1.0);
    const auto cells = traverse(g, Position(3.2, 3.3), Position(3.7, 3.9));
    ASSERT_EQ(cells.size(), 1u);
    EXPECT_EQ(cells[0], std::make_pair(3, 3));
}

TEST(RayTracing, MatchesDenseSamplingOnRandomSegments)
{
    const auto g = grid(40, 30, 0.05, Position(-0.7, 0.3));
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> ux(-1.0, 1.8), uy(0.0, 2.1);
    for (int trial = 0; trial < 200; ++trial)
    {
        const Position a(ux(gen), uy(gen)), b(ux(gen), uy(gen));
        std::vector<std::pair<int, int>> cells;
        std::vector<double> lengths;
        srm::traverseSegment(g, a, b, [&](const Index &c, double tIn, double tOut) {
            cells.emplace_back(c.x(), c.y());
            lengths.push_back((tOut - tIn) * (b - a).norm());
            return true;
        });
        const std::set<std::pair<int, int>> got(cells.begin(), cells.end());
        EXPECT_EQ(got.size(), cells.size()) << "a cell visited twice";
        const auto ref = sampled(g, a, b);
        // Every sampled cell is visited; a visited cell the samples missed is crossed for less than the
        // sampling step (a corner clipped by a hair).
        for (const auto &c : ref)
            EXPECT_TRUE(got.count(c)) << "missed cell " << c.first << "," << c.second;
        for (std::size_t k = 0; k < cells.size(); ++k)
            if (!ref.count(cells[k]))
            {
                EXPECT_LT(lengths[k], 2.0 * (b - a).norm() / 200000.0);
            }
        for (std::size_t k = 1; k < cells.size(); ++k)
        {
            const int d = std::abs(cells[k].first - cells[k - 1].first) + std::abs(cells[k].second - cells[k - 1].second);
            EXPECT_EQ(d, 1) << "consecutive cells must share a side";
        }
    }
}

TEST(RayTracing, ParametersCoverTheClippedSegment)
{
    const auto g = grid(20, 20, 0.1);
    const Position a(-0.5, 0.35), b(2.5, 1.05);  // starts and ends outside the grid
    double t0 = 0.0, t1 = 0.0;
    ASSERT_TRUE(srm::clipSegmentToGrid(g, a, b, t0, t1));
    double last = t0;
    bool first = true;
    srm::traverseSegment(g, a, b, [&](const Index &c, double tIn, double tOut) {
        EXPECT_TRUE(g.contains(c));
        EXPECT_NEAR(tIn, first ? t0 : last, 1e-12);
        EXPECT_LE(tIn, tOut + 1e-12);
        // The midpoint of the cell's parameter interval lies inside the cell.
        const Position m = a + (b - a) * (0.5 * (tIn + tOut));
        const auto mc = g.worldToCell(m);
        if (tOut - tIn > 1e-9)
        {
            EXPECT_TRUE(mc.has_value());
            EXPECT_TRUE(mc && ((*mc) == c).all());
        }
        last = tOut;
        first = false;
        return true;
    });
    EXPECT_NEAR(last, t1, 1e-12);
}

TEST(RayTracing, SegmentMissingTheGridVisitsNothing)
{
    const auto g = grid(10, 10, 1.0);
    EXPECT_TRUE(traverse(g, Position(-5.0, -1.0), Position(-1.0, 20.0)).empty());
    EXPECT_TRUE(traverse(g, Position(11.0, 0.0), Position(11.0, 9.0)).empty());
}

TEST(RayTracing, ActionCanStopTheTraversal)
{
    const auto g = grid(10, 10, 1.0);
    int visited = 0;
    const bool completed = srm::traverseSegment(g, Position(0.5, 0.5), Position(9.5, 0.5), [&](const Index &c, double, double) {
        ++visited;
        return c.x() < 3;
    });
    EXPECT_FALSE(completed);
    EXPECT_EQ(visited, 4);
}

TEST(RayTracing, DiagonalThroughCornerVisitsASideCell)
{
    // A segment through the exact corner between diagonal cells must visit one of the two side cells,
    // so a diagonal wall of cells touching at corners cannot be crossed.
    const auto g = grid(4, 4, 1.0);
    const auto cells = traverse(g, Position(0.5, 0.5), Position(2.5, 2.5));
    ASSERT_GE(cells.size(), 4u);
    EXPECT_EQ(cells.front(), std::make_pair(0, 0));
    EXPECT_EQ(cells.back(), std::make_pair(2, 2));
    EXPECT_TRUE(std::find(cells.begin(), cells.end(), std::make_pair(1, 0)) != cells.end() ||
                std::find(cells.begin(), cells.end(), std::make_pair(0, 1)) != cells.end());
}

TEST(RayTracing, ThroughACornerBothSideCellsAreVisited)
{
    const auto g = grid(4, 4, 1.0);
    const auto cells = traverse(g, Position(0.5, 0.5), Position(2.5, 2.5));
    const std::vector<std::pair<int, int>> expected{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}};
    EXPECT_EQ(cells, expected);
}

TEST(RayTracing, APartOfASegmentVisitsNoCellTheWholeSegmentDoesNot)
{
    // A 45-degree segment through cell corners (found in an exploration: a motion checker accepted the segment and
    // refused its first 0.25 m), and parts of it starting and ending at points along it, which rounding puts a hair
    // off the diagonal: each part's cells are among the whole segment's.
    const auto g = grid(80, 80, 0.05);
    const Position a(3.113214973, 3.663214973), b(2.825, 3.375);
    const auto whole = traverse(g, a, b);
    for (int k = 1; k <= 40; ++k)
        for (int j = 0; j < k; ++j)
        {
            const Position from = a + (b - a) * (j / 40.0);
            const Position to = a + (b - a) * (k / 40.0);
            for (const auto &c : traverse(g, from, to))
                ASSERT_TRUE(std::find(whole.begin(), whole.end(), c) != whole.end())
                    << "part " << j << ".." << k << " visits (" << c.first << ", " << c.second << ")";
        }
}
