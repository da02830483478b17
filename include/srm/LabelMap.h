/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_LABEL_MAP_H
#define SRM_LABEL_MAP_H

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "srm/GridGeometry.h"

namespace srm
{
    /** \brief Semantic category of a place (paper Sec. IV-D). */
    enum class PlaceType : std::uint8_t
    {
        Room = 0,       ///< a room: explored first, in TSP order
        Connection = 1  ///< a place that connects rooms: corridor, hall
    };

    /** \brief Name of a place type: "room" or "connection". */
    const char *toString(PlaceType type);
    /** \brief Parse "room" or "connection" (also accepts "corridor" and "hall" for connection), ignoring case;
        nothing for any other text. */
    std::optional<PlaceType> placeTypeFromString(const std::string &s);

    /** \brief One labelled region (room or connection) of a label layer. */
    struct RegionInfo
    {
        /** \brief Region id, >= 1 (0 means "no region"). */
        int id{0};
        std::string name;
        PlaceType type{PlaceType::Room};
    };

    /** \brief Ground-truth label layer: a region id per cell plus the table of regions.

        Cell value 0 means "no region" (walls, outside). */
    struct LabelMap
    {
        GridGeometry geometry;
        /** \brief Region id per cell, row-major as in GridGeometry. */
        std::vector<std::uint16_t> cells;
        /** \brief The regions, in ascending id order. */
        std::vector<RegionInfo> regions;

        /** \brief Region id at a cell (0 when none or out of the grid). */
        int regionAt(const Index &index) const
        {
            return geometry.contains(index) ? cells[geometry.linear(index)] : 0;
        }

        /** \brief Region description of an id, or nullptr. */
        const RegionInfo *region(int id) const
        {
            for (const auto &r : regions)
                if (r.id == id)
                    return &r;
            return nullptr;
        }
    };
}  // namespace srm

#endif
