/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the exploration strategies' helpers (planners/ExplorationStrategy.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <ompl/util/Console.h>

#include "common.h"
#include "field_names.h"
#include "srm/Exceptions.h"
#include "srm/evaluation/Exploration.h"
#include "srm/evaluation/ReferenceTour.h"
#include "srm/evaluation/Render.h"
#include "srm/planners/ExplorationStrategy.h"

namespace srm::python
{
    using namespace pybind11::literals;
    using namespace srm::evaluation;

    namespace
    {
    }  // namespace

    void initStrategies(py::module_ &m)
    {
        m.def("strategy_names", &planners::strategyNames, "The strategies ExplorationOptions.strategy knows.");

        auto matrix = [](const py::array_t<double, py::array::c_style | py::array::forcecast> &a) {
            if (a.ndim() != 2 || a.shape(0) != a.shape(1))
                throw InvalidArgument("distances: expected a square (n, n) array");
            const auto n = static_cast<std::size_t>(a.shape(0));
            auto v = a.unchecked<2>();
            std::vector<std::vector<double>> d(n, std::vector<double>(n));
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j)
                {
                    const double x = v(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j));
                    if (!std::isfinite(x) || x < 0.0)
                        throw InvalidArgument("distances[" + std::to_string(i) + ", " + std::to_string(j) +
                                              "] = " + std::to_string(x) + ": expected finite and >= 0");
                    d[i][j] = x;
                }
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < i; ++j)
                    if (std::abs(d[i][j] - d[j][i]) > 1e-9 * std::max(1.0, std::abs(d[i][j])))
                        throw InvalidArgument("distances: not symmetric at [" + std::to_string(i) + ", " +
                                              std::to_string(j) + "]");
            return d;
        };

        m.def(
            "tsp_order",
            [matrix](const py::array_t<double, py::array::c_style | py::array::forcecast> &distances) {
                const auto d = matrix(distances);
                return planners::tspOrder(d.size(), [&](std::size_t i, std::size_t j) { return d[i][j]; });
            },
            "distances"_a,
            "Open TSP path from node 0 over a symmetric (n, n) distance matrix: nearest neighbour, then 2-opt. "
            "Returns a permutation of 0..n-1 beginning with 0.");
        m.def(
            "tour_length",
            [matrix](const std::vector<std::size_t> &order,
                     const py::array_t<double, py::array::c_style | py::array::forcecast> &distances) {
                const auto d = matrix(distances);
                for (std::size_t i : order)
                    if (i >= d.size())
                        throw InvalidArgument("order: node " + std::to_string(i) + " out of range for " +
                                              std::to_string(d.size()) + " nodes");
                return planners::tourLength(order, [&](std::size_t i, std::size_t j) { return d[i][j]; });
            },
            "order"_a, "distances"_a, "Length of the open path visiting `order`.");
    }
}  // namespace srm::python
