/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Validation messages with Python field names: the C++ messages name the C++ fields ("ExplorationOptions.
// maxDecisions must be >= 1"); the bindings append the Python attribute ("(Python: max_decisions)").
#ifndef SRM_PYTHON_FIELD_NAMES_H
#define SRM_PYTHON_FIELD_NAMES_H

#include <string>

#include "srm/Exceptions.h"

namespace srm::python
{
    /** \brief The Python attribute path of the field a C++ validation message names, or "" when it names none
        (e.g. "RobotModel.maxSpeed ..." -> "robot.max_speed" when \a nested, i.e. as a field of ExplorationOptions,
        else "max_speed"). */
    std::string pythonField(const std::string &message, bool nested);

    /** \brief \a e again, with " (Python: <field>)" appended when its message names a field. */
    [[noreturn]] void rethrowWithPythonField(const InvalidArgument &e, bool nested);

    /** \brief Run \a f; an InvalidArgument from it is raised again with the Python name of the field appended. */
    template <typename F>
    auto withPythonFieldNames(bool nested, F &&f) -> decltype(f())
    {
        try
        {
            return f();
        }
        catch (const InvalidArgument &e)
        {
            rethrowWithPythonField(e, nested);
        }
    }
}  // namespace srm::python

#endif
