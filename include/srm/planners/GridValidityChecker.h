/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_GRID_VALIDITY_CHECKER_H
#define SRM_PLANNERS_GRID_VALIDITY_CHECKER_H

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/ClassForward.h>

#include "srm/DistanceField.h"
#include "srm/GridGeometry.h"
#include "srm/OccupancyGrid.h"
#include "srm/Types.h"

namespace srm
{
    struct MapFile;

    namespace planners
    {
        /** \brief How a map treats its Unknown cells. */
        enum class UnknownCells : std::uint8_t
        {
            Free,     ///< optimistic: exploration planning on a partial map (the default)
            Obstacle  ///< conservative: planning on a known map, where unknown means "not part of the free space"
        };

        /** \brief The map both validity checkers share: a grid geometry, which cells are obstacles, and the exact
            Euclidean distance transform of the obstacle cells (cell centre to nearest obstacle cell centre [m]).

            Space outside the grid is not an obstacle of the distance field, but a state whose reference point
            lies outside the grid is invalid for the checkers (the map is all they know).

            Two kinds of map:
            - a snapshot (fromOccupancyGrid(), fromMapFile(), or the constructor from obstacle flags) owns its
              obstacle flags and distance field;
            - a view (view()) reads a live OccupancyGrid and the DistanceField the caller keeps up to date with
              it, so that planning sees every scan without a copy. Both must outlive the map.

            Copies are cheap and share the (immutable) data. */
        class GridMap
        {
        public:
            /** \brief A map from explicit obstacle flags (row-major, as GridGeometry::linear(); non-zero = obstacle).
                \param maxDistance truncation of the distance field [m], > 0 (infinite: exact everywhere)
                @throw InvalidArgument when the geometry is empty or invalid, obstacles.size() differs from the
                cell count, or maxDistance is not positive. */
            GridMap(const GridGeometry &geometry, std::vector<std::uint8_t> obstacles,
                    double maxDistance = std::numeric_limits<double>::infinity());

            /** \brief Snapshot of an occupancy grid: Occupied cells are obstacles, Unknown cells as \a unknown says.
                @throw InvalidArgument as the constructor. */
            static GridMap fromOccupancyGrid(const OccupancyGrid &grid, UnknownCells unknown = UnknownCells::Free,
                                             double maxDistance = std::numeric_limits<double>::infinity());

            /** \brief Ground truth from a map file, for planning on a known map: Occupied and Unknown cells (by
                MapFile::state()) are obstacles. @throw InvalidArgument as the constructor, or when map.data does
                not match its geometry. */
            static GridMap fromMapFile(const MapFile &map,
                                       double maxDistance = std::numeric_limits<double>::infinity());

            /** \brief View of a live occupancy grid and its distance field, which must be the field of the grid's
                Occupied cells (Unknown cells are free, as the field does not count them). Nothing is copied: \a grid
                and \a field must outlive the map (and every checker holding it), and the caller updates the field
                after every scan (DistanceField::update() with ScanUpdate's obstacle box).
                @throw InvalidArgument when the field's geometry differs from the grid's. */
            static GridMap view(const OccupancyGrid &grid, const DistanceField &field);

            /** \brief Placement of the grid. */
            const GridGeometry &geometry() const
            {
                return geometry_;
            }

            /** \brief True when \a cell (inside the grid) is an obstacle. */
            bool isObstacle(const Index &cell) const
            {
                if (grid_ != nullptr)
                    return grid_->state(cell) == CellState::Occupied;
                return (*obstacles_)[geometry_.linear(cell)] != 0;
            }

            /** \brief Distance from the centre of \a cell (inside the grid) to the centre of the nearest obstacle
                cell [m]: 0 on an obstacle, the field's maxDistance() when none is within it. */
            double distance(const Index &cell) const
            {
                return field_->distance(cell);
            }

            /** \brief The distance field of the obstacle cells. */
            const DistanceField &distanceField() const
            {
                return *field_;
            }

            /** \brief True for a view of a live grid (view()), false for a snapshot. */
            bool isView() const
            {
                return grid_ != nullptr;
            }

        private:
            GridMap() = default;

            GridGeometry geometry_;
            /** \brief Obstacle flags of a snapshot; null for a view. */
            std::shared_ptr<const std::vector<std::uint8_t>> obstacles_;
            /** \brief The grid of a view; null for a snapshot. */
            const OccupancyGrid *grid_{nullptr};
            /** \brief Owned by a snapshot, not owned (no-op deleter) by a view. */
            std::shared_ptr<const DistanceField> field_;
        };

        /** \brief The planar state spaces the grid tools read positions from. */
        enum class PlanarSpaceType : std::uint8_t
        {
            RealVector,  ///< ompl::base::RealVectorStateSpace of dimension >= 2: x = values[0], y = values[1]
            SE2          ///< ompl::base::SE2StateSpace: getX(), getY() (yaw ignored by the disc checks)
        };

        /** \brief Which planar space \a space is.
            @throw InvalidArgument for any other space, or a real vector space of dimension < 2. */
        PlanarSpaceType planarSpaceType(const ompl::base::StateSpace &space);

        /** \brief Position (x, y) [m] of a state of a planar space of type \a type. */
        inline Position planarPosition(const ompl::base::State *state, PlanarSpaceType type)
        {
            if (type == PlanarSpaceType::SE2)
            {
                const auto *s = state->as<ompl::base::SE2StateSpace::StateType>();
                return Position(s->getX(), s->getY());
            }
            const auto *s = state->as<ompl::base::RealVectorStateSpace::StateType>();
            return Position(s->values[0], s->values[1]);
        }

        OMPL_CLASS_FORWARD(GridValidityChecker);

        /** \brief State validity checker of a disc robot of radius r on a GridMap, by its distance field.

            @par Short description
            A state is valid when its position lies inside the grid, its cell is not an obstacle, and the cell's
            distance to the nearest obstacle cell (centre to centre) is at least r. clearance() is that distance
            minus r [m]: positive (or 0) when valid, -r inside an obstacle cell (no penetration depth).

            The test is discretised to cells: every position of a cell gets the same answer, which differs from
            the exact disc-versus-cells test only for a clearance smaller than one cell diagonal, and a position
            accepted here is at least r - (cell diagonal) / 2 from every obstacle cell centre. Hence
            clearanceComputationType is APPROXIMATE. Works with RealVectorStateSpace (dimension >= 2, first two
            coordinates) and SE2StateSpace (yaw ignored). Thread-safe for a snapshot map; for a view, as
            thread-safe as the grid it reads. */
        class GridValidityChecker : public ompl::base::StateValidityChecker
        {
        public:
            using ompl::base::StateValidityChecker::clearance;
            using ompl::base::StateValidityChecker::isValid;

            /** \brief A checker of the disc of radius \a robotRadius [m] on \a map.
                @throw InvalidArgument when the radius is negative or not finite, the map's distance field is
                truncated below the radius (every state would look close to an obstacle), or the space is not
                planar (planarSpaceType()). */
            GridValidityChecker(const ompl::base::SpaceInformationPtr &si, GridMap map, double robotRadius);

            /** \brief Inside the grid, not on an obstacle cell and clearance() >= 0. */
            bool isValid(const ompl::base::State *state) const override;

            /** \brief isValid() and clearance() in one look-up. */
            bool isValid(const ompl::base::State *state, double &dist) const override;

            /** \brief Distance of the state's cell to the nearest obstacle cell minus the robot radius [m]; -r
                inside an obstacle cell or outside the grid. Truncated at the field's maxDistance() - r. */
            double clearance(const ompl::base::State *state) const override;

            /** \brief isValid() of a position [m]. */
            bool isValidPosition(const Position &position) const;

            /** \brief clearance() of a position [m]. */
            double clearanceAt(const Position &position) const;

            /** \brief The test applied to each cell (inside the grid): not an obstacle and distance >= radius. */
            bool isCellValid(const Index &cell) const
            {
                return !map_.isObstacle(cell) && map_.distance(cell) >= radius_;
            }

            /** \brief isCellValid() without the bounds check and the square root (the same answer), for inner loops such
                as GridMotionValidator's traversal: \a cell must be inside the grid. */
            bool isCellValidUnchecked(const Index &cell) const
            {
                if (map_.isObstacle(cell))
                    return false;
                const std::int64_t d = map_.distanceField().distanceSquaredCellsUnchecked(cell);
                return d == DistanceField::kBeyond || d >= minSquaredCells_;
            }

            /** \brief Position of a state of this checker's space [m]. */
            Position position(const ompl::base::State *state) const
            {
                return planarPosition(state, type_);
            }

            /** \brief The map. */
            const GridMap &map() const
            {
                return map_;
            }

            /** \brief The robot radius [m]. */
            double robotRadius() const
            {
                return radius_;
            }

            /** \brief The type of the space states are read from. */
            PlanarSpaceType spaceType() const
            {
                return type_;
            }

        private:
            GridMap map_;
            double radius_;
            PlanarSpaceType type_;
            /** \brief The smallest squared cell distance d with min(sqrt(d) * resolution, maxDistance) >= radius_. */
            std::int64_t minSquaredCells_{0};
        };
    }  // namespace planners
}  // namespace srm

#endif
