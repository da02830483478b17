/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_FOOTPRINT_VALIDITY_CHECKER_H
#define SRM_PLANNERS_FOOTPRINT_VALIDITY_CHECKER_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/util/ClassForward.h>

#include "srm/Types.h"
#include "srm/planners/GridValidityChecker.h"

namespace srm
{
    namespace planners
    {
        /** \brief The robot's shape in its own frame (x forward, y left, origin at the reference point the states
            place) [m]. */
        class Footprint
        {
        public:
            /** \brief Kind of shape. */
            enum class Kind : std::uint8_t
            {
                Disc,       ///< a disc centred on the reference point (an fcl::Cylinder)
                Rectangle,  ///< an axis-aligned rectangle in the robot frame (an fcl::Box)
                Polygon     ///< a convex polygon (an extruded fcl::Convex)
            };

            /** \brief A disc of radius \a radius [m] centred on the reference point.
                @throw InvalidArgument when the radius is not positive and finite. */
            static Footprint disc(double radius);

            /** \brief A rectangle of \a length along x and \a width along y [m], centred at \a center of the robot
                frame [m]. @throw InvalidArgument when a side is not positive and finite, or the centre not finite. */
            static Footprint rectangle(double length, double width, const Position &center = Position(0.0, 0.0));

            /** \brief A convex polygon, vertices in either orientation (stored counter-clockwise).
                @throw InvalidArgument when there are fewer than 3 vertices, a vertex is not finite, or the polygon is
                not strictly convex (collinear or repeated vertices, reflex corners, self-intersection). */
            static Footprint polygon(std::vector<Position> vertices);

            /** \brief The kind of shape. */
            Kind kind() const
            {
                return kind_;
            }
            /** \brief Radius of a disc [m]; 0 for the other kinds. */
            double radius() const
            {
                return radius_;
            }
            /** \brief Corners counter-clockwise in the robot frame [m]: those of a rectangle or polygon; empty for a
                disc. */
            const std::vector<Position> &vertices() const
            {
                return vertices_;
            }
            /** \brief Largest distance from the reference point to a point of the shape [m]. */
            double boundingRadius() const;

        private:
            Footprint() = default;
            Kind kind_{Kind::Disc};
            double radius_{0.0};
            std::vector<Position> vertices_;
        };

        OMPL_CLASS_FORWARD(FootprintValidityChecker);

        /** \brief Exact collision checker of a polygonal or disc footprint against the obstacle cells of a GridMap,
            by FCL; a drop-in replacement for GridValidityChecker.

            @par Short description
            The obstacle cells are merged into rectangles (each row's runs of obstacle cells, grown upward while the
            next row has the same run), each an fcl::Box in an fcl::DynamicAABBTreeCollisionManager. The union of
            the boxes is exactly the union of the obstacle cells, with far fewer objects than cells. Measured once
            (-O2, 200 x 200 cells at 0.05 m, 40 random rectangles, disc of 0.2 m, 5000 random positions), a
            collision query took 0.33 us against the boxes and 4.2 us against an fcl::OcTree of the same cells (one
            voxel per cell), a distance query 4.3 us against 880 us; the boxes also need no alignment of the grid to
            OctoMap's key grid, and no octree occupancy thresholds.

            The footprint and the boxes are extruded to the same z slab, so FCL's 3D distances are the planar ones.
            An SE2 state rotates the footprint by its yaw; a RealVectorStateSpace state (first two coordinates)
            places it with yaw 0.

            A state is valid when its reference point lies inside the grid (as GridValidityChecker) and the
            footprint overlaps no obstacle cell; space outside the grid is free. clearance() is FCL's distance from
            the footprint to the nearest obstacle cell [m] (clearanceComputationType EXACT up to FCL's GJK
            tolerance); for a colliding state it is negative: minus the largest penetration depth of FCL's contacts
            with the overlapping boxes (an estimate: the depth into the union of the cells can be larger; capped by
            the extrusion height, at least 1 m). Outside the grid it is minus the footprint's bounding radius.

            The boxes are a snapshot of the map's obstacles when the checker is made: call rebuild() after a view
            map's grid changed (the grid must not change during a query). Queries are serialised by a mutex, so the
            checker may be shared by threads; rebuild() swaps the new boxes in under the same mutex.

            For motions, use OMPL's DiscreteMotionValidator at a fine resolution (makeGridSetup() does so: steps
            of half a cell). */
        class FootprintValidityChecker : public ompl::base::StateValidityChecker
        {
        public:
            using ompl::base::StateValidityChecker::clearance;
            using ompl::base::StateValidityChecker::isValid;

            /** \brief A checker of \a footprint on \a map's obstacle cells.
                @throw InvalidArgument when the space is not planar (planarSpaceType()). */
            FootprintValidityChecker(const ompl::base::SpaceInformationPtr &si, GridMap map, Footprint footprint);
            ~FootprintValidityChecker() override;

            FootprintValidityChecker(const FootprintValidityChecker &) = delete;
            FootprintValidityChecker &operator=(const FootprintValidityChecker &) = delete;

            /** \brief Reference point inside the grid and no overlap of the footprint with an obstacle cell. */
            bool isValid(const ompl::base::State *state) const override;

            /** \brief isValid() and clearance(). */
            bool isValid(const ompl::base::State *state, double &dist) const override;

            /** \brief Distance from the footprint to the nearest obstacle cell [m]; negative in collision (see the
                class documentation); infinite when the map has no obstacle. */
            double clearance(const ompl::base::State *state) const override;

            /** \brief isValid() of a pose (x, y [m], yaw [rad]). */
            bool isValidPose(const Pose2D &pose) const;

            /** \brief clearance() of a pose. */
            double clearanceAt(const Pose2D &pose) const;

            /** \brief Re-read the obstacle cells from the map (after a view map's grid changed). */
            void rebuild();

            /** \brief Number of obstacle boxes the cells were merged into. */
            std::size_t boxCount() const;

            /** \brief The pose of a state of this checker's space. */
            Pose2D pose(const ompl::base::State *state) const;

            /** \brief The map. */
            const GridMap &map() const
            {
                return map_;
            }

            /** \brief The footprint. */
            const Footprint &footprint() const
            {
                return footprint_;
            }

        private:
            struct Impl;

            /** \brief Validity of a pose and, when \a clearance is not null, its clearance, from one collision query.
             */
            bool evaluate(const Pose2D &pose, double *clearance) const;

            GridMap map_;
            Footprint footprint_;
            PlanarSpaceType type_;
            std::unique_ptr<Impl> impl_;
        };
    }  // namespace planners
}  // namespace srm

#endif
