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
    /** \brief Pixel interpretation of a map_server map (its `mode` field). */
    enum class MapMode : std::uint8_t
    {
        Trinary,  ///< free / occupied / unknown by the thresholds
        Scale,    ///< occupancy probability in between the thresholds, scaled to [0, 100]
        Raw       ///< pixel value is the occupancy value
    };

    /** \brief The YAML fields of a ROS map_server map. */
    struct MapMetadata
    {
        /** \brief Image file name as written in the YAML (relative to the YAML's folder unless absolute). */
        std::string image;
        double resolution{0.05};
        /** \brief Origin (x [m], y [m], yaw [rad]) of the lower-left pixel. Only yaw 0 is supported. */
        double originX{0.0};
        double originY{0.0};
        double originYaw{0.0};
        bool negate{false};
        double occupiedThresh{0.65};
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

        /** \brief State of a cell by the map's thresholds: unknown (-1), occupied (>= occupiedThresh*100),
            free (<= freeThresh*100), unknown otherwise. */
        CellState state(const Index &index) const;
        /** \brief Counts of free, occupied and unknown cells. */
        std::size_t count(CellState s) const;
    };

    /** \brief Load a map_server YAML and its PGM (P5/P2) or PNG image.
        \throw FileError naming the file, field and value on any problem (missing file, malformed YAML,
        missing or invalid field, bad image magic, truncated image, header/size mismatch, unknown mode,
        non-zero origin yaw). */
    MapFile loadMap(const std::string &yamlPath);

    /** \brief Write \a map as `yamlPath` plus a trinary P5 PGM next to it (254 free, 0 occupied, 205 unknown),
        named after the YAML (`x.yaml` -> `x.pgm`) unless map.meta.image is set. Files are written to a temporary
        name and renamed, so no half-written map is left behind.
        \throw FileError when a file cannot be written. */
    void saveMap(const std::string &yamlPath, const MapFile &map);

    /** \brief Load a label layer: a YAML (`image`, `resolution`, `origin`, `regions: [{id, name, type}]`)
        and a 16-bit P5 PGM of region ids (0 = none; row 0 at the top).
        \throw FileError naming the file, field and value. */
    LabelMap loadLabelMap(const std::string &yamlPath);

    /** \brief Write a label layer (YAML + 16-bit PGM), atomically as saveMap.
        \throw FileError when a file cannot be written. */
    void saveLabelMap(const std::string &yamlPath, const LabelMap &labels);
}  // namespace srm

#endif
