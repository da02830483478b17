/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/planners/GridValidityChecker.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "srm/Exceptions.h"
#include "srm/detail/Format.h"
#include "srm/MapIO.h"

namespace srm
{
    namespace planners
    {
        namespace
        {

            void checkGeometry(const GridGeometry &g, const char *who)
            {
                if (g.width <= 0 || g.height <= 0 || !(g.resolution > 0.0) || !std::isfinite(g.resolution) ||
                    !std::isfinite(g.origin.x()) || !std::isfinite(g.origin.y()))
                    throw InvalidArgument(std::string(who) + ": invalid grid geometry (" + std::to_string(g.width) +
                                          " x " + std::to_string(g.height) + " cells, resolution " + detail::formatNumber(g.resolution) +
                                          " m, origin (" + detail::formatNumber(g.origin.x()) + ", " + detail::formatNumber(g.origin.y()) + "))");
            }
        }  // namespace

        GridMap::GridMap(const GridGeometry &geometry, std::vector<std::uint8_t> obstacles, double maxDistance)
          : geometry_(geometry)
        {
            checkGeometry(geometry, "GridMap");
            if (obstacles.size() != geometry.cellCount())
                throw InvalidArgument("GridMap: " + std::to_string(obstacles.size()) +
                                      " obstacle flags for a grid of " + std::to_string(geometry.cellCount()) +
                                      " cells");
            if (!(maxDistance > 0.0))
                throw InvalidArgument("GridMap: maxDistance must be > 0, got " + detail::formatNumber(maxDistance));
            auto flags = std::make_shared<const std::vector<std::uint8_t>>(std::move(obstacles));
            auto field = std::make_shared<DistanceField>(geometry, maxDistance);
            const std::vector<std::uint8_t> &f = *flags;
            field->compute([&f, &geometry](const Index &c) { return f[geometry.linear(c)] != 0; });
            obstacles_ = std::move(flags);
            field_ = std::move(field);
        }

        GridMap GridMap::fromOccupancyGrid(const OccupancyGrid &grid, UnknownCells unknown, double maxDistance)
        {
            const GridGeometry &g = grid.geometry();
            std::vector<std::uint8_t> obstacles(g.cellCount(), 0);
            for (std::size_t i = 0; i < obstacles.size(); ++i)
            {
                const CellState s = grid.state(i);
                obstacles[i] =
                    (s == CellState::Occupied || (s == CellState::Unknown && unknown == UnknownCells::Obstacle)) ? 1
                                                                                                                 : 0;
            }
            return GridMap(g, std::move(obstacles), maxDistance);
        }

        GridMap GridMap::fromMapFile(const MapFile &map, double maxDistance)
        {
            const GridGeometry &g = map.geometry;
            checkGeometry(g, "GridMap::fromMapFile");
            if (map.data.size() != g.cellCount())
                throw InvalidArgument("GridMap::fromMapFile: " + std::to_string(map.data.size()) +
                                      " data values for a grid of " + std::to_string(g.cellCount()) + " cells");
            std::vector<std::uint8_t> obstacles(g.cellCount(), 0);
            for (std::size_t i = 0; i < obstacles.size(); ++i)
                obstacles[i] = map.state(g.fromLinear(i)) != CellState::Free ? 1 : 0;
            return GridMap(g, std::move(obstacles), maxDistance);
        }

        GridMap GridMap::view(const OccupancyGrid &grid, const DistanceField &field)
        {
            if (field.geometry() != grid.geometry())
                throw InvalidArgument(
                    "GridMap::view: the distance field's geometry (" + std::to_string(field.geometry().width) + " x " +
                    std::to_string(field.geometry().height) + " cells) differs from the grid's (" +
                    std::to_string(grid.geometry().width) + " x " + std::to_string(grid.geometry().height) + " cells)");
            checkGeometry(grid.geometry(), "GridMap::view");
            GridMap m;
            m.geometry_ = grid.geometry();
            m.grid_ = &grid;
            m.field_ = std::shared_ptr<const DistanceField>(&field, [](const DistanceField *) {});
            return m;
        }

        PlanarSpaceType planarSpaceType(const ompl::base::StateSpace &space)
        {
            if (space.getType() == ompl::base::STATE_SPACE_SE2)
                return PlanarSpaceType::SE2;
            if (space.getType() == ompl::base::STATE_SPACE_REAL_VECTOR)
            {
                if (space.getDimension() < 2)
                    throw InvalidArgument("planarSpaceType: real vector space '" + space.getName() +
                                          "' has dimension " + std::to_string(space.getDimension()) +
                                          ", need at least 2");
                return PlanarSpaceType::RealVector;
            }
            throw InvalidArgument("planarSpaceType: state space '" + space.getName() + "' (type " +
                                  std::to_string(space.getType()) +
                                  ") is neither a RealVectorStateSpace nor an SE2StateSpace");
        }

        GridValidityChecker::GridValidityChecker(const ompl::base::SpaceInformationPtr &si, GridMap map,
                                                 double robotRadius)
          : ompl::base::StateValidityChecker(si)
          , map_(std::move(map))
          , radius_(robotRadius)
          , type_(planarSpaceType(*si->getStateSpace()))
        {
            if (!(robotRadius >= 0.0) || !std::isfinite(robotRadius))
                throw InvalidArgument("GridValidityChecker: robot radius must be finite and >= 0, got " +
                                      detail::formatNumber(robotRadius));
            if (map_.distanceField().maxDistance() < robotRadius)
                throw InvalidArgument("GridValidityChecker: the distance field is truncated at " +
                                      detail::formatNumber(map_.distanceField().maxDistance()) + " m, below the robot radius " +
                                      detail::formatNumber(robotRadius) + " m");
            specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::APPROXIMATE;
            specs_.hasValidDirectionComputation = false;
            // The threshold of isCellValidUnchecked(), found with distance()'s own arithmetic so that both agree.
            const double res = map_.geometry().resolution;
            const double cells = robotRadius / res;
            auto d = static_cast<std::int64_t>(std::max(0.0, std::floor(cells * cells) - 2.0));
            while (!(std::min(std::sqrt(static_cast<double>(d)) * res, map_.distanceField().maxDistance()) >= robotRadius))
                ++d;
            minSquaredCells_ = d;
        }

        bool GridValidityChecker::isValidPosition(const Position &position) const
        {
            const auto cell = map_.geometry().worldToCell(position);
            return cell && isCellValid(*cell);
        }

        double GridValidityChecker::clearanceAt(const Position &position) const
        {
            const auto cell = map_.geometry().worldToCell(position);
            if (!cell || map_.isObstacle(*cell))
                return -radius_;
            return map_.distance(*cell) - radius_;
        }

        bool GridValidityChecker::isValid(const ompl::base::State *state) const
        {
            return isValidPosition(position(state));
        }

        bool GridValidityChecker::isValid(const ompl::base::State *state, double &dist) const
        {
            const auto cell = map_.geometry().worldToCell(position(state));
            if (!cell || map_.isObstacle(*cell))
            {
                dist = -radius_;
                return false;
            }
            const double d = map_.distance(*cell);
            dist = d - radius_;
            return d >= radius_;
        }

        double GridValidityChecker::clearance(const ompl::base::State *state) const
        {
            return clearanceAt(position(state));
        }
    }  // namespace planners
}  // namespace srm
