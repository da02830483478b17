/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EXCEPTIONS_H
#define SRM_EXCEPTIONS_H

#include <stdexcept>
#include <string>

namespace srm
{
    /** \brief Base class of every exception the toolkit throws. */
    class Exception : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /** \brief A file could not be read or written, or its content is malformed.
        The message names the file, the field (when there is one) and the offending value. */
    class FileError : public Exception
    {
    public:
        FileError(const std::string &file, const std::string &field, const std::string &what)
          : Exception(file + (field.empty() ? std::string() : ": field '" + field + "'") + ": " + what)
          , file_(file)
          , field_(field)
        {
        }

        /** \brief The file concerned. */
        const std::string &file() const
        {
            return file_;
        }
        /** \brief The field concerned, or an empty string. */
        const std::string &field() const
        {
            return field_;
        }

    private:
        std::string file_;
        std::string field_;
    };

    /** \brief A parameter or argument has a value outside its valid range; the message names both. */
    class InvalidArgument : public Exception
    {
    public:
        using Exception::Exception;
    };
}  // namespace srm

#endif
