/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"

using srm::DistanceField;
using srm::GridGeometry;
using srm::Index;
using srm::Position;

namespace
{
    GridGeometry makeGeometry(int w, int h, double res = 0.1, Position origin = Position(0.0, 0.0))
    {
        GridGeometry g;
        g.resolution = res;
        g.origin = origin;
        g.width = w;
        g.height = h;
        return g;
    }

    /** A row-major obstacle mask with its predicate. */
    struct Mask
    {
        GridGeometry g;
        std::vector<std::uint8_t> cells;

        explicit Mask(const GridGeometry &geometry) : g(geometry), cells(geometry.cellCount(), 0)
        {
        }
        bool operator()(const Index &i) const
        {
            return cells[g.linear(i)] != 0;
        }
        void set(const Index &i, bool v)
        {
            cells[g.linear(i)] = v ? 1 : 0;
        }
    };

    /** Brute-force truncated squared distance [cells^2] of every cell. */
    std::vector<std::int64_t> bruteForce(const Mask &m, std::int64_t limitSq)
    {
        std::vector<std::int64_t> d(m.g.cellCount(), DistanceField::kBeyond);
        for (int y = 0; y < m.g.height; ++y)
            for (int x = 0; x < m.g.width; ++x)
            {
                std::int64_t best = DistanceField::kBeyond;
                for (int oy = 0; oy < m.g.height; ++oy)
                    for (int ox = 0; ox < m.g.width; ++ox)
                        if (m(Index(ox, oy)))
                        {
                            const std::int64_t dx = x - ox, dy = y - oy;
                            best = std::min(best, dx * dx + dy * dy);
                        }
                d[m.g.linear(Index(x, y))] = best > limitSq ? DistanceField::kBeyond : best;
            }
        return d;
    }

    void expectSameField(const DistanceField &a, const std::vector<std::int64_t> &expected, const std::string &what)
    {
        const GridGeometry &g = a.geometry();
        int mismatches = 0;
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const Index i(x, y);
                if (a.distanceSquaredCells(i) != expected[g.linear(i)] && ++mismatches <= 5)
                    ADD_FAILURE() << what << ": cell (" << x << ", " << y << ") has " << a.distanceSquaredCells(i)
                                  << ", expected " << expected[g.linear(i)];
            }
        EXPECT_EQ(mismatches, 0) << what;
    }

    std::vector<std::int64_t> fieldOf(const DistanceField &f)
    {
        const GridGeometry &g = f.geometry();
        std::vector<std::int64_t> d(g.cellCount());
        for (std::size_t i = 0; i < d.size(); ++i)
            d[i] = f.distanceSquaredCells(g.fromLinear(i));
        return d;
    }
}  // namespace

TEST(DistanceField, EmptyGridIsMaxDistanceEverywhere)
{
    const GridGeometry g = makeGeometry(13, 7, 0.05);
    DistanceField field(g, 0.4);
    // Before and after compute: no obstacle at all.
    for (int pass = 0; pass < 2; ++pass)
    {
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                EXPECT_EQ(field.distance(Index(x, y)), 0.4);
                EXPECT_EQ(field.distanceSquaredCells(Index(x, y)), DistanceField::kBeyond);
            }
        field.compute([](const Index &) { return false; });
    }
}

TEST(DistanceField, SingleObstacle)
{
    const GridGeometry g = makeGeometry(20, 15, 0.1, Position(-1.0, 2.0));
    DistanceField field(g, 100.0);
    const Index o(6, 9);
    field.compute([&](const Index &i) { return (i == o).all(); });
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
        {
            const double expected = (g.cellCenter(Index(x, y)) - g.cellCenter(o)).norm();
            EXPECT_NEAR(field.distance(Index(x, y)), expected, 1e-12);
            const std::int64_t dx = x - o.x(), dy = y - o.y();
            EXPECT_EQ(field.distanceSquaredCells(Index(x, y)), dx * dx + dy * dy);
        }
    EXPECT_EQ(field.distance(o), 0.0);
    // Position queries: the cell containing the position, nothing outside.
    const auto inside = field.distanceAt(g.cellCenter(Index(9, 13)) + Position(0.04, -0.04));
    ASSERT_TRUE(inside.has_value());
    EXPECT_NEAR(*inside, 0.5, 1e-12);  // (3, 4) cells away
    EXPECT_FALSE(field.distanceAt(Position(-1.01, 2.5)).has_value());
    EXPECT_FALSE(field.distanceAt(Position(0.0, 3.51)).has_value());
    EXPECT_FALSE(field.distanceAt(Position(std::nan(""), 3.0)).has_value());
}

TEST(DistanceField, OutsideOfTheGridIsFree)
{
    // An obstacle-free grid stays at maxDistance even at the border: the outside is no obstacle.
    const GridGeometry g = makeGeometry(5, 5, 1.0);
    DistanceField field(g, 3.0);
    field.compute([](const Index &i) { return i.x() == 4 && i.y() == 4; });
    EXPECT_EQ(field.distance(Index(0, 0)), 3.0);  // sqrt(32) > 3
    EXPECT_NEAR(field.distance(Index(4, 2)), 2.0, 1e-12);
    EXPECT_NEAR(field.distance(Index(2, 2)), std::sqrt(8.0), 1e-12);
}

TEST(DistanceField, Truncation)
{
    const GridGeometry g = makeGeometry(30, 1, 0.05);
    DistanceField field(g, 0.3);  // 6 cells
    EXPECT_EQ(field.truncationSquaredCells(), 36);
    field.compute([](const Index &i) { return i.x() == 0; });
    for (int x = 0; x <= 6; ++x)
    {
        EXPECT_EQ(field.distanceSquaredCells(Index(x, 0)), x * x);
        EXPECT_NEAR(field.distance(Index(x, 0)), 0.05 * x, 1e-12);
    }
    for (int x = 7; x < 30; ++x)
    {
        EXPECT_EQ(field.distanceSquaredCells(Index(x, 0)), DistanceField::kBeyond);
        EXPECT_EQ(field.distance(Index(x, 0)), 0.3);
    }
    // A radius that is a whole number of cells only up to rounding (0.3 / 0.1 = 2.9999...) counts as whole.
    EXPECT_EQ(DistanceField(makeGeometry(4, 4, 0.1), 0.3).truncationSquaredCells(), 9);
    // Non-integer radius: floor of its square.
    EXPECT_EQ(DistanceField(makeGeometry(4, 4, 1.0), 2.5).truncationSquaredCells(), 6);
}

TEST(DistanceField, MatchesBruteForceOnRandomGrids)
{
    std::mt19937 rng(12345);
    for (int trial = 0; trial < 60; ++trial)
    {
        const int w = std::uniform_int_distribution<int>(1, 24)(rng);
        const int h = std::uniform_int_distribution<int>(1, 24)(rng);
        const double density = std::uniform_real_distribution<double>(0.0, 0.3)(rng);
        const double maxDistance = trial % 3 == 0 ? std::numeric_limits<double>::infinity()
                                                  : std::uniform_real_distribution<double>(0.1, 2.0)(rng);
        Mask mask(makeGeometry(w, h, 0.1));
        std::bernoulli_distribution obstacle(density);
        for (auto &c : mask.cells)
            c = obstacle(rng) ? 1 : 0;
        DistanceField field(mask.g, maxDistance);
        field.compute(std::cref(mask));
        expectSameField(field, bruteForce(mask, field.truncationSquaredCells()),
                        "trial " + std::to_string(trial) + " (" + std::to_string(w) + " x " + std::to_string(h) + ")");
        // Metric distances agree with the squared cell distances.
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
                const std::int64_t d2 = field.distanceSquaredCells(Index(x, y));
                const double expected = d2 == DistanceField::kBeyond
                                            ? maxDistance
                                            : std::min(maxDistance, 0.1 * std::sqrt(static_cast<double>(d2)));
                EXPECT_DOUBLE_EQ(field.distance(Index(x, y)), expected);
            }
    }
}

TEST(DistanceField, ParabolaTiesAndDenseLines)
{
    // Patterns with many equidistant obstacles (ties between parabolas) and full rows/columns.
    const GridGeometry g = makeGeometry(17, 11, 1.0);
    const std::vector<std::function<bool(const Index &)>> patterns = {
        [](const Index &i) { return i.x() % 2 == 0; },
        [](const Index &i) { return (i.x() + i.y()) % 4 == 0; },
        [](const Index &i) { return i.y() == 5 || i.x() == 8; },
        [](const Index &i) { return i.x() == 0 || i.x() == 16; },
        [](const Index &) { return true; },
    };
    for (std::size_t k = 0; k < patterns.size(); ++k)
    {
        Mask mask(g);
        for (std::size_t i = 0; i < mask.cells.size(); ++i)
            mask.cells[i] = patterns[k](g.fromLinear(i)) ? 1 : 0;
        DistanceField field(g, 1e9);
        field.compute(std::cref(mask));
        expectSameField(field, bruteForce(mask, field.truncationSquaredCells()), "pattern " + std::to_string(k));
    }
}

TEST(DistanceField, UpdateMatchesFullComputeUnderRandomEdits)
{
    std::mt19937 rng(2024);
    struct Case
    {
        int w, h;
        double resolution, maxDistance;
    };
    const std::vector<Case> cases = {{40, 30, 0.1, 0.5}, {33, 47, 0.05, 0.32}, {25, 25, 1.0, 3.7}, {20, 9, 0.1, 100.0}};
    for (const Case &c : cases)
    {
        Mask mask(makeGeometry(c.w, c.h, c.resolution));
        std::bernoulli_distribution initial(0.08);
        for (auto &cell : mask.cells)
            cell = initial(rng) ? 1 : 0;
        DistanceField incremental(mask.g, c.maxDistance);
        incremental.compute(std::cref(mask));
        for (int step = 0; step < 150; ++step)
        {
            // A random box, partly outside the grid sometimes; inside it obstacles are added or removed.
            std::uniform_int_distribution<int> px(-3, c.w + 2), py(-3, c.h + 2), side(0, 6);
            const Index lo(px(rng), py(rng));
            const Index hi = lo + Index(side(rng), side(rng));
            const int mode = step % 3;  // 0 insert, 1 remove, 2 random flips
            std::bernoulli_distribution coin(0.5);
            for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), c.h - 1); ++y)
                for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), c.w - 1); ++x)
                {
                    if (!coin(rng))
                        continue;
                    const Index i(x, y);
                    mask.set(i, mode == 0 ? true : (mode == 1 ? false : !mask(i)));
                }
            incremental.update(std::cref(mask), lo, hi);
            DistanceField full(mask.g, c.maxDistance);
            full.compute(std::cref(mask));
            const std::string what = std::to_string(c.w) + "x" + std::to_string(c.h) + " step " + std::to_string(step);
            expectSameField(incremental, fieldOf(full), what);
            if (step % 50 == 49)
                expectSameField(incremental, bruteForce(mask, incremental.truncationSquaredCells()), what + " (brute)");
            if (HasFailure())
                return;
        }
    }
}

TEST(DistanceField, UpdateByChangedCellsMatchesFullCompute)
{
    // Flips scattered over a large grid (one window per tile is cheaper) and flips packed in one area (one window
    // over their box), cells outside the grid ignored: every update gives what compute() gives.
    std::mt19937 rng(77);
    const GridGeometry g = makeGeometry(230, 170, 0.05);
    for (const double maxDistance : {0.3, 1.0, 3.0})
    {
        Mask mask(g);
        std::bernoulli_distribution initial(0.05);
        for (auto &cell : mask.cells)
            cell = initial(rng) ? 1 : 0;
        DistanceField incremental(g, maxDistance);
        incremental.compute(std::cref(mask));
        for (int step = 0; step < 40; ++step)
        {
            std::vector<Index> changed;
            const bool scattered = step % 2 == 0;
            std::uniform_int_distribution<int> count(1, scattered ? 12 : 80);
            std::uniform_int_distribution<int> px(-2, g.width + 1), py(-2, g.height + 1), near(-6, 6);
            const Index centre(px(rng), py(rng));
            for (int k = count(rng); k > 0; --k)
            {
                const Index c = scattered ? Index(px(rng), py(rng)) : Index(centre.x() + near(rng), centre.y() + near(rng));
                changed.push_back(c);
                if (g.contains(c))
                    mask.set(c, !mask(c));
            }
            incremental.update(std::cref(mask), changed);
            DistanceField full(g, maxDistance);
            full.compute(std::cref(mask));
            expectSameField(incremental, fieldOf(full),
                            "max " + std::to_string(maxDistance) + " step " + std::to_string(step));
            if (HasFailure())
                return;
        }
    }
    // An empty list changes nothing and asks nothing.
    DistanceField field(g, 0.5);
    field.update([](const Index &) -> bool { throw std::logic_error("asked"); }, std::vector<Index>{});
    EXPECT_EQ(field.distanceSquaredCells(Index(3, 3)), DistanceField::kBeyond);
}

TEST(DistanceField, UpdateFromAnObstacleMaskEqualsTheSameUpdateFromAPredicate)
{
    std::mt19937 rng(5);
    const GridGeometry g = makeGeometry(90, 70, 0.05);
    std::vector<std::uint8_t> codes(g.cellCount(), 0);  // 0 unknown, 1 free, 2 occupied
    auto isObstacle = [&](const Index &c) { return codes[g.linear(c)] == 2; };
    DistanceField byMask(g, 1.0), byPredicate(g, 1.0);
    std::uniform_int_distribution<int> px(0, g.width - 1), py(0, g.height - 1), code(0, 2);
    for (int step = 0; step < 30; ++step)
    {
        std::vector<Index> changed;
        for (int k = 0; k < 25; ++k)
        {
            const Index c(px(rng), py(rng));
            codes[g.linear(c)] = static_cast<std::uint8_t>(code(rng));
            changed.push_back(c);
        }
        byMask.update(DistanceField::ObstacleMask{&codes, 2}, changed);
        byPredicate.update(isObstacle, changed);
        expectSameField(byMask, fieldOf(byPredicate), "step " + std::to_string(step));
        if (HasFailure())
            return;
    }
    DistanceField full(g, 1.0);
    full.compute(isObstacle);
    expectSameField(byMask, fieldOf(full), "against compute()");
    const std::vector<std::uint8_t> wrongSize(10, 0);
    EXPECT_THROW(byMask.update(DistanceField::ObstacleMask{&wrongSize, 2}, {Index(1, 1)}), srm::InvalidArgument);
    EXPECT_THROW(byMask.update(DistanceField::ObstacleMask{}, {Index(1, 1)}), srm::InvalidArgument);
}

TEST(DistanceField, UpdateByChangedCellsUsesSmallWindowsForScatteredChanges)
{
    const GridGeometry g = makeGeometry(400, 400, 0.1);
    DistanceField field(g, 0.5);  // 5 cells: a window of 21 x 21 source cells per isolated change
    int calls = 0;
    field.update(
        [&](const Index &)
        {
            ++calls;
            return false;
        },
        std::vector<Index>{Index(20, 20), Index(380, 380)});
    EXPECT_EQ(calls, 2 * 21 * 21);  // not the 381 x 381 box
}

TEST(DistanceField, UpdateQueriesOnlyTheSourceWindow)
{
    const GridGeometry g = makeGeometry(100, 100, 0.1);
    DistanceField field(g, 0.5);  // 5 cells: sources within 10 cells of the box
    Mask mask(g);
    mask.set(Index(50, 50), true);
    int calls = 0;
    Index lo(1000, 1000), hi(-1, -1);
    field.update(
        [&](const Index &i)
        {
            ++calls;
            lo = lo.min(i);
            hi = hi.max(i);
            return mask(i);
        },
        Index(50, 50), Index(50, 50));
    EXPECT_EQ(calls, 21 * 21);
    EXPECT_TRUE((lo == Index(40, 40)).all());
    EXPECT_TRUE((hi == Index(60, 60)).all());
    EXPECT_NEAR(field.distance(Index(53, 54)), 0.5, 1e-12);
    EXPECT_EQ(field.distance(Index(54, 54)), 0.5);  // sqrt(32) cells > 5: truncated
}

TEST(DistanceField, UpdateWithBoxOutsideTheGridChangesNothing)
{
    const GridGeometry g = makeGeometry(10, 10, 0.1);
    DistanceField field(g, 0.3);
    field.compute([](const Index &i) { return i.x() == 5 && i.y() == 5; });
    const auto before = fieldOf(field);
    int calls = 0;
    field.update(
        [&](const Index &)
        {
            ++calls;
            return true;
        },
        Index(20, 20), Index(25, 30));
    EXPECT_EQ(calls, 0);
    expectSameField(field, before, "outside box");
}

TEST(DistanceField, InvalidArgumentsThrow)
{
    EXPECT_THROW(DistanceField(makeGeometry(4, 4, 0.1), 0.0), srm::InvalidArgument);
    EXPECT_THROW(DistanceField(makeGeometry(4, 4, 0.1), -1.0), srm::InvalidArgument);
    EXPECT_THROW(DistanceField(makeGeometry(4, 4, 0.1), std::nan("")), srm::InvalidArgument);
    EXPECT_THROW(DistanceField(makeGeometry(4, 4, 0.0), 1.0), srm::InvalidArgument);
    EXPECT_THROW(DistanceField(makeGeometry(-1, 4, 0.1), 1.0), srm::InvalidArgument);

    DistanceField field(makeGeometry(4, 3, 0.1), 1.0);
    try
    {
        field.distance(Index(4, 0));
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("(4, 0)"), std::string::npos) << e.what();
    }
    EXPECT_THROW(field.distanceSquaredCells(Index(0, -1)), srm::InvalidArgument);
    try
    {
        field.update([](const Index &) { return false; }, Index(2, 2), Index(1, 3));
        FAIL() << "no exception";
    }
    catch (const srm::InvalidArgument &e)
    {
        EXPECT_NE(std::string(e.what()).find("(2, 2)"), std::string::npos) << e.what();
    }
}

TEST(DistanceField, ZeroSizedGrid)
{
    DistanceField field(makeGeometry(0, 0, 0.1), 1.0);
    field.compute([](const Index &) { return true; });
    field.update([](const Index &) { return true; }, Index(0, 0), Index(1, 1));
    EXPECT_FALSE(field.distanceAt(Position(0.0, 0.0)).has_value());
}

TEST(DistanceField, ClearsEqualsComparingTheDistanceEvenAtTheBoundaries)
{
    std::mt19937 rng(777);
    for (int trial = 0; trial < 40; ++trial)
    {
        const int w = std::uniform_int_distribution<int>(1, 20)(rng);
        const int h = std::uniform_int_distribution<int>(1, 20)(rng);
        const double resolution = trial % 2 == 0 ? 0.05 : 0.1;
        const double maxDistance = trial % 4 == 0 ? std::numeric_limits<double>::infinity()
                                                  : std::uniform_real_distribution<double>(0.1, 1.5)(rng);
        Mask mask(makeGeometry(w, h, resolution));
        std::bernoulli_distribution obstacle(0.15);
        for (auto &c : mask.cells)
            c = obstacle(rng) ? 1 : 0;
        DistanceField field(mask.g, maxDistance);
        field.compute(std::cref(mask));
        // Radii: random ones, and every distance the field holds (the boundary cases), and 0, negative, huge.
        std::vector<double> radii{0.0, -1.0, 1e9, maxDistance, std::numeric_limits<double>::infinity()};
        for (int k = 0; k < 10; ++k)
            radii.push_back(std::uniform_real_distribution<double>(0.0, 1.6)(rng));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
            {
                const double d = field.distance(Index(x, y));
                radii.push_back(d);
                radii.push_back(std::nextafter(d, 0.0));
                radii.push_back(std::nextafter(d, 1e9));
            }
        for (const double r : radii)
            for (const bool positive : {false, true})
            {
                const DistanceField::ClearanceTest test = field.clearanceTest(r, positive);
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                    {
                        const double d = field.distance(Index(x, y));
                        ASSERT_EQ(field.clears(Index(x, y), test), d >= r && (!positive || d > 0.0))
                            << "trial " << trial << ", cell (" << x << ", " << y << "), distance " << d << ", radius "
                            << r << (positive ? ", positive" : "");
                    }
            }
    }
    EXPECT_THROW(DistanceField(makeGeometry(2, 2, 0.1), 1.0).clearanceTest(std::nan("")), srm::InvalidArgument);
}
