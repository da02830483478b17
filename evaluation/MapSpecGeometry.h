/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_MAP_SPEC_GEOMETRY_H
#define SRM_EVALUATION_MAP_SPEC_GEOMETRY_H

// Private to srm_evaluation: what the map spec's parsing (MapSpecParsing.cpp), validation (MapSpecValidation.cpp),
// rendering (MapSpecRendering.cpp) and statistics (MapSpec.cpp) share: tolerances, the texts of the error messages and
// the geometry of rects and doors.

#include <array>
#include <cstddef>
#include <string>

#include "srm/evaluation/MapSpec.h"

namespace srm::evaluation::mapspec
{
    namespace magic
    {
        /** \brief Tolerance of geometric comparisons [m]; spec coordinates are given to the millimetre. */
        constexpr double EPS = 1e-6;
        /** \brief How far outside a door's side the region it opens onto is probed [m]. */
        constexpr double DOOR_PROBE = 0.01;
        /** \brief Number of probes along each side of a door. */
        constexpr int DOOR_PROBES = 9;
        /** \brief Largest region id a 16-bit label layer holds. */
        constexpr int MAX_REGION_ID = 65535;
        /** \brief Largest grid renderMap makes [cells]: 100 million, e.g. 500 m x 500 m at 0.05 m. */
        constexpr double MAX_CELLS = 1e8;
        /** \brief Boundary tolerance of Rect::contains, and of the cells renderMap fills [m]. */
        constexpr double CONTAINS_TOL = 1e-9;
    }  // namespace magic

    // ---------------------------------------------------------------- texts of the messages

    /** \brief \a v with two decimals. */
    std::string num(double v);
    /** \brief "[x0, y0, x1, y1]" with two decimals. */
    std::string rectString(const Rect &r);
    /** \brief "[x, y]" with two decimals. */
    std::string pointString(const Position &p);
    /** \brief "regions[i]". */
    std::string regionsField(std::size_t i);
    /** \brief "regions[region].rects[rect]". */
    std::string rectField(std::size_t region, std::size_t rect);
    /** \brief "doors[door]". */
    std::string doorField(std::size_t door);
    /** \brief "'name' (id N)". */
    std::string describeRegion(const RegionSpec &r);

    // ---------------------------------------------------------------- geometry

    /** \brief Per axis gaps between two rects [m]: positive when apart, negative when their projections overlap. */
    void gaps(const Rect &a, const Rect &b, double &gx, double &gy);

    /** \brief True when the interiors of the two rects overlap (by more than magic::EPS along both axes). */
    bool interiorsOverlap(const Rect &a, const Rect &b);

    /** \brief True when the two rects share an edge segment of positive length without overlapping. */
    bool shareEdge(const Rect &a, const Rect &b);

    /** \brief The two regions a door opens onto and its width, or an error message. */
    struct DoorAnalysis
    {
        bool ok{false};
        std::array<int, 2> connects{{0, 0}};
        double width{0.0};
        std::string error;
    };

    /** \brief The regions on the two sides of the door rect \a d (probed just outside its sides) and its width. */
    DoorAnalysis analyseDoor(const MapSpec &spec, const Rect &d);

    /** \brief Default label of a door: the room side when exactly one side is a room, else the lower id. */
    int defaultDoorRegion(const MapSpec &spec, const std::array<int, 2> &connects);
}  // namespace srm::evaluation::mapspec

#endif
