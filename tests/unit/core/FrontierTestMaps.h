/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Shared fixtures of the frontier detector tests: grids drawn as text, cluster sets to compare the detectors by,
// and brute-force references written independently of the detectors (the frontier cells the rays reach, the
// connected sets of frontier cells).

#ifndef SRM_TESTS_FRONTIER_TEST_MAPS_H
#define SRM_TESTS_FRONTIER_TEST_MAPS_H

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

using srm::CellState;
using srm::Connectivity;
using srm::createFrontierDetector;
using srm::FrontierCluster;
using srm::FrontierDetector;
using srm::FrontierMethod;
using srm::FrontierOptions;
using srm::FrontierResult;
using srm::GridGeometry;
using srm::Index;
using srm::LaserScan;
using srm::NaiveFrontierDetector;
using srm::OccupancyGrid;
using srm::Position;
using srm::ReopenPolicy;
using srm::RoadMap;
using srm::SrmFrontierDetector;
using srm::WavefrontFrontierDetector;

namespace srm_test_fixtures
{
    using CellSet = std::vector<std::size_t>;  // sorted linear indices
    using ClusterSets = std::vector<CellSet>;  // sorted

    template <class E, class F>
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

    void setState(OccupancyGrid &grid, const Index &c, CellState s)
    {
        const double p = s == CellState::Free ? 0.2 : (s == CellState::Occupied ? 0.9 : 0.5);
        grid.setLogOdds(c, srm::logOdds(p));
        ASSERT_EQ(grid.state(c), s);
    }

    /** A grid drawn as text, top row first: '.' free, '#' occupied, '?' unknown, a letter a free cell whose centre
        is remembered under that letter (vertices, robot). */
    struct Drawn
    {
        OccupancyGrid grid;
        std::map<char, Position> marks;
    };

    Drawn draw(const std::vector<std::string> &rows, double resolution = 0.1)
    {
        GridGeometry g;
        g.resolution = resolution;
        g.height = static_cast<int>(rows.size());
        g.width = static_cast<int>(rows.front().size());
        Drawn d{OccupancyGrid(g), {}};
        for (int r = 0; r < g.height; ++r)
        {
            EXPECT_EQ(static_cast<int>(rows[static_cast<std::size_t>(r)].size()), g.width);
            for (int x = 0; x < g.width; ++x)
            {
                const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
                const Index c(x, g.height - 1 - r);
                if (ch == '#')
                    setState(d.grid, c, CellState::Occupied);
                else if (ch == '?')
                    continue;
                else
                {
                    setState(d.grid, c, CellState::Free);
                    if (ch != '.')
                        d.marks[ch] = g.cellCenter(c);
                }
            }
        }
        return d;
    }

    /** Cells given as (x, y) pairs, as a sorted set of linear indices. */
    CellSet cellSet(const GridGeometry &g, const std::vector<std::pair<int, int>> &cells)
    {
        CellSet s;
        for (const auto &c : cells)
            s.push_back(g.linear(Index(c.first, c.second)));
        std::sort(s.begin(), s.end());
        return s;
    }

    ClusterSets clusterSets(const FrontierResult &r, const GridGeometry &g)
    {
        ClusterSets out;
        for (const FrontierCluster &c : r.clusters)
        {
            CellSet s;
            for (const Index &i : c.cells)
                s.push_back(g.linear(i));
            std::sort(s.begin(), s.end());
            EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end()) << "a cell twice in a cluster";
            out.push_back(s);
        }
        std::sort(out.begin(), out.end());
        return out;
    }

    ClusterSets sorted(ClusterSets s)
    {
        for (auto &c : s)
            std::sort(c.begin(), c.end());
        std::sort(s.begin(), s.end());
        return s;
    }

    FrontierOptions craftedOptions()
    {
        FrontierOptions o;
        o.minClusterSize = 1;
        o.scopeRadius = 2.0;
        return o;
    }

    RoadMap roadMapAt(const std::vector<Position> &points)
    {
        RoadMap m;
        for (const Position &p : points)
            m.addVertex(p);
        return m;
    }

    /** Run a fresh detector of \a method on a copy of \a roadMap. */
    FrontierResult run(FrontierMethod method, const OccupancyGrid &grid, RoadMap roadMap, const Position &robot,
                       const FrontierOptions &options)
    {
        auto d = createFrontierDetector(method, options);
        return d->detect(grid, roadMap, robot);
    }

    // ----------------------------------------------------------------------------------------- brute force

    /** Distinct frontier cells reached by the rays of the documented ray model (written independently of the
        detector): ray k at angle 2 pi k / N, from p to p + scope (cos, sin), stopping before the first cell that
        is not Free; nothing for a vertex outside the grid or in a cell that is not Free. */
    CellSet bruteVisibleFrontier(const OccupancyGrid &grid, const Position &p, const FrontierOptions &o,
                                 const std::vector<char> *frontierMap = nullptr)
    {
        const GridGeometry &g = grid.geometry();
        CellSet cells;
        const auto start = g.worldToCell(p);
        if (!start || grid.state(*start) != CellState::Free)
            return cells;
        const int n = SrmFrontierDetector::rayCount(o, g.resolution);
        for (int k = 0; k < n; ++k)
        {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            const Position d(std::cos(a), std::sin(a));
            srm::traverseSegment(
                g, p, p + o.scopeRadius * d,
                [&](const Index &c, double, double)
                {
                    if (grid.state(c) != CellState::Free)
                        return false;
                    const std::size_t i = g.linear(c);
                    if (frontierMap != nullptr ? (*frontierMap)[i] != 0 : grid.isFrontier(c, o.frontierConnectivity))
                        cells.push_back(i);
                    return true;
                });
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        return cells;
    }

    /** Every connected set of frontier cells of the grid (any size). */
    ClusterSets bruteClusters(const OccupancyGrid &grid, const FrontierOptions &o)
    {
        const GridGeometry &g = grid.geometry();
        std::vector<int> label(g.cellCount(), -1);
        ClusterSets out;
        const int n = o.clusterConnectivity == Connectivity::Four ? 4 : 8;
        const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
        for (std::size_t i = 0; i < g.cellCount(); ++i)
        {
            if (label[i] >= 0 || !grid.isFrontier(g.fromLinear(i), o.frontierConnectivity))
                continue;
            CellSet cells{i};
            label[i] = static_cast<int>(out.size());
            for (std::size_t h = 0; h < cells.size(); ++h)
            {
                const Index c = g.fromLinear(cells[h]);
                for (int k = 0; k < n; ++k)
                {
                    const Index nb(c.x() + dx[k], c.y() + dy[k]);
                    if (!g.contains(nb) || label[g.linear(nb)] >= 0 || !grid.isFrontier(nb, o.frontierConnectivity))
                        continue;
                    label[g.linear(nb)] = label[i];
                    cells.push_back(g.linear(nb));
                }
            }
            out.push_back(cells);
        }
        return sorted(out);
    }

    ClusterSets atLeast(const ClusterSets &s, std::size_t minSize)
    {
        ClusterSets out;
        for (const auto &c : s)
            if (c.size() >= minSize)
                out.push_back(c);
        return out;
    }
}  // namespace srm_test_fixtures
using namespace srm_test_fixtures;

#endif
