// A small fully known map for the tests of the exploration loop's parts (planner backends, planning context, path
// follower): a 4 m x 3 m room with an inner wall that has a door.
#ifndef SRM_TESTS_EXPLORATION_TEST_MAPS_H
#define SRM_TESTS_EXPLORATION_TEST_MAPS_H

#include <cmath>
#include <cstdint>
#include <vector>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "srm/DistanceField.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/evaluation/PlanningContext.h"
#include "srm/planners/GridSetup.h"

namespace srm::test
{
    /** \brief 4 m x 3 m at 0.05 m, origin (0, 0): border walls, an inner wall at x in [2.0, 2.05) with a door at
        y in [1.2, 1.8) (closed when \a door is false). Everything known. */
    inline MapFile roomWithDoor(bool door = true)
    {
        MapFile m;
        m.geometry.resolution = 0.05;
        m.geometry.origin = Position(0.0, 0.0);
        m.geometry.width = 80;
        m.geometry.height = 60;
        m.data.assign(m.geometry.cellCount(), 0);
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x)
            {
                const bool border = x == 0 || y == 0 || x == 79 || y == 59;
                const bool wall = x == 40 && !(door && y >= 24 && y < 36);
                m.data[m.geometry.linear(Index(x, y))] = border || wall ? std::int8_t{100} : std::int8_t{0};
            }
        return m;
    }

    /** \brief A known map with its distance field and a planning context (0.2 m planning
        clearance, 0.12 m execution), as the exploration loop builds them. */
    struct KnownMap
    {
        explicit KnownMap(const MapFile &map = roomWithDoor(), std::uint_fast32_t seed = 7)
          : truth(map)
          , grid(OccupancyGrid::fromMap(map))
          , field(map.geometry, 1.0)
          , context((field.compute([this](const Index &c) { return grid.state(c) == CellState::Occupied; }), grid),
                    field, 0.2, 0.12, seed)
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        }

        /** \brief Samples of \a path (every 1 cm) where the planning disc overlaps a wall, checked by brute force
            (planners::countInvalidPathSamples()). */
        std::size_t invalidSamples(const std::vector<Position> &path) const
        {
            ompl::geometric::PathGeometric p(context.planSetup()->getSpaceInformation());
            for (const Position &x : path)
                p.append(planners::toState(context.planSetup()->getStateSpace(), x).get());
            return planners::countInvalidPathSamples(p, truth, context.planRadius(),
                                                     planners::gridCheckerTolerance(truth.geometry.resolution));
        }

        MapFile truth;
        OccupancyGrid grid;
        DistanceField field;
        evaluation::PlanningContext context;
    };
}  // namespace srm::test

#endif
