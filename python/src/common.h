/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Shared helpers of the _srm module (pybind11 bindings).
#ifndef SRM_PYTHON_COMMON_H
#define SRM_PYTHON_COMMON_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "srm/Exceptions.h"
#include "srm/GridGeometry.h"
#include "srm/RoadMap.h"

namespace srm::python
{
    namespace py = pybind11;

    void initCore(py::module_ &m);
    void initEvaluation(py::module_ &m);
    void initSemantic(py::module_ &m);
    void initExplorationModule(py::module_ &m);
    void initStrategies(py::module_ &m);
    void initReferenceTour(py::module_ &m);
    void initPlanning(py::module_ &m);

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

    /** \brief (n, 2) array of positions [m]. */
    inline py::array_t<double> positionsArray(const std::vector<Position> &points)
    {
        py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            const auto k = static_cast<py::ssize_t>(i);
            a(k, 0) = points[i].x();
            a(k, 1) = points[i].y();
        }
        return out;
    }

    /** \brief (height, width) bool array of per-cell flags. */
    inline py::array_t<bool> flagGrid(const GridGeometry &geometry, const std::vector<std::uint8_t> &flags)
    {
        if (flags.size() != geometry.cellCount())
            throw InvalidArgument("internal: " + std::to_string(flags.size()) + " flags for " +
                                  std::to_string(geometry.cellCount()) + " cells");
        return gridArray<bool>(geometry, [&](std::size_t i) { return flags[i] != 0; });
    }
}  // namespace srm::python

#endif
