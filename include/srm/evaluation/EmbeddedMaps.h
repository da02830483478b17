/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EMBEDDED_MAPS_H
#define SRM_EVALUATION_EMBEDDED_MAPS_H

#include <string>
#include <vector>

#include "srm/evaluation/MapSpec.h"

namespace srm::evaluation
{
    /** \brief Names of the test maps compiled into the library ("map1" .. "map4", the paper's Table I), sorted. */
    std::vector<std::string> embeddedMapNames();

    /** \brief True when \a name (with or without ".yaml") is an embedded map. */
    bool isEmbeddedMap(const std::string &name);

    /** \brief YAML source of an embedded map (see MapSpec for the format).
        \throw InvalidArgument naming the known maps when \a name is unknown. */
    const std::string &embeddedMapSource(const std::string &name);

    /** \brief Parsed and validated spec of an embedded map; its source is "<name>.yaml".
        \throw InvalidArgument naming the known maps when \a name is unknown. */
    MapSpec embeddedMapSpec(const std::string &name);

    /** \brief An embedded map rendered at \a resolution [m/cell] (see renderMap).
        \throw InvalidArgument when \a name is unknown or \a resolution invalid. */
    RenderedMap renderEmbeddedMap(const std::string &name, double resolution = 0.05);
}  // namespace srm::evaluation

#endif
