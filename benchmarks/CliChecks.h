/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_BENCHMARKS_CLI_CHECKS_H
#define SRM_BENCHMARKS_CLI_CHECKS_H

#include <string>

#include <CLI/CLI.hpp>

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
    }  // namespace benchmarks
}  // namespace srm

#endif
