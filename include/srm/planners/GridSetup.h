/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_GRID_SETUP_H
#define SRM_PLANNERS_GRID_SETUP_H

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include "srm/DistanceField.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"
#include "srm/planners/FootprintValidityChecker.h"
#include "srm/planners/GridValidityChecker.h"

namespace srm
{
    struct MapFile;

    namespace planners
    {
        /** \brief Options of makeGridSetup(). */
        struct GridSetupOptions
        {
            /** \brief Plan in SE2StateSpace (x, y, yaw) instead of RealVectorStateSpace(2). */
            bool se2{false};
            /** \brief When set, check states with a FootprintValidityChecker of this footprint and motions with OMPL's
                DiscreteMotionValidator (the robot radius argument is then unused); otherwise a GridValidityChecker
                of the disc and a GridMotionValidator. */
            std::optional<Footprint> footprint;
            /** \brief Longest motion step between two checked states [m], for OMPL's validity checking resolution
                (DiscreteMotionValidator, validSegmentCount()); 0 means half a cell. */
            double checkingStep{0.0};
            /** \brief The planner; empty means RRTConnect (SimpleSetup's own default needs a goal to choose). */
            ompl::base::PlannerAllocator planner;
        };

        /** \brief A ready SimpleSetup on \a map: the state space bounded by the map's extent, the validity checker
            and motion validator of GridSetupOptions, the validity checking resolution, a planner, and setup() called.
            Set the start and goal and solve.
            \param robotRadius radius of the disc robot [m], >= 0 (unused with a footprint)
            @throw InvalidArgument from the checkers' constructors, or when options.checkingStep is negative. */
        ompl::geometric::SimpleSetupPtr makeGridSetup(const GridMap &map, double robotRadius,
                                                      const GridSetupOptions &options = GridSetupOptions());

        /** \brief makeGridSetup() on a view (GridMap::view()) of a live occupancy grid and its distance field;
            both must outlive the setup. @throw InvalidArgument as GridMap::view() and makeGridSetup(). */
        ompl::geometric::SimpleSetupPtr makeGridSetup(const OccupancyGrid &grid, const DistanceField &distances,
                                                      double robotRadius,
                                                      const GridSetupOptions &options = GridSetupOptions());

        /** \brief Write a position [m] (and yaw [rad], used by SE2 only) into a state of a planar space; further
            coordinates of a real vector space of dimension > 2 are set to 0.
            @throw InvalidArgument when the space is not planar. */
        void toState(const ompl::base::StateSpace &space, const Position &position, double yaw,
                     ompl::base::State *state);

        /** \brief A new state of a planar space at a position [m] and yaw [rad] (SE2 only).
            @throw InvalidArgument when the space is not planar. */
        ompl::base::ScopedState<> toState(const ompl::base::StateSpacePtr &space, const Position &position,
                                          double yaw = 0.0);

        /** \brief Position [m] of a state of a planar space. @throw InvalidArgument when the space is not planar. */
        Position fromState(const ompl::base::StateSpace &space, const ompl::base::State *state);

        /** \brief Pose of a state of a planar space (yaw 0 for a real vector space).
            @throw InvalidArgument when the space is not planar. */
        Pose2D poseFromState(const ompl::base::StateSpace &space, const ompl::base::State *state);

        /** \brief Positions [m] of a path's states. @throw InvalidArgument when the path's space is not planar. */
        std::vector<Position> pathPositions(const ompl::geometric::PathGeometric &path);

        /** \brief Tolerance for countInvalidPathSamples() that GridValidityChecker and GridMotionValidator guarantee:
            half a cell diagonal [m]. A position they accept lies in a cell whose centre is at least r from every
            obstacle cell centre, and it is at most half a diagonal from its cell's centre. */
        inline double gridCheckerTolerance(double resolution)
        {
            return 0.5 * std::sqrt(2.0) * resolution;
        }

        /** \brief Independent check of a whole path against a ground-truth map, for tests.

            The path's centre line (linear in x, y between consecutive states) is sampled every \a step metres, both
            ends of every segment included. A sample is invalid when it lies outside the grid, in an obstacle cell,
            or closer than robotRadius - tolerance to the centre of an obstacle cell, found by brute force over the
            cells around it (no distance field). The obstacles are the Occupied and Unknown cells of \a truth, as
            GridMap::fromMapFile().
            \return the number of invalid samples
            @throw InvalidArgument when the path's space is not planar, step is not positive, the radius or the
            tolerance is negative, or truth.data does not match its geometry. */
        std::size_t countInvalidPathSamples(const ompl::geometric::PathGeometric &path, const MapFile &truth,
                                            double robotRadius, double tolerance, double step = 0.01);

        /** \brief countInvalidPathSamples() against the obstacle cells of a GridMap (GridMap::isObstacle() only,
            not its distance field). */
        std::size_t countInvalidPathSamples(const ompl::geometric::PathGeometric &path, const GridMap &map,
                                            double robotRadius, double tolerance, double step = 0.01);

        /** \brief What settleKnownEdges() decided. */
        struct SettledEdges
        {
            /** \brief Unchecked edges found blocked, now Invalid. */
            std::size_t invalid{0};
            /** \brief Unchecked edges through known cells only and free, now Valid. */
            std::size_t valid{0};
            /** \brief Valid edges found blocked on the map as it is now (recheckValid), now Invalid. */
            std::size_t revoked{0};
            /** \brief Unchecked edges that cross Unknown cells and are free so far: they stay Unchecked. */
            std::size_t unchecked{0};
        };

        /** \brief Settle the Unchecked edges of a road map that the partial map now decides, before planning on it.

            Edges are added through space still Unknown and assumed free (Alg. 1); as the map fills in, some turn out
            blocked. Lazy validation finds them one failed query at a time, and each costs the query a deletion, a
            reconnection and a second search. This checks each Unchecked edge once with \a si's motion validator:
            blocked -> Invalid (kept as an Invalid edge, which searches skip and which no longer joins components); free and through cells that are
            all known (Free or Occupied) in \a grid -> Valid, a fact that cannot change while those cells do not;
            otherwise it stays Unchecked. Invalid edges are not looked at; Valid edges only with \a recheckValid:
            a Valid edge blocked on the map as it is now (walls seen since it was checked, the range noise
            thickening a wall) becomes Invalid. O(edges looked at x their length in cells).
            @throw InvalidArgument when \a si's space is not planar. */
        SettledEdges settleKnownEdges(RoadMap &roadMap, const OccupancyGrid &grid,
                                      const ompl::base::SpaceInformation &si, bool recheckValid = false);
    }  // namespace planners
}  // namespace srm

#endif
