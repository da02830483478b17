/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/LabelMap.h"

#include <algorithm>
#include <cctype>

namespace srm
{
    const char *toString(PlaceType type)
    {
        switch (type)
        {
            case PlaceType::Room:
                return "room";
            case PlaceType::Connection:
                return "connection";
        }
        return "room";
    }

    std::optional<PlaceType> placeTypeFromString(const std::string &s)
    {
        std::string lower(s);
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (lower == "room")
            return PlaceType::Room;
        if (lower == "connection" || lower == "corridor" || lower == "hall")
            return PlaceType::Connection;
        return std::nullopt;
    }
}  // namespace srm
