/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_PLANNING_PROBLEMS_H
#define SRM_EVALUATION_PLANNING_PROBLEMS_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/StateValidityChecker.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>

#include "srm/MapIO.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"
#include "srm/planners/GridValidityChecker.h"

namespace srm::evaluation
{
    /** \brief One query of a static planning problem. */
    struct PlanningQuery
    {
        /** \brief Start position [m]. */
        Position start{0.0, 0.0};
        /** \brief Goal position [m]. */
        Position goal{0.0, 0.0};
        /** \brief Length of a feasible 8-connected path over the grid's valid cells (gridReferenceLength()), an
            upper bound of the optimal length [m]; NaN for problems that are not grids (circles). */
        double referenceLength{std::numeric_limits<double>::quiet_NaN()};
    };

    /** \brief A circular obstacle of the "circles" problem. */
    struct Circle
    {
        /** \brief Centre [m]. */
        Position center{0.0, 0.0};
        /** \brief Radius [m], > 0. */
        double radius{0.0};
    };

    /** \brief A static, seeded planning problem: a ready SimpleSetup (state space, validity checker, motion validator
        and checking resolution set, setup() called; no optimization objective) and its queries.

        The same name, options and seed always give the same problem and queries. */
    struct PlanningProblem
    {
        /** \brief Name: "grid_walls", "circles", "map1".."map4" or a real map's file stem (e.g. "lab_intel"). */
        std::string name;
        /** \brief One line for reports: size, obstacles, robot. */
        std::string description;
        /** \brief The seed the problem and its queries were made with. */
        unsigned int seed{1};
        /** \brief The setup; set a query with setQuery(). */
        ompl::geometric::SimpleSetupPtr ss;
        /** \brief The benchmark queries (valid, connected start and goal). */
        std::vector<PlanningQuery> queries;
        /** \brief Further queries of the same kind, drawn from another random stream, e.g. to build a road map before
            a benchmark (warmUpRoadMap()); never used as benchmark queries. */
        std::vector<PlanningQuery> warmUpQueries;
        /** \brief Radius of the disc robot [m] (0: a point robot). */
        double robotRadius{0.0};
        /** \brief Longest distance between two checked states of a motion [m] (the motion validator's step), or 0
            for an exact motion validator (GridMotionValidator). */
        double checkingStep{0.0};
        /** \brief The grid of the grid problems (the map of their GridValidityChecker); empty for "circles". */
        std::optional<planners::GridMap> grid;
        /** \brief The obstacles of "circles"; empty otherwise. */
        std::vector<Circle> circles;
        /** \brief Independent check of a path against the problem's obstacles, for benchmarks: the number of invalid
            samples every 1 cm along the path (0 for a valid path); see makePlanningProblem() for each kind. */
        std::function<std::size_t(const ompl::geometric::PathGeometric &)> countInvalidSamples;
    };

    /** \brief Options of makePlanningProblem(). */
    struct PlanningProblemOptions
    {
        /** \brief Seed of the problem (wall gaps, circles) and of its queries, >= 1. */
        unsigned int seed{1};
        /** \brief Number of benchmark queries of "circles" and of the map problems; 0 means the default (50 for
            "circles", 10 for the maps). "grid_walls" always has its one query. */
        std::size_t queries{0};
        /** \brief Number of warm-up queries (PlanningProblem::warmUpQueries). */
        std::size_t warmUpQueries{20};
        /** \brief Minimum straight-line distance between a query's start and goal [m], >= 0. */
        double minDistance{3.0};
        /** \brief Radius of the disc robot on the map problems ("map1".."map4" and the real maps) [m], >= 0. */
        double robotRadius{0.2};
        /** \brief Folder of the real maps (`<name>.yaml`, ROS map_server format), needed by the real-map problems. */
        std::string realMapsDir;
    };

    /** \brief Names of the built-in problems: "grid_walls", "circles", "map1", "map2", "map3", "map4". */
    std::vector<std::string> builtInProblemNames();

    /** \brief File stems of the six public real maps (../shared/maps/real, see its SOURCES.md): aws_small_house,
        willow-full-0.05, Freiburg79_scan, lab_intel, lab_a_scan, office_d. */
    std::vector<std::string> realMapNames();

    /** \brief True when \a name is a built-in problem or a real map's stem. */
    bool isPlanningProblemName(const std::string &name);

    /** \brief Build a problem by name.

        - "grid_walls": a 10 m x 10 m grid at 0.05 m/cell (200 x 200 cells) with a border wall and four vertical
          walls one cell thick (columns 40, 80, 120, 160), each with one gap exactly one cell wide at a seeded random
          row; a point robot (radius 0) with GridValidityChecker and GridMotionValidator (makeGridSetup()); one query
          from (1.025, 5.025) on the left to (9.025, 5.025) on the right. countInvalidSamples: samples in an obstacle
          cell or outside the grid.
        - "circles": the plane [0, 10]^2 with 30 seeded circles (radii uniform in [0.3, 0.9]) that keep 0.1 m from
          each other and from the border (so the free space is connected); a point robot with
          CirclesValidityChecker (exact) and OMPL's DiscreteMotionValidator with a validity checking resolution of
          0.002 of the space's extent (2.8 cm); random valid queries. countInvalidSamples: samples outside the
          square or deeper than 1 mm inside a circle (a motion checked every 2.8 cm can cut a circle's edge by at
          most 0.34 mm).
        - "map1".."map4": the embedded test map rendered at 0.05 m/cell, fully known (GridMap::fromMapFile(): occupied
          and unknown cells are obstacles), a disc robot of options.robotRadius, makeGridSetup().
        - a real map's stem: `<options.realMapsDir>/<name>.yaml` loaded with loadMap(), otherwise as the test maps.

        The queries of the map problems join random valid positions at least options.minDistance apart whose cells
        are connected over the checker's valid cells (8-connected, a diagonal step needing both side cells valid;
        gridReferenceLength() gives the length). Those of "circles" join random valid positions at least
        options.minDistance apart. countInvalidSamples of the map problems: countInvalidPathSamples() against the
        obstacle cells with gridCheckerTolerance().
        @throw InvalidArgument when \a name is unknown (the message lists the known names), options.minDistance or
        options.robotRadius is negative or not finite, options.seed is 0, a real map is asked for with an empty
        options.realMapsDir, or not enough queries are found (e.g. no two valid positions that far apart).
        @throw FileError when a real map cannot be loaded. */
    PlanningProblem makePlanningProblem(const std::string &name, const PlanningProblemOptions &options);

    /** \brief A problem on a fully known map file (Occupied and Unknown cells are obstacles), as the map problems of
        makePlanningProblem(); \a name is used for reports only.
        @throw InvalidArgument as makePlanningProblem(), and when the map's data does not match its geometry. */
    PlanningProblem makeMapFileProblem(const std::string &name, const MapFile &map,
                                       const PlanningProblemOptions &options);

    /** \brief Set \a query as the start and goal states of \a problem's SimpleSetup (previous start states are
        removed, solutions cleared). */
    void setQuery(PlanningProblem &problem, const PlanningQuery &query);

    /** \brief Exact state validity checker of a point robot in an axis-aligned box among circles.

        A state (x, y) of a RealVectorStateSpace (first two coordinates) is valid when it lies inside the box and in
        no circle (distance to the centre >= radius). clearance() is the exact distance to the nearest invalid
        position: the minimum of the distances to the circles' boundaries and to the box's boundary, negative (the
        penetration depth) inside a circle or outside the box, as long as the circles do not overlap. */
    class CirclesValidityChecker : public ompl::base::StateValidityChecker
    {
    public:
        using ompl::base::StateValidityChecker::clearance;
        using ompl::base::StateValidityChecker::isValid;

        /** \brief A checker of the box [low, high] among \a circles.
            @throw InvalidArgument when the box is empty or not finite, a radius is not positive or a value not
            finite, or the space is not a real vector space of dimension >= 2. */
        CirclesValidityChecker(const ompl::base::SpaceInformationPtr &si, std::vector<Circle> circles,
                               const Position &low, const Position &high);

        bool isValid(const ompl::base::State *state) const override;
        bool isValid(const ompl::base::State *state, double &dist) const override;
        double clearance(const ompl::base::State *state) const override;

        /** \brief Signed distance of a position to the nearest invalid position [m] (clearance()). */
        double clearanceAt(const Position &p) const;
        /** \brief isValid() of a position. */
        bool isValidPosition(const Position &p) const;

        /** \brief The circles. */
        const std::vector<Circle> &circles() const
        {
            return circles_;
        }

    private:
        std::vector<Circle> circles_;
        Position low_;
        Position high_;
    };

    /** \brief Length of the shortest 8-connected path between the centres of the cells of \a a and \a b over the cells
        that \a checker accepts (GridValidityChecker::isCellValid(); a diagonal step needs both side cells valid),
        plus the two offsets from \a a and \a b to their cell centres [m]. Every straight step stays inside valid
        cells, so this is a feasible path's length, an upper bound of the optimal length. Nothing when a cell is
        outside the grid or invalid, or when no such path exists. A* with the octile distance. */
    std::optional<double> gridReferenceLength(const planners::GridValidityChecker &checker, const Position &a,
                                              const Position &b);

    /** \brief Connected components of the cells \a checker accepts, with the connectivity of gridReferenceLength():
        one label per cell (row-major, GridGeometry::linear()), -1 for invalid cells, components numbered 0, 1, ...
        in the order of their first cell. */
    std::vector<std::int32_t> gridComponents(const planners::GridValidityChecker &checker);

    /** \brief A road map built by SRM in standalone mode over a problem's warm-up queries. */
    struct RoadMapWarmUp
    {
        /** \brief The planner's road map after the last query (getRoadMap() after clearQuery()). */
        RoadMap roadMap;
        /** \brief Wall time of the warm-up queries [s] (solve() calls and clearQuery(), not the setup). */
        double seconds{0.0};
        /** \brief Warm-up queries run. */
        std::size_t queries{0};
        /** \brief Queries solved exactly. */
        std::size_t solved{0};
    };

    /** \brief Run one srm::planners::SRM in standalone mode over \a problem's warm-up queries, each with \a
       timePerQuery seconds, with clearQuery() and never clear() between them, so that the road map grows across the
       queries; its own ProblemDefinition (path length, cost threshold +inf), the problem's SpaceInformation.
        @throw InvalidArgument when \a timePerQuery is not positive and finite or the problem has no setup. */
    RoadMapWarmUp warmUpRoadMap(const PlanningProblem &problem, double timePerQuery);
}  // namespace srm::evaluation

#endif
