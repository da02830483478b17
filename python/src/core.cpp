/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the core library: exceptions, geometry, laser scans, occupancy grid, map files, distance field,
// road map.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include "common.h"
#include "srm/DistanceField.h"
#include "srm/Exceptions.h"
#include "srm/LabelMap.h"
#include "srm/LaserScan.h"
#include "srm/MapIO.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"

namespace srm::python
{
    using namespace pybind11::literals;

    void checkGridShape(const GridGeometry &geometry, const py::array &a, const char *what)
    {
        if (a.ndim() != 2 || a.shape(0) != geometry.height || a.shape(1) != geometry.width)
            throw InvalidArgument(std::string(what) + ": expected an array of shape (height, width) = (" +
                                  std::to_string(geometry.height) + ", " + std::to_string(geometry.width) + ")");
    }

    namespace
    {
        void initExceptions(py::module_ &m)
        {
            // srm.FileError is an OSError (with .file and .field), srm.InvalidArgument a ValueError.
            static py::exception<FileError> fileError(m, "FileError", PyExc_OSError);
            static py::exception<InvalidArgument> invalidArgument(m, "InvalidArgument", PyExc_ValueError);
            static py::exception<Exception> error(m, "Error", PyExc_RuntimeError);
            py::register_exception_translator([](std::exception_ptr p) {
                try
                {
                    if (p)
                        std::rethrow_exception(p);
                }
                catch (const FileError &e)
                {
                    py::object instance = py::reinterpret_borrow<py::object>(fileError.ptr())(e.what());
                    instance.attr("file") = e.file();
                    instance.attr("field") = e.field();
                    PyErr_SetObject(fileError.ptr(), instance.ptr());
                }
                catch (const InvalidArgument &e)
                {
                    invalidArgument(e.what());
                }
                catch (const Exception &e)
                {
                    error(e.what());
                }
            });
        }

        void initTypes(py::module_ &m)
        {
            py::enum_<CellState>(m, "CellState")
                .value("Free", CellState::Free)
                .value("Occupied", CellState::Occupied)
                .value("Unknown", CellState::Unknown);

            py::enum_<Connectivity>(m, "Connectivity")
                .value("Four", Connectivity::Four)
                .value("Eight", Connectivity::Eight);

            py::class_<Pose2D>(m, "Pose2D")
                .def(py::init([](double x, double y, double yaw) { return Pose2D{x, y, yaw}; }), "x"_a = 0.0,
                     "y"_a = 0.0, "yaw"_a = 0.0)
                .def_readwrite("x", &Pose2D::x)
                .def_readwrite("y", &Pose2D::y)
                .def_readwrite("yaw", &Pose2D::yaw)
                .def("__repr__", [](const Pose2D &p) {
                    return "Pose2D(x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) +
                           ", yaw=" + std::to_string(p.yaw) + ")";
                });

            py::class_<GridGeometry>(m, "GridGeometry", "Placement of a grid: cell (x, y) is column x, row y from the "
                                                        "bottom; numpy grids are (height, width) with row 0 = bottom.")
                .def(py::init([](double resolution, const Position &origin, int width, int height) {
                         GridGeometry g;
                         g.resolution = resolution;
                         g.origin = origin;
                         g.width = width;
                         g.height = height;
                         return g;
                     }),
                     "resolution"_a = 0.05, "origin"_a = Position(0.0, 0.0), "width"_a = 0, "height"_a = 0)
                .def_readwrite("resolution", &GridGeometry::resolution)
                .def_readwrite("origin", &GridGeometry::origin)
                .def_readwrite("width", &GridGeometry::width)
                .def_readwrite("height", &GridGeometry::height)
                .def_property_readonly("cell_count", &GridGeometry::cellCount)
                .def_property_readonly("max_corner", &GridGeometry::maxCorner)
                .def("contains", &GridGeometry::contains, "index"_a)
                .def("world_to_cell", &GridGeometry::worldToCell, "position"_a)
                .def("cell_center", &GridGeometry::cellCenter, "index"_a)
                .def(py::self == py::self)
                .def(py::self != py::self)
                .def("__repr__", [](const GridGeometry &g) {
                    return "GridGeometry(resolution=" + std::to_string(g.resolution) + ", origin=(" +
                           std::to_string(g.origin.x()) + ", " + std::to_string(g.origin.y()) +
                           "), width=" + std::to_string(g.width) + ", height=" + std::to_string(g.height) + ")";
                });

            py::class_<LaserScan>(m, "LaserScan")
                .def(py::init<>())
                .def_readwrite("pose", &LaserScan::pose)
                .def_readwrite("angle_min", &LaserScan::angleMin)
                .def_readwrite("angle_increment", &LaserScan::angleIncrement)
                .def_readwrite("max_range", &LaserScan::maxRange)
                .def_property(
                    "ranges",
                    [](const LaserScan &s) {
                        return py::array_t<double>(static_cast<py::ssize_t>(s.ranges.size()), s.ranges.data());
                    },
                    [](LaserScan &s, const py::array_t<double, py::array::c_style | py::array::forcecast> &r) {
                        if (r.ndim() != 1)
                            throw InvalidArgument("ranges: expected a 1-D array");
                        s.ranges.assign(r.data(), r.data() + r.size());
                    },
                    "Ranges [m] as a float64 array (copy); inf = no return.");
        }

        void initOccupancyGrid(py::module_ &m)
        {
            py::class_<SensorModel>(m, "SensorModel")
                .def(py::init<>())
                .def_readwrite("prob_hit", &SensorModel::probHit)
                .def_readwrite("prob_miss", &SensorModel::probMiss)
                .def_readwrite("clamping_min", &SensorModel::clampingMin)
                .def_readwrite("clamping_max", &SensorModel::clampingMax)
                .def_readwrite("free_threshold", &SensorModel::freeThreshold)
                .def_readwrite("occupied_threshold", &SensorModel::occupiedThreshold)
                .def_readwrite("miss_margin", &SensorModel::missMargin,
                               "[m]: a returned beam does not clear the cells it enters this near its return.")
                .def("validate", &SensorModel::validate);

            py::class_<GainRays>(m, "GainRays")
                .def(py::init([](int beams, double fov, double yaw, double maxRange) {
                         return GainRays{beams, fov, yaw, maxRange};
                     }),
                     "beams"_a = 360, "fov"_a = 2.0 * M_PI, "yaw"_a = 0.0, "max_range"_a = 8.0)
                .def_readwrite("beams", &GainRays::beams)
                .def_readwrite("fov", &GainRays::fov)
                .def_readwrite("yaw", &GainRays::yaw)
                .def_readwrite("max_range", &GainRays::maxRange);

            py::class_<ScanUpdate>(m, "ScanUpdate")
                .def_readonly("cells_updated", &ScanUpdate::cellsUpdated)
                .def_readonly("state_changes", &ScanUpdate::stateChanges)
                .def_readonly("obstacle_changes", &ScanUpdate::obstacleChanges);

            py::class_<OccupancyGrid>(m, "_OccupancyGrid")
                .def(py::init<const GridGeometry &, const SensorModel &>(), "geometry"_a,
                     "sensor_model"_a = SensorModel())
                .def_static("from_map", &OccupancyGrid::fromMap, "map"_a, "sensor_model"_a = SensorModel())
                .def_property_readonly("geometry", &OccupancyGrid::geometry)
                .def_property_readonly("sensor_model", &OccupancyGrid::sensorModel)
                .def_property_readonly("scan_count", &OccupancyGrid::scanCount)
                .def("integrate_scan", &OccupancyGrid::integrateScan, "scan"_a)
                .def("entropy", &OccupancyGrid::entropy)
                .def("recompute_entropy", &OccupancyGrid::recomputeEntropy)
                .def("count", &OccupancyGrid::count, "state"_a)
                .def("information_gain", &OccupancyGrid::informationGain, "x"_a, "rays"_a = GainRays())
                .def("state", py::overload_cast<const Index &>(&OccupancyGrid::state, py::const_), "index"_a)
                .def("is_frontier", &OccupancyGrid::isFrontier, "index"_a, "connectivity"_a = Connectivity::Four)
                .def("update_cell", &OccupancyGrid::updateCell, "index"_a, "hit"_a)
                .def(
                    "states",
                    [](const OccupancyGrid &g) {
                        return gridArray<std::uint8_t>(
                            g.geometry(), [&](std::size_t i) { return static_cast<std::uint8_t>(g.state(i)); });
                    },
                    "Cell states as uint8 (height, width), row 0 = bottom: 0 free, 1 occupied, 2 unknown.")
                .def(
                    "log_odds",
                    [](const OccupancyGrid &g) {
                        const GridGeometry &geo = g.geometry();
                        return gridArray<float>(geo, [&](std::size_t i) { return g.logOddsAt(geo.fromLinear(i)); });
                    },
                    "Log-odds as float32 (height, width), row 0 = bottom.");
        }

        void initMapIO(py::module_ &m)
        {
            py::enum_<MapMode>(m, "MapMode")
                .value("Trinary", MapMode::Trinary)
                .value("Scale", MapMode::Scale)
                .value("Raw", MapMode::Raw);

            py::class_<MapMetadata>(m, "MapMetadata")
                .def(py::init<>())
                .def_readwrite("image", &MapMetadata::image)
                .def_readwrite("resolution", &MapMetadata::resolution)
                .def_readwrite("origin_x", &MapMetadata::originX)
                .def_readwrite("origin_y", &MapMetadata::originY)
                .def_readwrite("origin_yaw", &MapMetadata::originYaw)
                .def_readwrite("negate", &MapMetadata::negate)
                .def_readwrite("occupied_thresh", &MapMetadata::occupiedThresh)
                .def_readwrite("free_thresh", &MapMetadata::freeThresh)
                .def_readwrite("mode", &MapMetadata::mode);

            py::class_<MapFile>(m, "MapFile")
                .def(py::init<>())
                .def_readwrite("geometry", &MapFile::geometry)
                .def_readwrite("meta", &MapFile::meta)
                .def_property(
                    "data",
                    [](const MapFile &f) {
                        if (f.data.size() != f.geometry.cellCount())
                            throw InvalidArgument("MapFile: data has " + std::to_string(f.data.size()) +
                                                  " values for " + std::to_string(f.geometry.cellCount()) + " cells");
                        return gridArray<std::int8_t>(f.geometry, [&](std::size_t i) { return f.data[i]; });
                    },
                    [](MapFile &f, const py::array_t<std::int8_t, py::array::c_style | py::array::forcecast> &a) {
                        checkGridShape(f.geometry, a, "MapFile.data");
                        f.data.assign(a.data(), a.data() + a.size());
                    },
                    "Cell values as int8 (height, width), row 0 = bottom: -1 unknown, 0 free, 100 occupied (copy; "
                    "set the geometry first).")
                .def("count", &MapFile::count, "state"_a);

            m.def("load_map", &loadMap, "yaml_path"_a, "Load a map_server YAML + image. Raises FileError.");
            m.def("save_map", &saveMap, "yaml_path"_a, "map"_a);

            py::enum_<PlaceType>(m, "PlaceType")
                .value("Room", PlaceType::Room)
                .value("Connection", PlaceType::Connection);

            py::class_<RegionInfo>(m, "RegionInfo")
                .def_readonly("id", &RegionInfo::id)
                .def_readonly("name", &RegionInfo::name)
                .def_readonly("type", &RegionInfo::type)
                .def("__repr__", [](const RegionInfo &r) {
                    return "RegionInfo(id=" + std::to_string(r.id) + ", name='" + r.name + "', type=" +
                           (r.type == PlaceType::Room ? "PlaceType.Room" : "PlaceType.Connection") + ")";
                });

            py::class_<LabelMap>(m, "LabelMap")
                .def(py::init<>())
                .def_readwrite("geometry", &LabelMap::geometry)
                .def_readwrite("regions", &LabelMap::regions)
                .def_property_readonly(
                    "cells",
                    [](const LabelMap &l) {
                        return gridArray<std::uint16_t>(l.geometry, [&](std::size_t i) { return l.cells[i]; });
                    },
                    "Region id per cell as uint16 (height, width), row 0 = bottom; 0 = none.");
        }

        void initDistanceField(py::module_ &m)
        {
            py::class_<DistanceField>(m, "_DistanceField")
                .def(py::init<const GridGeometry &, double>(), "geometry"_a, "max_distance"_a)
                .def(
                    "compute_from_grid",
                    [](DistanceField &f, const OccupancyGrid &grid) {
                        if (grid.geometry() != f.geometry())
                            throw InvalidArgument("compute_from_grid: the grid's geometry differs from the field's");
                        f.compute([&](const Index &c) { return grid.state(c) == CellState::Occupied; });
                    },
                    "grid"_a, "Distances to the grid's Occupied cells.")
                .def("distance", &DistanceField::distance, "cell"_a)
                .def("distance_at", &DistanceField::distanceAt, "position"_a)
                .def_property_readonly("max_distance", &DistanceField::maxDistance)
                .def_property_readonly("geometry", &DistanceField::geometry)
                .def(
                    "distances",
                    [](const DistanceField &f) {
                        const GridGeometry &geo = f.geometry();
                        return gridArray<double>(geo, [&](std::size_t i) { return f.distance(geo.fromLinear(i)); });
                    },
                    "Distances [m] as float64 (height, width), row 0 = bottom.");
        }

        void initRoadMap(py::module_ &m)
        {
            py::enum_<EdgeValidity>(m, "EdgeValidity")
                .value("Unchecked", EdgeValidity::Unchecked)
                .value("Valid", EdgeValidity::Valid)
                .value("Invalid", EdgeValidity::Invalid);

            py::class_<RoadMapParams>(m, "RoadMapParams")
                .def(py::init<>())
                .def_readwrite("min_vertex_distance", &RoadMapParams::minVertexDistance)
                .def_readwrite("max_edge_length", &RoadMapParams::maxEdgeLength)
                .def_readwrite("max_connection_attempts", &RoadMapParams::maxConnectionAttempts)
                .def_readwrite("beam_stride", &RoadMapParams::beamStride)
                .def_readwrite("bridge_radius", &RoadMapParams::bridgeRadius)
                .def_readwrite("max_bridges", &RoadMapParams::maxBridges)
                .def_readwrite("neighbour_radius", &RoadMapParams::neighbourRadius)
                .def_readwrite("max_neighbours", &RoadMapParams::maxNeighbours)
                .def("validate", &RoadMapParams::validate);

            py::class_<RoadMapPath>(m, "RoadMapPath")
                .def_readonly("vertices", &RoadMapPath::vertices)
                .def_readonly("cost", &RoadMapPath::cost)
                .def_readonly("repairs", &RoadMapPath::repairs)
                .def_readonly("searches", &RoadMapPath::searches)
                .def_readonly("edge_checks", &RoadMapPath::edgeChecks);

            py::class_<SegmentCheckerHandle>(m, "_SegmentChecker")
                .def(
                    "__call__",
                    [](const SegmentCheckerHandle &h, const Position &a, const Position &b) {
                        return !h.check || h.check(a, b);
                    },
                    "a"_a, "b"_a, "True when the segment a-b is collision-free.");

            // The checker refers to the grid and the field: keep both alive as long as the checker.
            m.def(
                "make_grid_segment_checker",
                [](const OccupancyGrid &grid, const DistanceField &field, double robotRadius) {
                    return SegmentCheckerHandle{makeGridSegmentChecker(grid, field, robotRadius)};
                },
                "grid"_a, "distance_field"_a, "robot_radius"_a, py::keep_alive<0, 1>(), py::keep_alive<0, 2>());

            py::class_<RoadMap>(m, "_RoadMap")
                .def(py::init<>())
                .def("vertex_count", &RoadMap::vertexCount)
                .def("edge_count", &RoadMap::edgeCount)
                .def("add_vertex", &RoadMap::addVertex, "position"_a)
                .def(
                    "add_edge",
                    [](RoadMap &r, std::size_t u, std::size_t v, EdgeValidity validity) { r.addEdge(u, v, validity); },
                    "u"_a, "v"_a, "validity"_a = EdgeValidity::Unchecked)
                .def("has_edge", &RoadMap::hasEdge, "u"_a, "v"_a)
                .def("neighbors", &RoadMap::neighbors, "v"_a)
                .def("nearest", &RoadMap::nearest, "position"_a)
                .def("component_count", &RoadMap::componentCount)
                .def(
                    "positions",
                    [](const RoadMap &r) {
                        const std::size_t n = r.vertexCount();
                        py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{2}});
                        auto a = out.mutable_unchecked<2>();
                        for (std::size_t i = 0; i < n; ++i)
                        {
                            const Position &p = r.vertex(i).position;
                            const auto k = static_cast<py::ssize_t>(i);
                            a(k, 0) = p.x();
                            a(k, 1) = p.y();
                        }
                        return out;
                    },
                    "Vertex positions [m] as float64 (n, 2).")
                .def(
                    "vertex_labels",
                    [](const RoadMap &r) {
                        const std::size_t n = r.vertexCount();
                        py::array_t<std::uint8_t> out(static_cast<py::ssize_t>(n));
                        auto *a = out.mutable_data();
                        for (std::size_t i = 0; i < n; ++i)
                            a[i] = static_cast<std::uint8_t>(r.vertex(i).label);
                        return out;
                    },
                    "Vertex labels as uint8 (n,): 0 room, 1 connection (PlaceType).")
                .def(
                    "vertex_room_ids",
                    [](const RoadMap &r) {
                        const std::size_t n = r.vertexCount();
                        py::array_t<std::int32_t> out(static_cast<py::ssize_t>(n));
                        auto *a = out.mutable_data();
                        for (std::size_t i = 0; i < n; ++i)
                            a[i] = r.vertex(i).roomId;
                        return out;
                    },
                    "Vertex region ids as int32 (n,); 0 = none yet.")
                .def(
                    "vertex_open",
                    [](const RoadMap &r) {
                        const std::size_t n = r.vertexCount();
                        py::array_t<bool> out(static_cast<py::ssize_t>(n));
                        auto *a = out.mutable_data();
                        for (std::size_t i = 0; i < n; ++i)
                            a[i] = r.vertex(i).open;
                        return out;
                    },
                    "Open flags (frontier detection) as bool (n,).")
                .def(
                    "vertex_gains",
                    [](const RoadMap &r) {
                        const std::size_t n = r.vertexCount();
                        py::array_t<double> out(static_cast<py::ssize_t>(n));
                        auto *a = out.mutable_data();
                        for (std::size_t i = 0; i < n; ++i)
                            a[i] = r.vertex(i).informationGain;
                        return out;
                    },
                    "Information gains as float64 (n,).")
                .def(
                    "edges",
                    [](const RoadMap &r) {
                        const auto edges = r.edges();
                        py::array_t<std::int64_t> out({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
                        auto a = out.mutable_unchecked<2>();
                        for (std::size_t i = 0; i < edges.size(); ++i)
                        {
                            const auto k = static_cast<py::ssize_t>(i);
                            a(k, 0) = static_cast<std::int64_t>(edges[i].first);
                            a(k, 1) = static_cast<std::int64_t>(edges[i].second);
                        }
                        return out;
                    },
                    "Edges as int64 (m, 2) vertex ids, u < v, sorted.")
                .def(
                    "find_path",
                    [](RoadMap &r, std::size_t start, std::size_t goal, const SegmentCheckerHandle *checker) {
                        static const SegmentChecker none;
                        return r.findPath(start, goal, checker ? checker->check : none);
                    },
                    "start"_a, "goal"_a, "checker"_a = nullptr, py::call_guard<py::gil_scoped_release>(),
                    "Lazy A* with edge validation by the checker (None: no checks). None when unreachable.")
                .def("dijkstra", &RoadMap::dijkstra, "start"_a, "goal"_a)
                .def("save", &RoadMap::save, "path"_a)
                .def_static("load", &RoadMap::load, "path"_a);
        }
    }  // namespace

    void initCore(py::module_ &m)
    {
        initExceptions(m);
        initTypes(m);
        initOccupancyGrid(m);
        initMapIO(m);
        initDistanceField(m);
        initRoadMap(m);
    }
}  // namespace srm::python
