/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_SCRIPTED_TOUR_H
#define SRM_EVALUATION_SCRIPTED_TOUR_H

#include <cstddef>
#include <string>
#include <vector>

#include "srm/Types.h"
#include "srm/evaluation/World.h"

namespace srm::evaluation
{
    /** \brief Settings of a ScriptedTour. */
    struct ScriptedTourOptions
    {
        /** \brief Radius of the disc robot [m], >= 0 and finite. Every cell the tour passes has room for it. */
        double robotRadius{0.2};
        /** \brief Largest distance along the path between two consecutive poses [m], > 0 and finite (the distance
            between scans of a replay). */
        double scanSpacing{0.25};
        /** \brief Spacing of the fallback lattice of viewpoints for a world without labels [m], > 0 and finite. */
        double latticeSpacing{2.0};
        /** \brief Use the world's label layer for the viewpoints (one per region) when it has one; false forces
            the lattice fallback. */
        bool useLabels{true};

        /** \brief Check the ranges above. @throw InvalidArgument naming the field and its value. */
        void validate() const;
    };

    /** \brief A place the tour visits. */
    struct TourWaypoint
    {
        /** \brief Position [m]: the start, or the centre of a cell where the robot disc fits. */
        Position position{0.0, 0.0};
        /** \brief Id of the labelled region this waypoint is the viewpoint of; 0 for the start and for lattice
            viewpoints. */
        int region{0};
        /** \brief Index in ScriptedTour::poses() of the pose at this waypoint. */
        std::size_t poseIndex{0};
        /** \brief Distance along the tour's path from the start to this waypoint [m]. */
        double distance{0.0};
    };

    /** \brief A fixed, deterministic tour of a World that replays (the road map on a tour, SRM versus RRT*,
        frontier detection along a tour) can share.

        @par Short description
        The traversable cells are the cells of the ground truth at whose centre a disc of robotRadius fits
        (World::discFits(), exact for the cells' squares) and that can be reached from the start by the grid moves
        below. Waypoints:
        - the start;
        - with a label layer: one viewpoint per region, in the region's largest traversable 8-connected component
          (no corner cutting): the component's cell nearest to the component's centroid (ties: lowest linear cell
          index). A region without reachable traversable cells gets no viewpoint;
        - without a label layer (or with ScriptedTourOptions::useLabels false, or when no region has a viewpoint):
          the lattice fallback: for every node (origin + (i + 1/2, j + 1/2) * latticeSpacing) of a square lattice
          over the grid, the cell containing it when that cell is traversable.

        Order: greedy by path distance. From the current waypoint, one grid A* search (8-connected with costs 1 and
        sqrt(2) cells, no corner cutting, heuristic: octile distance to the nearest remaining waypoint, which is
        consistent) runs until it settles the first remaining waypoint, which is therefore the nearest one by path
        distance (ties by the search's order, itself deterministic: f, then linear cell index). The path is the
        search's cell path, from cell centre to cell centre; the start is joined to the centre of its own cell (or
        of a neighbour) by a segment that the swept disc clears, checked exactly against the obstacle squares.

        Every point of the path keeps the disc clear of the ground truth's obstacle squares (and inside the grid):
        along a straight or diagonal move between the centres of two traversable cells (with both corner cells
        traversable for a diagonal move), the distance to any axis-aligned obstacle square is never smaller than at
        one of the cells' centres involved.

        Poses: the start pose, then along every leg between consecutive waypoints ceil(length / scanSpacing) poses
        evenly spaced by arc length, the last one at the waypoint; so consecutive poses are at most scanSpacing
        apart along the path (their straight distance is never larger) and every waypoint is a pose. A pose's heading
        is the direction of the path segment that leads to it; the first pose keeps the start's heading.

        Regions unreachable from the start are skipped, so the tour visits every reachable region once. The
        tour does not return to the start.

        Cost: O(waypoints * cells log cells) in the worst case; Map3 at 0.05 m (143 000 cells, 24 regions) takes
        about 0.15 s. */
    class ScriptedTour
    {
    public:
        /** \brief The tour of \a world from its start pose (World::start()).
            @throw InvalidArgument when the world has no start, or as the other constructor. */
        explicit ScriptedTour(const World &world, const ScriptedTourOptions &options = ScriptedTourOptions());

        /** \brief The tour of \a world from \a start [m, rad].
            @throw InvalidArgument when the options are invalid (ScriptedTourOptions::validate()), \a start is not
            finite, the robot disc does not fit at \a start (World::discFits()), or no traversable cell next to the
            start can be reached from it; the message names the values. */
        ScriptedTour(const World &world, const Pose2D &start,
                     const ScriptedTourOptions &options = ScriptedTourOptions());

        /** \brief The poses to scan from, start first [m, rad]. */
        const std::vector<Pose2D> &poses() const
        {
            return poses_;
        }

        /** \brief The waypoints in visiting order, the start first. */
        const std::vector<TourWaypoint> &waypoints() const
        {
            return waypoints_;
        }

        /** \brief The path as a polyline [m]: the start, then cell centres (collinear runs merged). */
        const std::vector<Position> &path() const
        {
            return path_;
        }

        /** \brief Length of path() [m]. */
        double length() const
        {
            return length_;
        }

        /** \brief Number of poses a replay to \a fraction of the tour scans: ceil(fraction * poses().size()),
            so 0 gives 0 and 1 all of them. @throw InvalidArgument when \a fraction is not in [0, 1]. */
        std::size_t poseCountAt(double fraction) const;

        /** \brief The settings the tour was made with. */
        const ScriptedTourOptions &options() const
        {
            return options_;
        }

        /** \brief World::name() of the world toured. */
        const std::string &worldName() const
        {
            return worldName_;
        }

        /** \brief True when the waypoints come from the lattice fallback rather than the label layer. */
        bool usesLattice() const
        {
            return usesLattice_;
        }

    private:
        ScriptedTourOptions options_;
        std::string worldName_;
        std::vector<Pose2D> poses_;
        std::vector<TourWaypoint> waypoints_;
        std::vector<Position> path_;
        double length_{0.0};
        bool usesLattice_{false};
    };
}  // namespace srm::evaluation

#endif
