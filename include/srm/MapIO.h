/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_MAP_IO_H
#define SRM_MAP_IO_H

#include <cstdint>
#include <string>
#include <vector>

#include "srm/GridGeometry.h"
#include "srm/LabelMap.h"

namespace srm
{
    /** \brief Pixel interpretation of a map_server map (its `mode` field).

        With v the pixel's grey value (the mean of R, G, B for colour images; alpha is not averaged in) and
        p = (255 - v) / 255, or p = v / 255 when `negate` is set:
        - Trinary: 100 when p > occupied_thresh, 0 when p < free_thresh, -1 otherwise.
        - Scale: as trinary at both ends; in between, -1 for a pixel with alpha < 255, otherwise
          1 + 98 * (p - free_thresh) / (occupied_thresh - free_thresh) rounded, i.e. 1..99 (ROS 1 map_server's
          formula, which truncates instead).
        - Raw: v itself when v <= 100, else -1 (unknown); `negate` and alpha are ignored. */
    enum class MapMode : std::uint8_t
    {
        Trinary,  ///< free / occupied / unknown by the thresholds
        Scale,    ///< occupancy probability in between the thresholds, scaled to [1, 99]
        Raw       ///< pixel value is the occupancy value
    };

    /** \brief Name of a map mode as written in the YAML: "trinary", "scale" or "raw". */
    const char *toString(MapMode mode);

    /** \brief The YAML fields of a ROS map_server map. */
    struct MapMetadata
    {
        /** \brief Image file name as written in the YAML (relative to the YAML's folder unless absolute). */
        std::string image;
        /** \brief Cell size [m/cell], > 0. */
        double resolution{0.05};
        /** \brief Origin (x [m], y [m], yaw [rad]) of the lower-left pixel. Only yaw 0 is supported. */
        double originX{0.0};
        double originY{0.0};
        double originYaw{0.0};
        bool negate{false};
        /** \brief In [0, 1], greater than freeThresh. */
        double occupiedThresh{0.65};
        /** \brief In [0, 1], smaller than occupiedThresh. */
        double freeThresh{0.196};
        MapMode mode{MapMode::Trinary};
    };

    /** \brief A map_server map in memory.

        `data` follows nav_msgs/OccupancyGrid: -1 unknown, 0 free, 100 occupied, values in between
        (mode scale / raw) are occupancy in percent. Row-major with y = 0 the bottom row (the image's
        last row), as GridGeometry. */
    struct MapFile
    {
        GridGeometry geometry;
        std::vector<std::int8_t> data;
        MapMetadata meta;

        /** \brief State of a cell from its value v: -1 (or any value outside 0..100) Unknown, 0 Free, 100 Occupied
            whatever the thresholds. A value in 1..99 (scale and raw maps only) is read as p = v / 100: Occupied when
            p > meta.occupiedThresh, Free when p < meta.freeThresh, Unknown otherwise. \a index must be inside the
            grid. */
        CellState state(const Index &index) const;
        /** \brief Number of cells in state \a s (by state()). */
        std::size_t count(CellState s) const;
    };

    /** \brief Load a map_server YAML and its PGM (P5/P2) or PNG image (grey, grey+alpha, RGB, RGBA, palette).

        Required fields: `image`, `resolution`, `origin` ([x, y, yaw], yaw must be 0), `occupied_thresh`,
        `free_thresh` (as map_server). Optional: `negate` (0/1/true/false, default 0), `mode` (trinary, scale, raw;
        default trinary). Other fields are ignored. Image row 0 becomes grid row height - 1; the geometry's origin is
        (origin x, origin y).
        \throw FileError naming the file, field and value on any problem: missing file, malformed YAML, missing or
        invalid field (wrong type, resolution <= 0, non-finite origin, origin not 3 numbers, non-zero yaw,
        thresholds outside [0, 1] or free >= occupied, unknown mode), missing image. Errors inside the image (bad
        magic, truncated, header/size mismatch, corrupt PNG) are reported as by readImage(), naming the image
        file. */
    MapFile loadMap(const std::string &yamlPath);

    /** \brief Write \a map as `yamlPath` plus a trinary P5 PGM in the same folder named after the YAML
        (`x.yaml` -> `x.pgm`; map.meta.image is not used, so saving a loaded map never overwrites its source
        image). Cells are written by state(): 254 free, 0 occupied, 205 unknown, with negate 0, thresholds
        0.65 / 0.196 and mode trinary; the resolution and origin are written so that they reload bit-identical.
        Loading the result gives the same geometry and, for trinary data, the same data. The image is written first,
        then the YAML, each through writeFileAtomically(), so no half-written map is left behind.
        \throw InvalidArgument when the map is inconsistent (size not positive, data.size() != cell count,
        resolution not positive, origin not finite).
        \throw FileError when a file cannot be written. */
    void saveMap(const std::string &yamlPath, const MapFile &map);

    /** \brief Load a label layer: a YAML (`image`, `resolution`, `origin` [x, y, 0], `regions: [{id, name, type}]`)
        and a 16-bit P5 PGM of region ids (0 = none; row 0 at the top). `name` is optional (default empty); `type`
        is parsed by placeTypeFromString(). Regions are returned sorted by id.
        \throw FileError naming the file, field and value: the map-level field errors of loadMap(), `regions`
        missing or not a list, an entry not a mapping, id not an integer in [1, 65535] or duplicated, unknown type,
        an id in the image that no region lists; image errors as readPgm16(). */
    LabelMap loadLabelMap(const std::string &yamlPath);

    /** \brief Write a label layer: `yamlPath` plus a 16-bit PGM named after it (`x.yaml` -> `x.pgm`), atomically as
        saveMap. Loading the result gives the same geometry, cells and regions (sorted by id).
        \throw InvalidArgument when the layer is inconsistent (size, cells.size(), duplicate or out-of-range ids,
        cell ids that no region lists).
        \throw FileError when a file cannot be written. */
    void saveLabelMap(const std::string &yamlPath, const LabelMap &labels);
}  // namespace srm

#endif
