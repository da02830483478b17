/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// The compiled module _srm; the Pythonic API is the pure-Python package `srm` on top of it.
#include "common.h"

PYBIND11_MODULE(_srm, m)
{
    m.doc() = "SRM toolkit bindings (internal; use the `srm` package)";
    srm::python::initCore(m);
    srm::python::initEvaluation(m);
    srm::python::initSemantic(m);
    srm::python::initExplorationModule(m);
    srm::python::initStrategies(m);
    srm::python::initReferenceTour(m);
    srm::python::initPlanning(m);
}
