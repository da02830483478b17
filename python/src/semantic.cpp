/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the frontier detectors (FrontierDetector.h) and the semantic map's labellers (SemanticMap.h).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.h"
#include "field_names.h"
#include "srm/Exceptions.h"
#include "srm/FrontierDetector.h"
#include "srm/LabelMap.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/SemanticMap.h"

namespace srm::python
{
    using namespace pybind11::literals;

    namespace
    {
        py::array_t<std::int32_t> cellsArray(const std::vector<Index> &cells)
        {
            py::array_t<std::int32_t> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < cells.size(); ++i)
            {
                a(static_cast<py::ssize_t>(i), 0) = cells[i].x();
                a(static_cast<py::ssize_t>(i), 1) = cells[i].y();
            }
            return out;
        }

        void initFrontiers(py::module_ &m)
        {
            py::enum_<FrontierMethod>(m, "FrontierMethod")
                .value("Srm", FrontierMethod::Srm)
                .value("SrmUnpruned", FrontierMethod::SrmUnpruned)
                .value("Wavefront", FrontierMethod::Wavefront)
                .value("Naive", FrontierMethod::Naive);
            m.def(
                "frontier_method_name", [](FrontierMethod method) { return toString(method); }, "method"_a,
                "Short name: 'srm', 'srm-unpruned', 'wfd' or 'naive'.");

            py::enum_<ReopenPolicy>(m, "ReopenPolicy")
                .value("TrackGrid", ReopenPolicy::TrackGrid)
                .value("Notified", ReopenPolicy::Notified)
                .value("Never", ReopenPolicy::Never);

            const FrontierOptions f0;
            py::class_<FrontierOptions>(m, "FrontierOptions", "Settings of the frontier detectors.")
                .def(py::init([](std::size_t minClusterSize, Connectivity frontierConnectivity,
                                 Connectivity clusterConnectivity, double scopeRadius, int rays, bool pruning,
                                 ReopenPolicy reopen) {
                         FrontierOptions o;
                         o.minClusterSize = minClusterSize;
                         o.frontierConnectivity = frontierConnectivity;
                         o.clusterConnectivity = clusterConnectivity;
                         o.scopeRadius = scopeRadius;
                         o.rays = rays;
                         o.pruning = pruning;
                         o.reopen = reopen;
                         return o;
                     }),
                     py::kw_only(), "min_cluster_size"_a = f0.minClusterSize,
                     "frontier_connectivity"_a = f0.frontierConnectivity,
                     "cluster_connectivity"_a = f0.clusterConnectivity, "scope_radius"_a = f0.scopeRadius,
                     "rays"_a = f0.rays, "pruning"_a = f0.pruning, "reopen"_a = f0.reopen)
                .def_readwrite("min_cluster_size", &FrontierOptions::minClusterSize, "[cells], >= 1.")
                .def_readwrite("frontier_connectivity", &FrontierOptions::frontierConnectivity)
                .def_readwrite("cluster_connectivity", &FrontierOptions::clusterConnectivity)
                .def_readwrite("scope_radius", &FrontierOptions::scopeRadius, "SRM: ray-casting radius [m], > 0.")
                .def_readwrite("rays", &FrontierOptions::rays, "SRM: rays per vertex; 0 = automatic.")
                .def_readwrite("pruning", &FrontierOptions::pruning, "SRM: close vertices that see no frontier.")
                .def_readwrite("reopen", &FrontierOptions::reopen)
                .def(
                    "validate",
                    [](const FrontierOptions &o) { withPythonFieldNames(false, [&] { o.validate(); }); },
                    "Raise InvalidArgument (a ValueError) naming the first invalid field.");

            py::class_<FrontierCluster>(m, "FrontierCluster", "A connected set of frontier cells.")
                .def_property_readonly(
                    "cells", [](const FrontierCluster &c) { return cellsArray(c.cells); },
                    "int32 (k, 2): cells (x = column, y = row from the bottom), in flood-fill order.")
                .def_readonly("centroid", &FrontierCluster::centroid, "Mean of the cell centres [m].")
                .def_readonly("vertices", &FrontierCluster::vertices, "SRM: road-map vertices that see it.")
                .def("size", &FrontierCluster::size)
                .def("__len__", &FrontierCluster::size);

            py::class_<FrontierStats>(m, "FrontierStats")
                .def_readonly("cells_visited", &FrontierStats::cellsVisited)
                .def_readonly("vertices_checked", &FrontierStats::verticesChecked)
                .def_readonly("vertices_closed", &FrontierStats::verticesClosed)
                .def_readonly("vertices_reopened", &FrontierStats::verticesReopened)
                .def_readonly("vertices_rechecked", &FrontierStats::verticesRechecked)
                .def_readonly("changed_cells", &FrontierStats::changedCells)
                .def_readonly("frontier_cells", &FrontierStats::frontierCells)
                .def_readonly("clusters_discarded", &FrontierStats::clustersDiscarded)
                .def_readonly("time", &FrontierStats::time);

            py::class_<FrontierResult>(m, "FrontierResult", "Output of one detection.")
                .def_readonly("clusters", &FrontierResult::clusters, "List of FrontierCluster.")
                .def_property_readonly(
                    "vertex_gain",
                    [](const FrontierResult &r) {
                        return py::array_t<double>(static_cast<py::ssize_t>(r.vertexGain.size()),
                                                   r.vertexGain.data());
                    },
                    "SRM: information gain per road-map vertex, float64 (n,); empty for the baselines.")
                .def_readonly("stats", &FrontierResult::stats)
                .def("cell_count", &FrontierResult::cellCount)
                .def(
                    "linear_cells",
                    [](const FrontierResult &r, const GridGeometry &geometry) {
                        const auto cells = r.linearCells(geometry);
                        py::array_t<std::int64_t> out(static_cast<py::ssize_t>(cells.size()));
                        auto *data = out.mutable_data();
                        for (std::size_t i = 0; i < cells.size(); ++i)
                            data[i] = static_cast<std::int64_t>(cells[i]);
                        return out;
                    },
                    "geometry"_a, "Linear indices of all cluster cells, ascending, int64.")
                .def(
                    "labels",
                    [](const FrontierResult &r, const GridGeometry &geometry) {
                        py::array_t<std::int32_t> out(
                            {static_cast<py::ssize_t>(geometry.height), static_cast<py::ssize_t>(geometry.width)});
                        auto a = out.mutable_unchecked<2>();
                        for (py::ssize_t y = 0; y < a.shape(0); ++y)
                            for (py::ssize_t x = 0; x < a.shape(1); ++x)
                                a(y, x) = 0;
                        for (std::size_t k = 0; k < r.clusters.size(); ++k)
                            for (const Index &c : r.clusters[k].cells)
                                if (geometry.contains(c))
                                    a(c.y(), c.x()) = static_cast<std::int32_t>(k + 1);
                        return out;
                    },
                    "geometry"_a, "int32 (height, width), row 0 = bottom: 0 = no frontier, k + 1 = cluster k.")
                .def("__len__", [](const FrontierResult &r) { return r.clusters.size(); });

            // Detectors keep state between calls and are not thread-safe: one per grid and road map.
            py::class_<FrontierDetector>(m, "_FrontierDetector")
                .def(
                    "detect",
                    [](FrontierDetector &d, const OccupancyGrid &grid, RoadMap &roadMap, const Position &robot) {
                        return d.detect(grid, roadMap, robot);
                    },
                    "grid"_a, "road_map"_a, "robot"_a = Position(0.0, 0.0), py::call_guard<py::gil_scoped_release>(),
                    "Frontier clusters of the grid (the SRM detector writes the road map's open flags and gains).")
                .def("notify_changed", &FrontierDetector::notifyChanged, "min"_a, "max"_a)
                .def("reset", &FrontierDetector::reset)
                .def_property_readonly("name", &FrontierDetector::name)
                .def_property_readonly("options", &FrontierDetector::options);
            py::class_<SrmFrontierDetector, FrontierDetector>(m, "_SrmFrontierDetector")
                .def(py::init<const FrontierOptions &>(), "options"_a = FrontierOptions())
                .def_static("ray_count", &SrmFrontierDetector::rayCount, "options"_a, "resolution"_a)
                .def_static(
                    "scope_cells",
                    [](const OccupancyGrid &grid, const Position &position, const FrontierOptions &options) {
                        return cellsArray(SrmFrontierDetector::scopeCells(grid, position, options));
                    },
                    "grid"_a, "position"_a, "options"_a = FrontierOptions(),
                    "int32 (k, 2): the cells the rays from `position` reach.");
            py::class_<NaiveFrontierDetector, FrontierDetector>(m, "_NaiveFrontierDetector")
                .def(py::init<const FrontierOptions &>(), "options"_a = FrontierOptions());
            py::class_<WavefrontFrontierDetector, FrontierDetector>(m, "_WavefrontFrontierDetector")
                .def(py::init<const FrontierOptions &>(), "options"_a = FrontierOptions());
            m.def(
                "create_frontier_detector",
                [](FrontierMethod method, const FrontierOptions &options) {
                    return withPythonFieldNames(false, [&] { return createFrontierDetector(method, options); });
                },
                "method"_a = FrontierMethod::Srm, "options"_a = FrontierOptions(),
                "A detector of `method` with `options`. Raises InvalidArgument naming an invalid field.");
        }

        void initLabellers(py::module_ &m)
        {
            py::class_<PlaceLabel>(m, "PlaceLabel", "Semantic label of a place: type and region id.")
                .def(py::init([](PlaceType type, int regionId) { return PlaceLabel{type, regionId}; }),
                     "type"_a = PlaceType::Room, "region_id"_a = 0)
                .def_readwrite("type", &PlaceLabel::type)
                .def_readwrite("region_id", &PlaceLabel::regionId)
                .def("__eq__",
                     [](const PlaceLabel &a, const PlaceLabel &b) {
                         return a.type == b.type && a.regionId == b.regionId;
                     })
                .def("__repr__", [](const PlaceLabel &l) {
                    return std::string("PlaceLabel(type=") +
                           (l.type == PlaceType::Room ? "PlaceType.Room" : "PlaceType.Connection") +
                           ", region_id=" + std::to_string(l.regionId) + ")";
                });

            const GeometricLabellerOptions g0;
            py::class_<GeometricLabellerOptions>(m, "GeometricLabellerOptions",
                                                 "Settings of the geometric labeller (room segmentation).")
                .def(py::init([](unsigned int updateEvery, double doorWidth, double minRegionArea,
                                 double corridorWidth, double corridorElongation, unsigned int connectionDegree) {
                         GeometricLabellerOptions o;
                         o.updateEvery = updateEvery;
                         o.doorWidth = doorWidth;
                         o.minRegionArea = minRegionArea;
                         o.corridorWidth = corridorWidth;
                         o.corridorElongation = corridorElongation;
                         o.connectionDegree = connectionDegree;
                         return o;
                     }),
                     py::kw_only(), "update_every"_a = g0.updateEvery, "door_width"_a = g0.doorWidth,
                     "min_region_area"_a = g0.minRegionArea, "corridor_width"_a = g0.corridorWidth,
                     "corridor_elongation"_a = g0.corridorElongation, "connection_degree"_a = g0.connectionDegree)
                .def_readwrite("update_every", &GeometricLabellerOptions::updateEvery, ">= 1.")
                .def_readwrite("door_width", &GeometricLabellerOptions::doorWidth, "[m], > 0.")
                .def_readwrite("min_region_area", &GeometricLabellerOptions::minRegionArea, "[m^2], >= 0.")
                .def_readwrite("corridor_width", &GeometricLabellerOptions::corridorWidth, "[m], > 0.")
                .def_readwrite("corridor_elongation", &GeometricLabellerOptions::corridorElongation, "> 1.")
                .def_readwrite("connection_degree", &GeometricLabellerOptions::connectionDegree, "0 = off, >= 2.")
                .def(
                    "validate",
                    [](const GeometricLabellerOptions &o) { withPythonFieldNames(false, [&] { o.validate(); }); },
                    "Raise InvalidArgument (a ValueError) naming the first invalid field.");

            py::class_<SemanticLabeller>(m, "_SemanticLabeller")
                .def("update", &SemanticLabeller::update, "grid"_a, py::call_guard<py::gil_scoped_release>())
                .def("label_at", &SemanticLabeller::labelAt, "position"_a)
                .def_property_readonly("name", &SemanticLabeller::name);

            py::class_<GroundTruthLabeller, SemanticLabeller>(m, "_GroundTruthLabeller")
                .def(py::init([](const LabelMap &labels, double rate, std::uint64_t seed) {
                         return new GroundTruthLabeller(labels, rate, static_cast<std::uint_fast32_t>(seed));
                     }),
                     "labels"_a, "misclassification_rate"_a = 0.0, "seed"_a = 1);

            py::class_<GeometricLabeller, SemanticLabeller>(m, "_GeometricLabeller")
                .def(py::init([](const GeometricLabellerOptions &options) {
                         return withPythonFieldNames(false, [&] { return new GeometricLabeller(options); });
                     }),
                     "options"_a = GeometricLabellerOptions())
                .def("segment", &GeometricLabeller::segment, "grid"_a, py::call_guard<py::gil_scoped_release>())
                .def(
                    "labels", [](const GeometricLabeller &l) { return l.labels(); },
                    "The current segmentation (a copy): region id per cell with its region table.");

            m.def("classify_regions", &classifyRegions, "grid"_a, "regions"_a,
                  "options"_a = GeometricLabellerOptions(),
                  "Room or connection for each region of a segmentation, by the geometric labeller's shape rule.");
        }
    }  // namespace

    void initSemantic(py::module_ &m)
    {
        initFrontiers(m);
        initLabellers(m);
    }
}  // namespace srm::python
