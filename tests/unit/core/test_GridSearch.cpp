/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// srm::GridSearch: step costs, no corner cutting, A* against Dijkstra, several targets, paths, buffer reuse.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "srm/GridSearch.h"

using srm::GridGeometry;
using srm::GridSearch;
using srm::Index;

namespace
{
    GridGeometry grid(int w, int h, double res = 0.1)
    {
        GridGeometry g;
        g.resolution = res;
        g.width = w;
        g.height = h;
        return g;
    }

    /** Bellman-Ford relaxation to a fixed point with the same moves (no corner cutting), in metres. */
    std::vector<double> bruteForce(const GridGeometry &g, const std::vector<std::uint8_t> &open, std::size_t source)
    {
        const double inf = std::numeric_limits<double>::infinity();
        std::vector<double> d(g.cellCount(), inf);
        d[source] = 0.0;
        auto ok = [&](int x, int y) { return g.contains(Index(x, y)) && open[g.linear(Index(x, y))] != 0; };
        for (bool changed = true; changed;)
        {
            changed = false;
            for (int y = 0; y < g.height; ++y)
                for (int x = 0; x < g.width; ++x)
                {
                    const std::size_t i = g.linear(Index(x, y));
                    if (i != source && open[i] == 0)
                        continue;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                        {
                            if ((dx == 0 && dy == 0) || !ok(x + dx, y + dy))
                                continue;
                            if (dx != 0 && dy != 0 && (!ok(x + dx, y) || !ok(x, y + dy)))
                                continue;
                            const std::size_t j = g.linear(Index(x + dx, y + dy));
                            const double c = d[i] + g.resolution * (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
                            if (c < d[j] - 1e-12)
                            {
                                d[j] = c;
                                changed = true;
                            }
                        }
                }
        }
        return d;
    }
}  // namespace

TEST(GridSearch, StepCostsOnAnOpenGrid)
{
    const GridGeometry g = grid(10, 10);
    GridSearch search(g);
    search.run({g.linear(Index(0, 0))}, [](const Index &) { return true; });
    EXPECT_DOUBLE_EQ(search.distance(g.linear(Index(0, 0))), 0.0);
    EXPECT_NEAR(search.distance(g.linear(Index(3, 0))), 0.3, 1e-12);
    EXPECT_NEAR(search.distance(g.linear(Index(3, 3))), 0.3 * std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(search.distance(g.linear(Index(9, 4))), 0.1 * (5.0 + 4.0 * std::sqrt(2.0)), 1e-12);
    EXPECT_EQ(search.parent(g.linear(Index(0, 0))), GridSearch::NONE);
}

TEST(GridSearch, NoCornerCutting)
{
    // (1, 0) and (0, 1) blocked: (1, 1) is reached round them, not diagonally from (0, 0); here it is cut off.
    const GridGeometry g = grid(3, 3);
    std::vector<std::uint8_t> open(g.cellCount(), 1);
    open[g.linear(Index(1, 0))] = 0;
    open[g.linear(Index(0, 1))] = 0;
    GridSearch search(g);
    search.run({g.linear(Index(0, 0))}, [&](const Index &c) { return open[g.linear(c)] != 0; });
    EXPECT_TRUE(std::isinf(search.distance(g.linear(Index(1, 1)))));
    EXPECT_TRUE(search.pathTo(g.linear(Index(2, 2))).empty());
    // One of them open: the diagonal step is still forbidden, the way is two straight steps.
    open[g.linear(Index(1, 0))] = 1;
    search.run({g.linear(Index(0, 0))}, [&](const Index &c) { return open[g.linear(c)] != 0; });
    EXPECT_NEAR(search.distance(g.linear(Index(1, 1))), 0.2, 1e-12);
}

TEST(GridSearch, DijkstraAndAStarMatchTheBruteForce)
{
    std::mt19937 rng(11);
    for (int trial = 0; trial < 8; ++trial)
    {
        const GridGeometry g = grid(17, 13, 0.05);
        std::vector<std::uint8_t> open(g.cellCount());
        std::bernoulli_distribution p(0.72);
        for (auto &o : open)
            o = p(rng) ? 1 : 0;
        const std::size_t source = g.linear(Index(8, 6));
        auto passable = [&](const Index &c) { return open[g.linear(c)] != 0; };
        const std::vector<double> ref = bruteForce(g, open, source);
        GridSearch search(g);  // reused by every search below
        search.run({source}, passable);
        for (std::size_t i = 0; i < ref.size(); ++i)
        {
            if (std::isinf(ref[i]))
                EXPECT_TRUE(std::isinf(search.distance(i))) << "cell " << i;
            else
                EXPECT_NEAR(search.distance(i), ref[i], 1e-9) << "cell " << i;
        }
        // A* to single targets: the same costs, and paths of valid moves that add up to them.
        for (std::size_t t = 0; t < g.cellCount(); t += 7)
        {
            const std::size_t reached = search.run({source}, passable, {t});
            if (std::isinf(ref[t]))
            {
                EXPECT_EQ(reached, GridSearch::NONE);
                continue;
            }
            ASSERT_EQ(reached, t);
            EXPECT_NEAR(search.distance(t), ref[t], 1e-9);
            const auto path = search.pathTo(t);
            ASSERT_FALSE(path.empty());
            EXPECT_EQ(path.front(), source);
            EXPECT_EQ(path.back(), t);
            double length = 0.0;
            for (std::size_t k = 1; k < path.size(); ++k)
            {
                const Index a = g.fromLinear(path[k - 1]), b = g.fromLinear(path[k]);
                const int dx = b.x() - a.x(), dy = b.y() - a.y();
                ASSERT_LE(std::abs(dx), 1);
                ASSERT_LE(std::abs(dy), 1);
                EXPECT_TRUE(passable(b));
                if (dx != 0 && dy != 0)
                {
                    EXPECT_TRUE(passable(Index(a.x() + dx, a.y())));
                    EXPECT_TRUE(passable(Index(a.x(), a.y() + dy)));
                }
                length += g.resolution * (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
            }
            EXPECT_NEAR(length, ref[t], 1e-9);
        }
    }
}

TEST(GridSearch, SeveralTargetsAndSources)
{
    const GridGeometry g = grid(20, 5);
    auto all = [](const Index &) { return true; };
    GridSearch search(g);
    const std::size_t near = g.linear(Index(4, 2)), far = g.linear(Index(15, 2));
    // The nearer target is settled first; with stopAfterTargets = 1 the search ends there.
    EXPECT_EQ(search.run({g.linear(Index(0, 2))}, all, {far, near}, 1), near);
    EXPECT_NEAR(search.distance(near), 0.4, 1e-12);
    // All targets: both get their distances.
    EXPECT_EQ(search.run({g.linear(Index(0, 2))}, all, {far, near}), near);
    EXPECT_NEAR(search.distance(far), 1.5, 1e-12);
    // Two sources: each cell's distance is to the nearer source.
    search.run({g.linear(Index(0, 2)), g.linear(Index(19, 2))}, all);
    EXPECT_NEAR(search.distance(g.linear(Index(17, 2))), 0.2, 1e-12);
    EXPECT_NEAR(search.distance(g.linear(Index(3, 2))), 0.3, 1e-12);
}

TEST(GridSearch, CellCostsMakeThePathGoRoundExpensiveCells)
{
    // 20 x 10 cells; the block x in [8, 12), y < 7 costs 10 per metre. Straight through it: 16 steps, 4 of them
    // in the block, 12 + 40 = 52 steps' worth; round it (up to row 7 and back) is far cheaper.
    const GridGeometry g = grid(20, 10);
    auto expensive = [](const Index &c) { return c.x() >= 8 && c.x() < 12 && c.y() < 7; };
    GridSearch search(g);
    const std::size_t from = g.linear(Index(2, 2)), to = g.linear(Index(18, 2));
    search.runWithCost({from}, [](const Index &) { return true; },
                       [&](const Index &c) { return expensive(c) ? 10.0 : 1.0; });
    EXPECT_LT(search.distance(to), 5.2);
    EXPECT_GT(search.distance(to), 1.6);  // longer than the straight 16 steps
    for (const std::size_t c : search.pathTo(to))
        EXPECT_FALSE(expensive(g.fromLinear(c))) << g.fromLinear(c).x() << ", " << g.fromLinear(c).y();
    // Cost 1 everywhere: the distances of run().
    GridSearch plain(g);
    plain.run({from}, [](const Index &) { return true; });
    search.runWithCost({from}, [](const Index &) { return true; }, [](const Index &) { return 1.0; });
    for (std::size_t c = 0; c < g.cellCount(); ++c)
        EXPECT_DOUBLE_EQ(search.distance(c), plain.distance(c)) << c;
}
