/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Shared helpers of the _srm module (pybind11 bindings).
#ifndef SRM_PYTHON_COMMON_H
#define SRM_PYTHON_COMMON_H

#include <cstddef>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "srm/GridGeometry.h"
#include "srm/RoadMap.h"

namespace srm::python
{
    namespace py = pybind11;

    void initCore(py::module_ &m);
    void initEvaluation(py::module_ &m);
    void initSemantic(py::module_ &m);
    void initExplorationModule(py::module_ &m);

    /** \brief A segment checker made in C++ (makeGridSegmentChecker() or a recorder's), handed around in Python.
        Whoever creates one keeps what it refers to alive (py::keep_alive). */
    struct SegmentCheckerHandle
    {
        SegmentChecker check;
    };

    /** \brief A (height, width) numpy array, row 0 = the grid's bottom row (y = 0), filled by value(linearIndex). */
    template <typename T, typename F>
    py::array_t<T> gridArray(const GridGeometry &geometry, F &&value)
    {
        py::array_t<T> out({static_cast<py::ssize_t>(geometry.height), static_cast<py::ssize_t>(geometry.width)});
        T *data = out.mutable_data();
        const std::size_t n = geometry.cellCount();
        for (std::size_t i = 0; i < n; ++i)
            data[i] = value(i);
        return out;
    }

    /** \brief Check that \a a has shape (height, width) of \a geometry. @throw InvalidArgument otherwise. */
    void checkGridShape(const GridGeometry &geometry, const py::array &a, const char *what);
}  // namespace srm::python

#endif
