/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the reference tour (evaluation/ReferenceTour.h).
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
        /** The reference tour with the grid its per-cell flags refer to. */
        struct ReferenceTourWithGrid
        {
            ReferenceTour result;
            GridGeometry geometry;
        };
    }  // namespace

    void initReferenceTour(py::module_ &m)
    {
        const ReferenceTourOptions o0;
        py::class_<ReferenceTourOptions>(m, "ReferenceTourOptions", "Parameters of reference_tour().")
            .def(py::init([](double robotRadius, double sensorRange, int beams, double viewpointSpacing,
                             double coverageTarget, bool computePath, int improvementRounds) {
                     ReferenceTourOptions o;
                     o.robotRadius = robotRadius;
                     o.sensorRange = sensorRange;
                     o.beams = beams;
                     o.viewpointSpacing = viewpointSpacing;
                     o.coverageTarget = coverageTarget;
                     o.computePath = computePath;
                     o.improvementRounds = improvementRounds;
                     return o;
                 }),
                 py::kw_only(), "robot_radius"_a = o0.robotRadius, "sensor_range"_a = o0.sensorRange,
                 "beams"_a = o0.beams, "viewpoint_spacing"_a = o0.viewpointSpacing,
                 "coverage_target"_a = o0.coverageTarget, "compute_path"_a = o0.computePath,
                 "improvement_rounds"_a = o0.improvementRounds)
            .def_static("from_laser", &ReferenceTourOptions::fromLaser, "laser"_a, "robot_radius"_a = 0.2)
            .def_readwrite("robot_radius", &ReferenceTourOptions::robotRadius, "[m], >= 0.")
            .def_readwrite("sensor_range", &ReferenceTourOptions::sensorRange, "[m], > 0.")
            .def_readwrite("beams", &ReferenceTourOptions::beams, "Rays per viewpoint; 0 = automatic.")
            .def_readwrite("viewpoint_spacing", &ReferenceTourOptions::viewpointSpacing, "[m], > 0.")
            .def_readwrite("coverage_target", &ReferenceTourOptions::coverageTarget, "In (0, 1].")
            .def_readwrite("compute_path", &ReferenceTourOptions::computePath)
            .def_readwrite("improvement_rounds", &ReferenceTourOptions::improvementRounds,
                           "Rounds of local search after the construction, >= 0.")
            .def(
                "validate", [](const ReferenceTourOptions &o) { withPythonFieldNames(false, [&] { o.validate(); }); },
                "Raise InvalidArgument (a ValueError) naming the first invalid field.");

        py::class_<ReferenceTourWithGrid>(m, "ReferenceTour", "The reference tour: a full-knowledge reference path length.")
            .def_property_readonly(
                "viewpoints", [](const ReferenceTourWithGrid &t) { return positionsArray(t.result.viewpoints); },
                "float64 (k, 2) [m] in visiting order; row 0 is the start.")
            .def_property_readonly(
                "viewpoint_cells",
                [](const ReferenceTourWithGrid &t) {
                    const auto &cells = t.result.viewpointCells;
                    py::array_t<std::int32_t> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
                    auto a = out.mutable_unchecked<2>();
                    for (std::size_t i = 0; i < cells.size(); ++i)
                    {
                        a(static_cast<py::ssize_t>(i), 0) = cells[i].x();
                        a(static_cast<py::ssize_t>(i), 1) = cells[i].y();
                    }
                    return out;
                },
                "int32 (k, 2) cells (x = column, y = row from the bottom).")
            .def_property_readonly("tour_length", [](const ReferenceTourWithGrid &t) { return t.result.tourLength; },
                                   "Length of the open tour [m].")
            .def_property_readonly(
                "path", [](const ReferenceTourWithGrid &t) { return positionsArray(t.result.path); },
                "float64 (m, 2): the tour along grid paths [m] (empty unless compute_path).")
            .def_property_readonly("coverage", [](const ReferenceTourWithGrid &t) { return t.result.coverage; })
            .def_property_readonly(
                "seen", [](const ReferenceTourWithGrid &t) { return flagGrid(t.geometry, t.result.seen); },
                "bool (height, width): reachable free cells seen from the viewpoints.")
            .def_property_readonly("geometry", [](const ReferenceTourWithGrid &t) { return t.geometry; })
            .def_property_readonly("reachable_cells", [](const ReferenceTourWithGrid &t) { return t.result.reachableCells; })
            .def_property_readonly("seen_cells", [](const ReferenceTourWithGrid &t) { return t.result.seenCells; })
            .def_property_readonly("visible_cells", [](const ReferenceTourWithGrid &t) { return t.result.visibleCells; },
                                   "Reachable free cells any view could see (the coverage target's base).")
            .def_property_readonly("constructed_length",
                                   [](const ReferenceTourWithGrid &t) { return t.result.constructedLength; },
                                   "Length of the constructed tour before the local search [m].")
            .def_property_readonly("reachable_area", [](const ReferenceTourWithGrid &t) { return t.result.reachableArea; })
            .def_property_readonly("candidates", [](const ReferenceTourWithGrid &t) { return t.result.candidates; })
            .def_property_readonly("pruned_viewpoints",
                                   [](const ReferenceTourWithGrid &t) { return t.result.prunedViewpoints; })
            .def_property_readonly("two_opt_moves", [](const ReferenceTourWithGrid &t) { return t.result.twoOptMoves; })
            .def_property_readonly("seconds", [](const ReferenceTourWithGrid &t) { return t.result.seconds; })
            .def("__repr__", [](const ReferenceTourWithGrid &t) {
                return "ReferenceTour(tour_length=" + std::to_string(t.result.tourLength) +
                       ", viewpoints=" + std::to_string(t.result.viewpoints.size()) +
                       ", coverage=" + std::to_string(t.result.coverage) + ")";
            });

        m.def(
            "compute_reference_tour",
            [](const World &world, const Position &start, const ReferenceTourOptions &options) {
                return withPythonFieldNames(false, [&] {
                    py::gil_scoped_release release;
                    return ReferenceTourWithGrid{computeReferenceTour(world, start, options), world.geometry()};
                });
            },
            "world"_a, "start"_a, "options"_a = ReferenceTourOptions());
        m.def(
            "reachable_free_cells",
            [](const World &world, const Position &start, double robotRadius) {
                return flagGrid(world.geometry(), reachableFreeCells(world, start, robotRadius));
            },
            "world"_a, "start"_a, "robot_radius"_a = 0.2,
            "Free cells the robot could observe from where it can drive, bool (height, width).");
        m.def(
            "reachable_placement_cells",
            [](const World &world, const Position &start, double robotRadius) {
                return flagGrid(world.geometry(), reachablePlacementCells(world, start, robotRadius));
            },
            "world"_a, "start"_a, "robot_radius"_a = 0.2,
            "Cells where the disc fits, 8-connected to the start's cell, bool (height, width).");
        m.def("reachable_free_area", &reachableFreeArea, "world"_a, "start"_a, "robot_radius"_a = 0.2,
              "Area of reachable_free_cells() [m^2].");
        m.def(
            "grid_path_distances",
            [](const GridGeometry &geometry, const py::array_t<bool, py::array::c_style | py::array::forcecast> &p,
               const Index &source) {
                checkGridShape(geometry, p, "passable");
                std::vector<std::uint8_t> passable(static_cast<std::size_t>(p.size()));
                const bool *data = p.data();
                for (std::size_t i = 0; i < passable.size(); ++i)
                    passable[i] = data[i] ? 1 : 0;
                const std::vector<double> d = gridPathDistances(geometry, passable, source);
                return gridArray<double>(geometry, [&](std::size_t i) { return d[i]; });
            },
            "geometry"_a, "passable"_a, "source"_a,
            "8-connected Dijkstra distances [m] from cell `source` (x, y) over `passable` (height, width); "
            "inf where unreachable.");
    }
}  // namespace srm::python
