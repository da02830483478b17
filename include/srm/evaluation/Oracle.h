/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_ORACLE_H
#define SRM_EVALUATION_ORACLE_H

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

    /** \brief Parameters of computeOracleTour(). */
    struct OracleOptions
    {
        /** \brief Radius of the disc robot [m], >= 0 and finite. */
        double robotRadius{0.2};
        /** \brief Sensor range [m], > 0 and finite: a ray sees the cells it crosses up to this distance. */
        double sensorRange{8.0};
        /** \brief Number of rays of a viewpoint's visibility, over the full circle, >= 1; 0 (the default) for
            automatic: ceil(2 pi sensorRange / resolution), so that neighbouring rays are at most one cell apart at
            full range (1006 rays for 8 m at 0.05 m/cell). A fixed count leaves unseen cells between the rays far out
            (360 rays, 1 degree, resolve every 0.05 m cell only up to about 2.9 m), which the set cover then chases
            with spurious extra viewpoints. */
        int beams{0};
        /** \brief Spacing of the candidate viewpoints [m], > 0 and finite: the grid is cut into square blocks of
            round(spacing / resolution) cells (at least one) and each block holding a reachable placement gives
            one candidate, its reachable placement nearest the block's centre. */
        double viewpointSpacing{0.5};
        /** \brief Fraction of the reachable free cells (reachableFreeCells()) the viewpoints must see together,
            in (0, 1]. */
        double coverageTarget{0.99};
        /** \brief Also compute OracleResult::path (one more bounded Dijkstra per tour leg). */
        bool computePath{true};

        /** \brief Options with the range and number of beams of a laser (its field of view is ignored: the oracle
            sees the full circle at every viewpoint, see computeOracleTour()) and the other fields default. A laser's
            720 beams leave cells between the rays beyond about 5.7 m at 0.05 m/cell; set beams = 0 afterwards for the
            automatic count. */
        static OracleOptions fromLaser(const LaserConfig &laser, double robotRadius = 0.2);

        /** \brief Check every field.
            @throw InvalidArgument naming the first invalid field and its value. */
        void validate() const;
    };

    /** \brief Result of computeOracleTour(). */
    struct OracleResult
    {
        /** \brief The tour in visiting order [m]: element 0 is the start, then the chosen viewpoints (cell
            centres). The number of chosen viewpoints is viewpoints.size() - 1. */
        std::vector<Position> viewpoints;
        /** \brief Cells of viewpoints (element 0 the start's cell). */
        std::vector<Index> viewpointCells;
        /** \brief Length of the open tour [m]: the sum of the grid path distances (gridPathDistances()) between
            consecutive viewpoints; 0 when the start sees enough alone. */
        double tourLength{0.0};
        /** \brief The tour as a polyline through cell centres along the grid paths [m] (empty unless
            OracleOptions::computePath); starts at the start's cell centre. */
        std::vector<Position> path;
        /** \brief Fraction of the reachable free cells seen from all viewpoints together, in [0, 1]. It falls
            short of the target only when no candidate sees any further cell. */
        double coverage{0.0};
        /** \brief Per cell: 1 when it is a reachable free cell seen from some viewpoint, else 0 (row-major). */
        std::vector<std::uint8_t> seen;
        /** \brief Number of reachable free cells (the coverage denominator) and of those seen. */
        std::size_t reachableCells{0};
        std::size_t seenCells{0};
        /** \brief Reachable free area [m^2] (reachableFreeArea()). */
        double reachableArea{0.0};
        /** \brief Number of candidate viewpoints the set cover chose from. */
        std::size_t candidates{0};
        /** \brief Viewpoints the greedy cover chose and the pruning dropped again (see computeOracleTour()). */
        std::size_t prunedViewpoints{0};
        /** \brief 2-opt moves applied after the nearest-neighbour construction. */
        std::size_t twoOptMoves{0};
        /** \brief Wall-clock time of the computation [s]. */
        double seconds{0.0};
    };

    /** \brief The oracle tour: an approximate lower-bound *reference* for the path length of an exploration, from
        a planner that knows the whole map: a short open tour of viewpoints that together see the reachable free
        space. Report exploration path lengths as a ratio to its tourLength.

        @par Short description
        (a) Candidates: one reachable placement per block of OracleOptions::viewpointSpacing. The visibility of
        a viewpoint is the set of reachable free cells (reachableFreeCells()) crossed by its rays (full circle,
        evenly spaced, the first along +x, OracleOptions::beams of them) up to OracleOptions::sensorRange, each
        ray stopping at the first obstacle cell (as Laser::castRay).
        (b) Greedy set cover: the start's own view (cast from \a start itself) counts first; then repeatedly the
        candidate seeing the most cells not yet seen (ties: the lower candidate index; lazy evaluation, same result
        as plain greedy) until OracleOptions::coverageTarget of the reachable free cells are seen or no candidate
        adds any. Then, latest choice first, a chosen viewpoint is dropped when the others and the start still see
        the target fraction without it.
        (c) An open tour from the start's cell over the chosen viewpoints (not returning), with grid path
        distances (gridPathDistances() over reachablePlacementCells(); one Dijkstra per tour node, stopped once
        the nodes after it are settled): nearest-neighbour construction, then 2-opt (improveTourTwoOpt()).
        Everything runs at the world's own resolution, single-threaded: about 1 to 1.5 s for an embedded map at
        0.05 m/cell, 0.3 to 0.5 s at 0.1 m/cell, mostly the visibility of the candidates.

        @par What it is, and what it is not
        A full-knowledge reference, neither exact nor a proven bound:
        - greedy set cover and nearest neighbour + 2-opt are heuristics, so the tour is not the shortest such
          tour; the true optimum of this model is lower;
        - 8-connected grid distances overestimate the Euclidean shortest path (by up to about 8 %);
        - the viewpoints are places where the robot stops to look all around; a robot that senses while moving,
          as in the paper, need not reach them (it sees an office from its door on the way past), so the real
          minimum exploration path can be lower still;
        - it assumes full knowledge and a 360 degree view at every viewpoint, and ignores rotations, the laser's
          minimum range and field of view, and the last (1 - coverageTarget) of the free space.
        So a strategy's ratio to it is a measure of how far from an informed tour it is, usually above 1, and a
        ratio slightly below 1 is possible and not a bug. The result also depends a little on the resolution
        and the options (e.g. map3: 101.6 m at 0.1 m/cell, 99.5 m at 0.05 m/cell): compare ratios at one setting.

        @throw InvalidArgument when \a options are invalid (OracleOptions::validate()), \a start is outside the
        grid or the robot does not fit there (reachablePlacementCells()); the message names the value. */
    OracleResult computeOracleTour(const World &world, const Position &start, const OracleOptions &options = {});
}  // namespace srm::evaluation

#endif
