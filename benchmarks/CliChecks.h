/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_BENCHMARKS_CLI_CHECKS_H
#define SRM_BENCHMARKS_CLI_CHECKS_H

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <system_error>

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

        /** \brief CLI11 transform of an integer option: digits only, read in base 10 and within [\a lo, \a hi];
            the text is then rewritten without leading zeros (CLI11 itself would read "010" as octal 8 and "-3"
            into an unsigned as a huge number). Use with Option::transform(). */
        inline CLI::Validator integerIn(unsigned long long lo, unsigned long long hi)
        {
            const std::string range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
            return CLI::Validator(
                [lo, hi, range](std::string &v)
                {
                    unsigned long long n = 0;
                    const char *end = v.data() + v.size();
                    const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
                    const auto r = std::from_chars(v.data(), end, n);
                    if (!digits || r.ec != std::errc() || r.ptr != end || n < lo || n > hi)
                        return "expected an integer " + range + ", got '" + v + "'";
                    v = std::to_string(n);
                    return std::string();
                },
                range);
        }

        /** \brief CLI11 transform of a number option: the whole text a finite number (read by std::strtod, as
            std::stod reads it), above \a lo (or equal unless \a openLo) and below \a hi (or equal unless \a openHi);
            the text is then rewritten in hexadecimal notation ("%a"), which CLI11's own conversion reads back exactly
            (it reads through long double, which rounds a few decimals such as 0.002877 to another double, and it
            takes "nan" and "inf"). Use with Option::transform(). */
        inline CLI::Validator finiteNumber(double lo, double hi = std::numeric_limits<double>::infinity(),
                                           bool openLo = false, bool openHi = false)
        {
            auto text = [](double x)
            {
                char buf[32];
                std::snprintf(buf, sizeof buf, "%g", x);
                return std::string(buf);
            };
            const std::string range = std::isinf(hi) ? (openLo ? "> " : ">= ") + text(lo)
                                                     : std::string("in ") + (openLo ? "(" : "[") + text(lo) + ", " +
                                                           text(hi) + (openHi ? ")" : "]");
            return CLI::Validator(
                [lo, hi, openLo, openHi, range](std::string &v)
                {
                    const char *begin = v.c_str();
                    char *end = nullptr;
                    const double x = std::strtod(begin, &end);
                    const bool ok = !v.empty() && end == begin + v.size() && std::isfinite(x) &&
                                    (openLo ? x > lo : x >= lo) && (openHi ? x < hi : x <= hi);
                    if (!ok)
                        return "expected a finite number " + range + ", got '" + v + "'";
                    char buf[64];
                    std::snprintf(buf, sizeof buf, "%a", x);
                    v = buf;
                    return std::string();
                },
                range);
        }

        /** \brief CLI11 check of a file or folder name: not empty. */
        inline const CLI::Validator nonEmpty(
            [](std::string &v)
            { return v.empty() ? std::string("expected a file or folder name, got ''") : std::string(); },
            "PATH");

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
