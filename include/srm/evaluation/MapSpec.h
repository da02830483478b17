/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_MAP_SPEC_H
#define SRM_EVALUATION_MAP_SPEC_H

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "srm/LabelMap.h"
#include "srm/MapIO.h"
#include "srm/Types.h"

namespace srm::evaluation
{
    /** \brief An axis-aligned rectangle [x0, x1) x [y0, y1) in the world frame [m]. */
    struct Rect
    {
        double x0{0.0};
        double y0{0.0};
        double x1{0.0};
        double y1{0.0};

        /** \brief Extent along x [m]. */
        double width() const
        {
            return x1 - x0;
        }
        /** \brief Extent along y [m]. */
        double height() const
        {
            return y1 - y0;
        }
        /** \brief Area [m^2]. */
        double area() const
        {
            return width() * height();
        }
        /** \brief The shorter side [m]. */
        double shortSide() const
        {
            return width() < height() ? width() : height();
        }
        /** \brief The longer side [m]. */
        double longSide() const
        {
            return width() < height() ? height() : width();
        }
        /** \brief Centre [m]. */
        Position center() const
        {
            return Position(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        }
        /** \brief True when \a p lies in [x0, x1) x [y0, y1); boundaries are taken with a tolerance of 1e-9 m, so a
            cell centre on x0 counts as inside and one on x1 as outside whatever the rounding. */
        bool contains(const Position &p) const;
    };

    /** \brief How a region is checked and labelled. Rooms and corridors are the paper's two place types; a hall is a
        connection (lobby, stair hall, atrium) exempt from the corridor width limit. */
    enum class RegionKind
    {
        Room,      ///< YAML type `room`
        Corridor,  ///< YAML type `corridor` or `connection`: rect widths within the corridor limits
        Hall       ///< YAML type `hall`: a connection whose rects only need the minimum corridor width
    };

    /** \brief Place type of a region kind (Room for rooms, Connection for corridors and halls). */
    PlaceType placeTypeOf(RegionKind kind);

    /** \brief One region (room, corridor or hall) of a map spec: the union of its rects. */
    struct RegionSpec
    {
        /** \brief Region id, >= 1, the value of its cells in the label layer. */
        int id{0};
        std::string name;
        RegionKind kind{RegionKind::Room};
        /** \brief The rects whose union is the region's free space [m]; they may touch or overlap. */
        std::vector<Rect> rects;

        /** \brief Place type (room or connection). */
        PlaceType type() const
        {
            return placeTypeOf(kind);
        }
    };

    /** \brief A free opening cut through the wall between two regions. */
    struct DoorSpec
    {
        /** \brief The opening [m]. It spans the wall gap: two opposite sides face the two regions it connects. */
        Rect rect;
        /** \brief Region id its cells are labelled with (one of the two it connects). */
        int region{0};
        /** \brief The two region ids it connects, filled in by parseMapSpec (lower side first: left or bottom). */
        std::array<int, 2> connects{{0, 0}};
        /** \brief Width of the opening (extent along the wall) [m], filled in by parseMapSpec. */
        double width{0.0};
    };

    /** \brief An indoor test map in its source form (see benchmarks/maps/map1.yaml).

        @par YAML format
        \code
        name: map1                       # [A-Za-z0-9_-]+, used for file names
        description: "..."               # optional
        outline: [x0, y0, x1, y1]        # building footprint: outer faces of the outer walls [m]
        start: [x, y]                    # robot start [m], optionally [x, y, yaw] with yaw [rad]
        regions:                         # room | corridor (= connection) | hall
          - {id: 1, name: corridor, type: corridor, rects: [[x0, y0, x1, y1], ...]}
        doors:                           # optional; region defaults to the room side (else the lower id)
          - {rect: [x0, y0, x1, y1], region: 1}
        obstacles:                       # optional: columns, desks, ... inside the free space
          - [x0, y0, x1, y1]
        \endcode
        Free space is the union of region and door rects less the obstacles; everything else inside the outline is
        wall. */
    struct MapSpec
    {
        std::string name;
        std::string description;
        /** \brief File name used in error messages. */
        std::string source;
        /** \brief Footprint rectangle (outer faces of the outer walls) [m]. */
        Rect outline;
        /** \brief Default robot start: position [m] and yaw [rad]. */
        Pose2D start;
        /** \brief The regions, in file order. */
        std::vector<RegionSpec> regions;
        std::vector<DoorSpec> doors;
        /** \brief Occupied rects inside the free space (columns, furniture) [m]. */
        std::vector<Rect> obstacles;

        /** \brief Region of an id, or nullptr. */
        const RegionSpec *region(int id) const;
    };

    /** \brief The architectural rules a map spec is validated against. Defaults are those of the paper's test maps;
        relax them for small synthetic maps. */
    struct MapSpecRules
    {
        /** \brief Minimum wall thickness between different regions and between a rect and the outline [m]. */
        double minWallThickness{0.1};
        /** \brief Door width limits (extent of the opening along its wall) [m]. */
        double minDoorWidth{0.8};
        double maxDoorWidth{1.0};
        /** \brief Corridor width limits (short side of each corridor rect) [m]; halls only need the minimum. */
        double minCorridorWidth{1.5};
        double maxCorridorWidth{2.5};
        /** \brief Minimum short side of a room rect [m]. */
        double minRoomWidth{1.0};
        /** \brief Minimum number of rooms. */
        int minRooms{4};
        /** \brief Minimum distance from the start to the nearest non-free cell [m]. */
        double minStartClearance{0.3};
        /** \brief Resolution of the rendering used for the start and connectivity checks [m/cell]. */
        double checkResolution{0.05};
    };

    /** \brief Parse and validate a map spec.
        \param yamlText the YAML source
        \param sourceName the file name that error messages name
        \param rules the rules to validate against
        \throw FileError naming \a sourceName, the field (e.g. `doors[3].rect`) and the offending value, for malformed
        YAML, a missing, unknown or ill-typed field, or any broken rule (see validateMapSpec).
        \throw InvalidArgument when rules.checkResolution is not in (0, 1]. */
    MapSpec parseMapSpec(const std::string &yamlText, const std::string &sourceName,
                         const MapSpecRules &rules = MapSpecRules());

    /** \brief Read, parse and validate a map spec file; errors name \a path.
        \throw FileError when the file cannot be read or its content is invalid. */
    MapSpec loadMapSpec(const std::string &path, const MapSpecRules &rules = MapSpecRules());

    /** \brief Check a spec against \a rules: rects well formed and inside the outline with a wall to its boundary;
        different regions apart by a wall (two connections may also touch: an open boundary); rect widths of corridors,
        halls and rooms; doors of the right width spanning the wall between exactly two regions; obstacles inside the
        outline, overlapping a region and clear of the doors; enough rooms; the start free with clearance; all free
        space connected to the start.
        \throw FileError naming spec.source, the field and the value of the first broken rule.
        \throw InvalidArgument when rules.checkResolution is not in (0, 1]. */
    void validateMapSpec(const MapSpec &spec, const MapSpecRules &rules = MapSpecRules());

    /** \brief A map spec rendered to a grid: what a simulated world loads. */
    struct RenderedMap
    {
        /** \brief The occupancy map: 0 free, 100 wall, -1 unknown (the margin around the outline). */
        MapFile map;
        /** \brief Ground-truth labels: region id per free cell, 0 for walls and unknown. */
        LabelMap labels;
        Pose2D start;
        std::string name;
        std::string description;
        /** \brief Area of the outline [m^2] (exact, from the spec). */
        double footprintArea{0.0};
        /** \brief Linear indices of the cells that are free because of a door (outside every region rect). */
        std::vector<std::size_t> doorCells;
    };

    /** \brief Render a spec: a cell is free when its centre lies in a region or door rect (labelled with that region),
        wall when it lies in the outline otherwise or in an obstacle, unknown in the margin around the outline.

        Outline edges fall on cell boundaries when the outline is a multiple of \a resolution. Walls thinner than
        \a resolution may vanish.
        \param spec the map (validated or not: only cells inside the outline become free or wall)
        \param resolution cell size [m/cell]
        \param margin width of the unknown band around the outline [m], rounded up to whole cells
        \throw InvalidArgument when \a resolution is not in (0, 1], \a margin is negative or the grid would exceed
        1e8 cells. */
    RenderedMap renderMap(const MapSpec &spec, double resolution = 0.05, double margin = 0.5);

    /** \brief Area of the union of rects [m^2] (exact). */
    double unionArea(const std::vector<Rect> &rects);

    /** \brief Area of a region (union of its rects, obstacles not subtracted) [m^2]. */
    double regionArea(const RegionSpec &region);

    /** \brief Free area of a spec: union of all region and door rects less the obstacles [m^2] (exact). */
    double freeArea(const MapSpec &spec);

    /** \brief Number of regions of a place type. */
    std::size_t countRegions(const MapSpec &spec, PlaceType type);

    /** \brief Pairs of region ids (lower first, sorted, unique) joined by a door or, for two connections, by touching
        rects (an open boundary). */
    std::vector<std::pair<int, int>> regionAdjacency(const MapSpec &spec);

    /** \brief Cell counts of a rendered map, as areas. */
    struct MapStatistics
    {
        /** \brief Known (free or wall) area [m^2]. */
        double knownArea{0.0};
        double freeArea{0.0};
        double wallArea{0.0};
        /** \brief Free area labelled with rooms / with connections [m^2]. */
        double roomArea{0.0};
        double connectionArea{0.0};
        std::size_t roomCount{0};
        std::size_t connectionCount{0};
    };

    /** \brief Statistics of a rendered map, from its cells. */
    MapStatistics computeStatistics(const RenderedMap &rendered);
}  // namespace srm::evaluation

#endif
