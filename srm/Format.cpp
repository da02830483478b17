/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#include "srm/detail/Format.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "srm/Exceptions.h"

namespace srm
{
    namespace detail
    {
        std::string formatNumber(double v)
        {
            std::string text;
            for (int precision = 6; precision <= 17; ++precision)
            {
                std::ostringstream s;
                s.precision(precision);
                s << v;
                text = s.str();
                if (!std::isfinite(v) || std::strtod(text.c_str(), nullptr) == v)
                    break;
            }
            return text;
        }

        void require(bool ok, const std::string &what, double value, const char *range)
        {
            if (!ok)
                throw InvalidArgument(what + " = " + formatNumber(value) + " must be " + range);
        }

        std::string joinNames(const std::vector<std::string> &names)
        {
            std::string out;
            for (const std::string &n : names)
                out += (out.empty() ? "" : ", ") + n;
            return out;
        }
    }  // namespace detail
}  // namespace srm
