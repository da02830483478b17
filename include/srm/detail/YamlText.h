/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_DETAIL_YAML_TEXT_H
#define SRM_DETAIL_YAML_TEXT_H

#include <string>

namespace srm
{
    namespace detail
    {
        /** \brief A YAML double-quoted scalar holding \a s (quotes and backslashes escaped, control characters as
            \\xNN), for the files the toolkit writes (map YAMLs, label layers, snapshots). */
        std::string quoteYaml(const std::string &s);
    }  // namespace detail
}  // namespace srm

#endif
