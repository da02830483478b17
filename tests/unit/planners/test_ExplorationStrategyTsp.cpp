// Unit tests of the room ordering of srm::planners (ExplorationStrategy.h): tspOrder() against brute force and
// nearest neighbour on Euclidean, random symmetric and metric instances, and tourLength().

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "srm/planners/ExplorationStrategy.h"

using srm::Position;

namespace sp = srm::planners;

namespace
{
    using Matrix = std::vector<std::vector<double>>;

    std::function<double(std::size_t, std::size_t)> fromMatrix(const Matrix &m)
    {
        return [&m](std::size_t a, std::size_t b) { return m[a][b]; };
    }

    double pathLength(const Matrix &m, const std::vector<std::size_t> &order)
    {
        double sum = 0.0;
        for (std::size_t i = 1; i < order.size(); ++i)
            sum += m[order[i - 1]][order[i]];
        return sum;
    }

    // Shortest open path from node 0 over all nodes, by enumerating the permutations of 1..n-1.
    double bruteForce(const Matrix &m)
    {
        std::vector<std::size_t> rest(m.size() - 1);
        std::iota(rest.begin(), rest.end(), std::size_t{1});
        double best = std::numeric_limits<double>::infinity();
        do
        {
            std::vector<std::size_t> order{0};
            order.insert(order.end(), rest.begin(), rest.end());
            best = std::min(best, pathLength(m, order));
        } while (std::next_permutation(rest.begin(), rest.end()));
        return best;
    }

    // Nearest neighbour from node 0 alone (ties: the smaller index).
    std::vector<std::size_t> nearestNeighbour(const Matrix &m)
    {
        const std::size_t n = m.size();
        std::vector<std::size_t> order{0};
        std::vector<bool> used(n, false);
        used[0] = true;
        while (order.size() < n)
        {
            std::size_t next = n;
            for (std::size_t j = 1; j < n; ++j)
                if (!used[j] && (next == n || m[order.back()][j] < m[order.back()][next]))
                    next = j;
            used[next] = true;
            order.push_back(next);
        }
        return order;
    }

    Matrix euclideanInstance(std::size_t n, std::mt19937 &rng)
    {
        std::uniform_real_distribution<double> u(0.0, 20.0);
        std::vector<Position> p;
        for (std::size_t i = 0; i < n; ++i)
            p.emplace_back(u(rng), u(rng));
        Matrix m(n, std::vector<double>(n, 0.0));
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                m[i][j] = (p[i] - p[j]).norm();
        return m;
    }

    // Symmetric, not necessarily metric (road-map distances through doors need not look like straight lines).
    Matrix randomSymmetricInstance(std::size_t n, std::mt19937 &rng)
    {
        std::uniform_real_distribution<double> u(0.5, 10.0);
        Matrix m(n, std::vector<double>(n, 0.0));
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = i + 1; j < n; ++j)
                m[i][j] = m[j][i] = u(rng);
        return m;
    }

    // Random symmetric weights closed under shortest paths (Floyd-Warshall): metric like road-map distances, but not
    // Euclidean.
    Matrix shortestPathInstance(std::size_t n, std::mt19937 &rng)
    {
        Matrix m = randomSymmetricInstance(n, rng);
        for (std::size_t k = 0; k < n; ++k)
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j)
                    m[i][j] = std::min(m[i][j], m[i][k] + m[k][j]);
        return m;
    }

    void expectPermutationFromZero(const std::vector<std::size_t> &order, std::size_t n)
    {
        ASSERT_EQ(order.size(), n);
        if (n == 0)
            return;
        EXPECT_EQ(order.front(), 0u);
        std::vector<std::size_t> sorted = order;
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 0; i < n; ++i)
            EXPECT_EQ(sorted[i], i) << "not a permutation of 0.." << n - 1;
    }
}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// tspOrder / tourLength

TEST(ExplorationStrategyTsp, TrivialSizes)
{
    EXPECT_TRUE(sp::tspOrder(0, [](std::size_t, std::size_t) { return 1.0; }).empty());
    EXPECT_EQ(sp::tspOrder(1, [](std::size_t, std::size_t) { return 1.0; }), (std::vector<std::size_t>{0}));
    EXPECT_EQ(sp::tspOrder(2, [](std::size_t a, std::size_t b) { return a == b ? 0.0 : 3.0; }),
              (std::vector<std::size_t>{0, 1}));
}

TEST(ExplorationStrategyTsp, ExactForThreeNodes)
{
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial)
    {
        const Matrix m = trial % 2 ? euclideanInstance(3, rng) : randomSymmetricInstance(3, rng);
        const auto order = sp::tspOrder(3, fromMatrix(m));
        expectPermutationFromZero(order, 3);
        EXPECT_NEAR(pathLength(m, order), bruteForce(m), 1e-12) << "trial " << trial;
    }
}

TEST(ExplorationStrategyTsp, EuclideanInstancesCloseToBruteForce)
{
    std::mt19937 rng(12345);
    double ratioSum = 0.0, worst = 1.0;
    int count = 0;
    for (std::size_t n = 1; n <= 8; ++n)
        for (int trial = 0; trial < 40; ++trial)
        {
            const Matrix m = euclideanInstance(n, rng);
            const auto order = sp::tspOrder(n, fromMatrix(m));
            expectPermutationFromZero(order, n);
            if (n < 2)
                continue;
            const double optimum = bruteForce(m);
            const double length = pathLength(m, order);
            ASSERT_GE(length, optimum - 1e-9);
            const double ratio = optimum > 0.0 ? length / optimum : 1.0;
            EXPECT_LE(ratio, 1.3) << "n = " << n << ", trial " << trial << ": " << length << " vs optimum " << optimum;
            if (n <= 3)
            {
                EXPECT_NEAR(length, optimum, 1e-9) << "n = " << n << " must be exact";
            }
            ratioSum += ratio;
            worst = std::max(worst, ratio);
            ++count;
        }
    EXPECT_LE(ratioSum / count, 1.03) << "mean ratio to the optimum, worst " << worst;
}

TEST(ExplorationStrategyTsp, MetricSymmetricInstancesWithinFactorOfBruteForce)
{
    std::mt19937 rng(99);
    double ratioSum = 0.0;
    int count = 0;
    for (std::size_t n = 2; n <= 8; ++n)
        for (int trial = 0; trial < 40; ++trial)
        {
            const Matrix m = shortestPathInstance(n, rng);
            const auto order = sp::tspOrder(n, fromMatrix(m));
            expectPermutationFromZero(order, n);
            const double optimum = bruteForce(m);
            const double length = pathLength(m, order);
            ASSERT_GE(length, optimum - 1e-9);
            EXPECT_LE(length, 1.5 * optimum) << "n = " << n << ", trial " << trial;
            ratioSum += length / optimum;
            ++count;
        }
    EXPECT_LE(ratioSum / count, 1.05) << "mean ratio to the optimum";
}

TEST(ExplorationStrategyTsp, TwoOptNeverLongerThanNearestNeighbourAndIsTwoOptLocalOptimum)
{
    std::mt19937 rng(2024);
    int strictlyBetter = 0;
    for (std::size_t n = 2; n <= 12; ++n)
        for (int trial = 0; trial < 30; ++trial)
        {
            const Matrix m = trial % 2 ? euclideanInstance(n, rng) : randomSymmetricInstance(n, rng);
            const auto order = sp::tspOrder(n, fromMatrix(m));
            expectPermutationFromZero(order, n);
            const auto nn = nearestNeighbour(m);
            const double length = pathLength(m, order);
            EXPECT_LE(length, pathLength(m, nn) + 1e-9) << "n = " << n << ", trial " << trial;
            if (length < pathLength(m, nn) - 1e-9)
                ++strictlyBetter;
            // No segment reversal (keeping node 0 first) shortens the result any more.
            for (std::size_t i = 1; i + 1 < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j)
                {
                    auto reversed = order;
                    std::reverse(reversed.begin() + static_cast<std::ptrdiff_t>(i),
                                 reversed.begin() + static_cast<std::ptrdiff_t>(j) + 1);
                    EXPECT_GE(pathLength(m, reversed), length - 1e-9)
                        << "n = " << n << ", trial " << trial << ": reversing [" << i << ", " << j << "] shortens";
                }
        }
    // The 2-opt phase does something on such instances (otherwise this test would not test it).
    EXPECT_GT(strictlyBetter, 10);
}

TEST(ExplorationStrategyTsp, TourLength)
{
    const Matrix m{{0, 1, 4, 9}, {1, 0, 2, 5}, {4, 2, 0, 3}, {9, 5, 3, 0}};
    EXPECT_DOUBLE_EQ(sp::tourLength({0, 1, 2, 3}, fromMatrix(m)), 6.0);
    EXPECT_DOUBLE_EQ(sp::tourLength({0, 3, 1, 2}, fromMatrix(m)), 16.0);
    EXPECT_DOUBLE_EQ(sp::tourLength({2}, fromMatrix(m)), 0.0);
    EXPECT_DOUBLE_EQ(sp::tourLength({}, fromMatrix(m)), 0.0);
    // Open path: no return to the first node.
    EXPECT_DOUBLE_EQ(sp::tourLength({0, 1}, fromMatrix(m)), 1.0);
}
