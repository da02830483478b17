// Shared fixtures of the optimization tests: the crafted corridor and partly scanned test maps.
#ifndef SRM_TESTS_OPTIMIZATION_TEST_MAPS_H
#define SRM_TESTS_OPTIMIZATION_TEST_MAPS_H

#include <cmath>
#include <memory>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "srm/OccupancyGrid.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridSetup.h"
#include "srm/planners/GridValidityChecker.h"

namespace ev = srm::evaluation;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using srm::GridGeometry;
using srm::Index;
using srm::OccupancyGrid;
using srm::Pose2D;
using srm::Position;
using srm::planners::GridMap;
using namespace srm::optimization;

namespace srm_test_fixtures
{
#ifdef NDEBUG
    /** \brief Release builds run the full workloads; Debug and sanitizer builds (tens of times slower) smaller ones
        with the same checks. */
    constexpr bool kOptimizedBuild = true;
#else
    constexpr bool kOptimizedBuild = false;
#endif

    struct QuietOmpl
    {
        QuietOmpl()
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }
    } quietOmpl;

    constexpr double kRadius = 0.2;

    /** \brief 16 m x 8 m at 0.05 m: a known corridor (y in [3.4, 4.6], x in [0.5, 15.5], free cells at the lower
        clamping bound, walls one cell thick at the upper one) whose walls have three 1 m openings onto unexplored
        space (unknown cells): north at x in [4, 5] and [11, 12], south at x in [7.5, 8.5]. The map border is a known
        wall. Known cells are at the clamping bounds, so all the information lies in the unknown space. */
    OccupancyGrid corridorWithOpenings()
    {
        GridGeometry g;
        g.resolution = 0.05;
        g.width = 320;
        g.height = 160;
        OccupancyGrid grid(g);
        const double freeL = srm::logOdds(grid.sensorModel().clampingMin);
        const double wallL = srm::logOdds(grid.sensorModel().clampingMax);
        auto in = [](double v, double lo, double hi) { return v > lo && v < hi; };
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x)
            {
                const Position c = g.cellCenter(Index(x, y));
                const bool border = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
                const bool corridor = in(c.x(), 0.5, 15.5) && in(c.y(), 3.4, 4.6);
                const bool northWall = in(c.y(), 4.6, 4.65) && in(c.x(), 0.45, 15.55);
                const bool southWall = in(c.y(), 3.35, 3.4) && in(c.x(), 0.45, 15.55);
                const bool endWall = (in(c.x(), 0.45, 0.5) || in(c.x(), 15.5, 15.55)) && in(c.y(), 3.35, 4.65);
                const bool opening =
                    (northWall && (in(c.x(), 4.0, 5.0) || in(c.x(), 11.0, 12.0))) || (southWall && in(c.x(), 7.5, 8.5));
                if (border || ((northWall || southWall || endWall) && !opening))
                    grid.setLogOdds(Index(x, y), wallL);
                else if (corridor)
                    grid.setLogOdds(Index(x, y), freeL);
            }
        return grid;
    }

    /** \brief The corridor's sensor: a full-circle lidar of 3.5 m range, like TurtleBot3's LDS-01. With a long range
        the union of the view cones through an opening, swept along the corridor, already covers most of the space
        behind it; with a short one, what lies beside an opening behind the wall is seen only from near it. */
    PathRewardOptions corridorRewardOptions()
    {
        PathRewardOptions o;
        o.rays.maxRange = 3.5;
        return o;
    }

    struct Scenario
    {
        OccupancyGrid grid;
        GridMap map;
        og::SimpleSetupPtr ss;
        PathRewardPtr reward;

        explicit Scenario(OccupancyGrid g, const PathRewardOptions &o = corridorRewardOptions())
          : grid(std::move(g))
          , map(GridMap::fromOccupancyGrid(grid))
          , ss(srm::planners::makeGridSetup(map, kRadius))
          , reward(std::make_shared<PathReward>(grid, o))
        {
        }

        const ob::SpaceInformationPtr &si() const
        {
            return ss->getSpaceInformation();
        }

        og::PathGeometric path(const std::vector<Position> &points) const
        {
            og::PathGeometric p(si());
            for (const Position &x : points)
                p.append(srm::planners::toState(si()->getStateSpace(), x).get());
            return p;
        }

        /** \brief Fine independent check (GridSetup.h): samples every 1 cm, brute force over obstacle cells. */
        std::size_t invalidSamples(const og::PathGeometric &p) const
        {
            return srm::planners::countInvalidPathSamples(
                p, map, kRadius, srm::planners::gridCheckerTolerance(map.geometry().resolution));
        }
    };

    /** \brief A sparse road-map-like path down the corridor: a zigzag of 8 via-points, ~6 % longer than the
        straight line. */
    std::vector<Position> corridorSparsePath()
    {
        std::vector<Position> p{Position(1.0, 4.0)};
        for (int i = 0; i < 8; ++i)
            p.emplace_back(2.5 + 1.5 * i, i % 2 == 0 ? 3.7 : 4.3);
        p.emplace_back(15.0, 4.0);
        return p;
    }

    /** \brief map1 after three scans along its south corridor. */
    OccupancyGrid scannedMap1()
    {
        const ev::RenderedMap rendered = ev::renderEmbeddedMap("map1", 0.05);
        const ev::World world(rendered.map);
        ev::LaserConfig config;
        config.rangeNoiseStdDev = 0.0;
        ev::Laser laser(config, 7);
        OccupancyGrid grid(rendered.map.geometry);
        for (const double x : {3.0, 7.5, 12.0})
            grid.integrateScan(laser.scan(world, Pose2D{x, 4.65, 0.0}));
        return grid;
    }
}  // namespace srm_test_fixtures
using namespace srm_test_fixtures;

#endif
