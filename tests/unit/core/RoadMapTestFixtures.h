/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// Shared fixtures of the srm::RoadMap tests (test_RoadMap*.cpp): checkers, lattices, a two-room test world on a grid,
// exact comparison of road maps.

#ifndef SRM_TESTS_ROAD_MAP_TEST_FIXTURES_H
#define SRM_TESTS_ROAD_MAP_TEST_FIXTURES_H

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/OccupancyGrid.h"
#include "srm/RayTracing.h"
#include "srm/RoadMap.h"

using srm::CellState;
using srm::DistanceField;
using srm::EdgeValidity;
using srm::GridGeometry;
using srm::GrowthStats;
using srm::Index;
using srm::LaserScan;
using srm::OccupancyGrid;
using srm::PlaceType;
using srm::Position;
using srm::RoadMap;
using srm::RoadMapParams;
using srm::RoadMapPath;
using srm::SegmentChecker;

namespace
{
    /** Expect \a f to throw E with a message containing every one of \a parts. */
    template <class E, class F>
    inline void expectThrowContaining(F &&f, const std::vector<std::string> &parts)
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

    /** Random geometric graph: n points uniform on [0, size]^2, edges between points within radius. With
        randomCosts, every other edge costs up to twice its length (A* stays admissible). */
    inline RoadMap randomGeometricGraph(std::mt19937 &gen, int n, double size, double radius, bool randomCosts,
                                 double costScale = 1.0)
    {
        std::uniform_real_distribution<double> coord(0.0, size), unit(0.0, 1.0);
        RoadMap map;
        for (int i = 0; i < n; ++i)
            map.addVertex(Position(coord(gen), coord(gen)));
        for (std::size_t u = 0; u < map.vertexCount(); ++u)
            for (std::size_t v = u + 1; v < map.vertexCount(); ++v)
            {
                const double d = (map.vertex(u).position - map.vertex(v).position).norm();
                if (d > radius)
                    continue;
                double cost = d * costScale;
                if (randomCosts && (u + v) % 2 == 0)
                    cost *= 1.0 + unit(gen);
                map.addEdge(u, v, EdgeValidity::Unchecked, cost);
            }
        return map;
    }

    /** Exact equality of two road maps: vertices, attributes, edges. */
    inline void expectSameRoadMap(const RoadMap &a, const RoadMap &b)
    {
        ASSERT_EQ(a.vertexCount(), b.vertexCount());
        for (std::size_t v = 0; v < a.vertexCount(); ++v)
        {
            const auto &x = a.vertex(v), &y = b.vertex(v);
            EXPECT_EQ(x.position.x(), y.position.x()) << v;
            EXPECT_EQ(x.position.y(), y.position.y()) << v;
            EXPECT_EQ(x.label, y.label) << v;
            EXPECT_EQ(x.roomId, y.roomId) << v;
            EXPECT_EQ(x.informationGain, y.informationGain) << v;
            EXPECT_EQ(x.open, y.open) << v;
        }
        ASSERT_EQ(a.edges(), b.edges());
        for (const auto &[u, v] : a.edges())
        {
            const auto *x = a.edge(u, v), *y = b.edge(u, v);
            ASSERT_NE(y, nullptr);
            EXPECT_EQ(x->length, y->length);
            EXPECT_EQ(x->cost, y->cost);
            EXPECT_EQ(x->validity, y->validity);
        }
    }
}  // namespace

#endif  // SRM_TESTS_ROAD_MAP_TEST_FIXTURES_H
