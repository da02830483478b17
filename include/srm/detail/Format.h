/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_DETAIL_FORMAT_H
#define SRM_DETAIL_FORMAT_H

#include <string>
#include <vector>

namespace srm
{
    namespace detail
    {
        /** \brief The shortest decimal form of \a v that reads back as \a v ("0.6", not "0.59999999999999998"; at
            least 6 significant digits tried first), "nan" and "inf" as a stream writes them. For messages. */
        std::string formatNumber(double v);

        /** \brief Unless \a ok: throw InvalidArgument "<what> = <value> must be <range>" (the options' validate()
            methods name the field, its value and the rule). */
        void require(bool ok, const std::string &what, double value, const char *range);

        /** \brief \a names joined by ", " (the "known: ..." lists of error messages). */
        std::string joinNames(const std::vector<std::string> &names);
    }  // namespace detail
}  // namespace srm

#endif
