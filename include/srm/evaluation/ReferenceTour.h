/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_REFERENCE_TOUR_H
#define SRM_EVALUATION_REFERENCE_TOUR_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/Types.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"

namespace srm::evaluation
{
    /** \brief Cells where a disc robot can stand and that it can drive to from \a start.

        A cell is a *placement* when a disc of \a robotRadius [m] fits at its centre (World::discFits). The result
        is the 8-connected component of placement cells containing the cell of \a start; the start's own cell
        belongs to it even when the disc fits at \a start but not at that cell's centre (the robot stands there).
        A diagonal step between two placements is allowed without further check: the disc fits at both centres,
        and the swept disc can cut into an obstacle cell's corner by at most r - sqrt(r^2 - res^2 / 2) (3 mm for
        r = 0.2 m at 0.05 m/cell).
        \return one flag per cell (1 placement reachable from the start, 0 not), row-major as GridGeometry.
        @throw InvalidArgument when \a robotRadius is negative or not finite, \a start is outside the grid (or
        not finite), or the robot does not fit at \a start; the message names the value. */
    std::vector<std::uint8_t> reachablePlacementCells(const World &world, const Position &start, double robotRadius);

    /** \brief The free cells the robot could ever observe from places it can reach: the denominator of
        coverage = explored free area / reachable free area (DESIGN.md section 5).

        Definition: start from reachablePlacementCells() (cells where the disc of \a robotRadius fits, 8-connected
        to the start's cell); the result is every free cell 4-connected *through free cells* to one of them.
        So a free cell in a nook or behind a gap narrower than the robot counts (a laser sees into it), while an
        enclosed room, or free space behind a wall, does not. 4-connectivity matches the laser: a ray cannot pass
        between two obstacle cells that only touch at a corner, so free cells joined only diagonally are not
        visible through each other. Neither the sensor range nor line of sight is taken into account: a free cell
        at the end of a long, bent slot narrower than the robot counts although no ray may reach it, which is
        why coverage targets stay a little below 1.
        \return one flag per cell (1 reachable free cell, 0 not), row-major as GridGeometry.
        @throw InvalidArgument as reachablePlacementCells(). */
    std::vector<std::uint8_t> reachableFreeCells(const World &world, const Position &start, double robotRadius);

    /** \brief Area of reachableFreeCells() [m^2].
        @throw InvalidArgument as reachablePlacementCells(). */
    double reachableFreeArea(const World &world, const Position &start, double robotRadius);

    /** \brief Shortest path distances on the grid from \a source [m]: GridSearch (Dijkstra) over the cells with
        \a passable set, 8-connected, with exact step lengths (1 and sqrt 2 cells) times the resolution; a diagonal
        step needs its two end cells and the two cells beside it passable (no corner cutting, the rule of every grid
        search of the project).
        \param geometry the grid
        \param passable one flag per cell (non-zero passable), row-major
        \param source the start cell; must be inside the grid and passable
        \return one distance per cell [m]; +infinity for cells that are not passable or not connected.
        @throw InvalidArgument when \a passable has the wrong size or \a source is outside the grid or not
        passable; the message names the value. */
    std::vector<double> gridPathDistances(const GridGeometry &geometry, const std::vector<std::uint8_t> &passable,
                                          const Index &source);

    /** \brief Symmetric matrix of distances between tour nodes, [i][j]. */
    using DistanceMatrix = std::vector<std::vector<double>>;

    /** \brief Length of the open path visiting \a order in sequence (no return to the first node): the sum of
        distances[order[k]][order[k + 1]]. 0 for fewer than two nodes. */
    double openTourLength(const DistanceMatrix &distances, const std::vector<std::size_t> &order);

    /** \brief Nearest-neighbour open tour over all nodes of \a distances, starting at node \a first: from the
        current node go to the nearest unvisited one (ties: the smaller index).
        @throw InvalidArgument when the matrix is not square or \a first is out of range. */
    std::vector<std::size_t> nearestNeighbourTour(const DistanceMatrix &distances, std::size_t first = 0);

    /** \brief Improve an open tour in place by 2-opt moves (reverse order[i..j], i >= 1, so the first node stays
        first and the last may change) until no move shortens it by more than 1e-12 (relative). Never makes the
        tour longer.
        \return the number of moves applied. */
    std::size_t improveTourTwoOpt(const DistanceMatrix &distances, std::vector<std::size_t> &order);

    /** \brief Parameters of computeReferenceTour(). */
    struct ReferenceTourOptions
    {
        /** \brief Radius of the disc robot [m], >= 0 and finite. */
        double robotRadius{0.2};
        /** \brief Sensor range [m], > 0 and finite: a ray sees the cells it crosses up to this distance. */
        double sensorRange{8.0};
        /** \brief Number of rays of a view, over the full circle, >= 1; 0 (the default) for automatic:
            ceil(2 pi sensorRange / resolution) (at least 8), so that neighbouring rays are at most one cell apart at
            full range (1006 rays for 8 m at 0.05 m/cell). A fixed count leaves unseen cells between the rays far
            out (360 rays, 1 degree, resolve every 0.05 m cell only up to about 2.9 m); along a path the views of
            neighbouring cells fill most of those gaps. */
        int beams{0};
        /** \brief Spacing of the candidate viewpoints [m], > 0 and finite: the grid is cut into square blocks of
            round(spacing / resolution) cells (at least one) and each block holding a drivable cell (see
            computeReferenceTour()) gives one candidate, its drivable cell nearest the block's centre. */
        double viewpointSpacing{0.5};
        /** \brief Fraction of the *visible* reachable free cells the path must see, in (0, 1]: of
            ReferenceTour::visibleCells, the cells the start and the candidate viewpoints could see together (on
            the embedded maps all the reachable free cells; on willow-full-0.05 98.7 % of them, as free cells
            of its SLAM map stick out through gaps in the walls where no view reaches them). */
        double coverageTarget{0.99};
        /** \brief Return ReferenceTour::path (it is computed in any case). */
        bool computePath{true};
        /** \brief Rounds of local search after the construction, >= 0 (0 keeps the constructed tour); it stops
            earlier when a round changes nothing (usually after 3 to 8 rounds). */
        int improvementRounds{20};

        /** \brief Options with the range and number of beams of a laser (its field of view is ignored: the reference tour
            sees the full circle from every cell of its path, see computeReferenceTour()) and the other fields
            default. A laser's 720 beams leave cells between the rays beyond about 5.7 m at 0.05 m/cell; set
            beams = 0 afterwards for the automatic count. */
        static ReferenceTourOptions fromLaser(const LaserConfig &laser, double robotRadius = 0.2);

        /** \brief Check every field.
            @throw InvalidArgument naming the first invalid field and its value. */
        void validate() const;
    };

    /** \brief Result of computeReferenceTour(). */
    struct ReferenceTour
    {
        /** \brief The tour's nodes in visiting order [m]: element 0 is the start, then the viewpoints (cell
            centres), each a corner of path. The number of viewpoints is viewpoints.size() - 1. */
        std::vector<Position> viewpoints;
        /** \brief Cells of viewpoints (element 0 the start's cell). */
        std::vector<Index> viewpointCells;
        /** \brief Length of path [m] (the polyline's length, also when ReferenceTourOptions::computePath is off); 0 when
            the start sees enough alone. */
        double tourLength{0.0};
        /** \brief The tour as a polyline [m] (empty unless ReferenceTourOptions::computePath): from the start's cell
            centre through cell centres, each segment a straight line over drivable cells (every cell
            traverseSegment() visits along it, either way round, is one). */
        std::vector<Position> path;
        /** \brief Fraction of the reachable free cells the path sees (seenCells / reachableCells), in [0, 1]. */
        double coverage{0.0};
        /** \brief Per cell: 1 when it is a reachable free cell seen from the path, else 0 (row-major). */
        std::vector<std::uint8_t> seen;
        /** \brief Number of reachable free cells (the coverage denominator, as in DESIGN.md section 5), of those
            seen, and of those the start and the candidate viewpoints could see together (the base of
            ReferenceTourOptions::coverageTarget). */
        std::size_t reachableCells{0};
        std::size_t seenCells{0};
        std::size_t visibleCells{0};
        /** \brief Reachable free area [m^2] (reachableFreeArea()). */
        double reachableArea{0.0};
        /** \brief Number of candidate viewpoints. */
        std::size_t candidates{0};
        /** \brief Viewpoints the construction inserted, and the length of its tour [m] (before the local search;
            tourLength is never longer). */
        std::size_t constructedViewpoints{0};
        double constructedLength{0.0};
        /** \brief Local search: rounds run, viewpoints dropped, viewpoints moved along a leg, 2-opt and or-opt
            moves applied. */
        std::size_t rounds{0};
        std::size_t prunedViewpoints{0};
        std::size_t movedViewpoints{0};
        std::size_t twoOptMoves{0};
        std::size_t orOptMoves{0};
        /** \brief Number of views cast from cell centres (each cell's view is cast once and cached, unless the
            cache overflows its 64 MB). */
        std::size_t viewsCast{0};
        /** \brief Wall-clock time of the computation [s]. */
        double seconds{0.0};
    };

    /** \brief The reference tour: a full-knowledge *reference* for the path length of an exploration, from a planner
        that knows the whole map and senses while it drives: a short open path from the start from which the
        robot sees ReferenceTourOptions::coverageTarget of the free space it could see at all. Report exploration path
        lengths as a ratio to its tourLength.

        @par The model
        - Full knowledge of the map, a disc robot of ReferenceTourOptions::robotRadius. The robot drives on *drivable*
          cells: the reachablePlacementCells() that GridSearch's moves reach from the start's cell (8-neighbour
          steps, a diagonal one only when both cells beside it are placements: no corner cutting).
        - The path is a polyline through drivable cell centres; a segment may join two of them when every cell
          traverseSegment() visits along it (either way round) is drivable.
        - Sensing along the path: from the centre of every cell the path passes through (every cell
          traverseSegment() visits along a segment, either way round) the robot sees the full circle:
          ReferenceTourOptions::beams rays, evenly spaced, the first along +x, up to ReferenceTourOptions::sensorRange, each
          stopping at the first obstacle cell (as Laser::castRay); a ray sees the reachable free cells
          (reachableFreeCells()) it crosses. The start's own view is cast from \a start itself.
        - Coverage: seenCells / reachableCells, as an exploration's (DESIGN.md section 5). The target is
          ReferenceTourOptions::coverageTarget of ReferenceTour::visibleCells: cells no candidate viewpoint sees are not
          demanded (if the construction still cannot reach the target, the local search keeps what it reached).

        @par Short description
        (a) Candidates: one drivable cell per block of ReferenceTourOptions::viewpointSpacing, with its view.
        (b) Construction: starting from the start alone, repeatedly the candidate with the most unseen cells in its
        own view per metre of detour (2 x its grid distance to the path so far, plus a fixed 2 m) is inserted into
        the tour, splitting the leg that passes nearest to it or appended at the end, whichever lengthens the tour
        less, until the path (its legs' views included) sees the target.
        (c) Legs: the grid path between two nodes (GridSearch over the drivable cells), shortened by line of sight
        (string pulling: from each corner the farthest path cell in sight, then corners whose neighbours see each
        other are dropped), so leg lengths are close to Euclidean shortest paths.
        (d) Local search, in rounds until nothing changes (at most ReferenceTourOptions::improvementRounds): drop a
        viewpoint (its predecessor goes straight to its successor); 2-opt (reverse a run of nodes) and or-opt
        (move a run of up to three nodes elsewhere, either way round) towards nearby nodes; and, once those
        settle, move a viewpoint along one of its legs towards its predecessor or successor (bisection over the
        leg's cells, a move must save a cell length). A move is kept only when the tour gets shorter and the path
        still sees the target. Coverage is kept incrementally: per cell, how many legs (and the start) see it;
        a leg's view (the union of its cells' views) is computed once, each cell's view is cast once (cached as
        runs of cells) by a prefix tree of the rays.
        Everything runs at the world's own resolution, single-threaded: at 0.05 m/cell with the laser's 720 beams
        0.5 to 1.5 s for an embedded map, 0.5 to 7 s for the real maps of SOURCES.md (about 18 s for
        willow-full-0.05, 1165 x 945 cells).

        @par What it is, and what it is not
        A full-knowledge reference, neither exact nor a proven bound:
        - the construction and the local search are heuristics, so the path is not the shortest one of this model;
          the true optimum is lower;
        - strings pulled through cell centres are a little longer than Euclidean shortest paths;
        - it assumes full knowledge and a 360 degree view up to the laser's range at every cell of the path, and
          ignores rotations, the laser's minimum range and field of view, the robot's clearance margins and the
          last (1 - coverageTarget) of the visible free space (an exploration usually sees 99.8 % of it).
        It is meant to be at least as short as what an exploration strategy drives (on every map of the project
        it is well below the best strategy so far), so a strategy's ratio to it measures how far from an informed
        tour it is; a ratio below 1 is not impossible (the target leaves out 1 %) but would deserve a look. The
        result also depends a little on the resolution and the options: compare ratios at one setting.

        @throw InvalidArgument when \a options are invalid (ReferenceTourOptions::validate()), \a start is outside the
        grid or the robot does not fit there (reachablePlacementCells()); the message names the value. */
    ReferenceTour computeReferenceTour(const World &world, const Position &start, const ReferenceTourOptions &options = {});
}  // namespace srm::evaluation

#endif
