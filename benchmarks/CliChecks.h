/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_BENCHMARKS_CLI_CHECKS_H
#define SRM_BENCHMARKS_CLI_CHECKS_H

#include <string>

#include <CLI/CLI.hpp>

#include "srm/evaluation/EmbeddedMaps.h"

namespace srm
{
    namespace benchmarks
    {
        /** \brief CLI11 check of an unsigned option's text: digits only (CLI11 would read "-3" into an unsigned as
            a huge number). */
        inline const CLI::Validator nonNegativeInteger(
            [](std::string &v)
            {
                if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
                    return std::string("expected a non-negative integer, got '") + v + "'";
                return std::string();
            },
            "UINT");

        /** \brief CLI11 check of a map name: one of the embedded test maps (srm::evaluation::isEmbeddedMap()). */
        inline const CLI::Validator embeddedMap(
            [](std::string &m)
            {
                return srm::evaluation::isEmbeddedMap(m) ? std::string() : "unknown embedded map '" + m + "'";
            },
            "MAP");
    }  // namespace benchmarks
}  // namespace srm

#endif
