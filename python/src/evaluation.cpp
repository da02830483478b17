/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of the evaluation library: embedded maps, world, simulated laser, scripted tour, tour recorder.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/MapSpec.h"
#include "srm/evaluation/ScriptedTour.h"
#include "srm/evaluation/Snapshot.h"
#include "srm/evaluation/World.h"

namespace srm::python
{
    using namespace pybind11::literals;
    using namespace srm::evaluation;

    namespace
    {
        void initMaps(py::module_ &m)
        {
            py::class_<RenderedMap>(m, "RenderedMap")
                .def_readonly("map", &RenderedMap::map)
                .def_readonly("labels", &RenderedMap::labels)
                .def_readonly("start", &RenderedMap::start)
                .def_readonly("name", &RenderedMap::name)
                .def_readonly("description", &RenderedMap::description)
                .def_readonly("footprint_area", &RenderedMap::footprintArea);

            m.def("embedded_map_names", &embeddedMapNames);
            m.def("is_embedded_map", &isEmbeddedMap, "name"_a);
            m.def("render_embedded_map", &renderEmbeddedMap, "name"_a, "resolution"_a = 0.05,
                  py::call_guard<py::gil_scoped_release>());
        }

        void initWorld(py::module_ &m)
        {
            py::class_<World>(m, "_World")
                .def(py::init<const MapFile &, std::optional<LabelMap>, std::string, std::optional<Pose2D>>(), "map"_a,
                     "labels"_a = py::none(), "name"_a = "", "start"_a = py::none())
                .def_static("load", &World::load, "map_yaml"_a, "labels_yaml"_a = "")
                .def_property_readonly("name", &World::name)
                .def_property_readonly("start", &World::start)
                .def_property_readonly("geometry", &World::geometry)
                .def_property_readonly("free_cell_count", &World::freeCellCount)
                .def_property_readonly("free_area", &World::freeArea)
                .def_property_readonly("known_area", &World::knownArea)
                .def("is_free", py::overload_cast<const Position &>(&World::isFree, py::const_), "position"_a)
                .def("clearance", &World::clearance, "position"_a)
                .def("disc_fits", &World::discFits, "center"_a, "radius"_a)
                .def("region_at", &World::regionAt, "position"_a)
                .def(
                    "obstacle_mask",
                    [](const World &w) {
                        const auto &mask = w.obstacleMask();
                        return gridArray<bool>(w.geometry(), [&](std::size_t i) { return mask[i] != 0; });
                    },
                    "Obstacle cells as bool (height, width), row 0 = bottom.");
        }

        void initLaser(py::module_ &m)
        {
            py::class_<LaserConfig>(m, "LaserConfig")
                .def(py::init([](double fov, int beams, double maxRange, double minRange, double noise) {
                         LaserConfig c;
                         c.fov = fov;
                         c.beams = beams;
                         c.maxRange = maxRange;
                         c.minRange = minRange;
                         c.rangeNoiseStdDev = noise;
                         return c;
                     }),
                     "fov"_a = LaserConfig().fov, "beams"_a = LaserConfig().beams,
                     "max_range"_a = LaserConfig().maxRange, "min_range"_a = LaserConfig().minRange,
                     "range_noise_std_dev"_a = LaserConfig().rangeNoiseStdDev)
                .def_readwrite("fov", &LaserConfig::fov)
                .def_readwrite("beams", &LaserConfig::beams)
                .def_readwrite("max_range", &LaserConfig::maxRange)
                .def_readwrite("min_range", &LaserConfig::minRange)
                .def_readwrite("range_noise_std_dev", &LaserConfig::rangeNoiseStdDev)
                .def("validate", &LaserConfig::validate);

            py::class_<Laser>(m, "_Laser")
                .def(py::init([](const LaserConfig &config, std::uint64_t seed) {
                         return Laser(config, static_cast<std::uint_fast32_t>(seed));
                     }),
                     "config"_a = LaserConfig(), "seed"_a = 1)
                .def_property_readonly("config", &Laser::config)
                .def("scan", &Laser::scan, "world"_a, "pose"_a)
                .def("cast_ray", &Laser::castRay, "world"_a, "origin"_a, "angle"_a);
        }

        void initTour(py::module_ &m)
        {
            py::class_<ScriptedTourOptions>(m, "ScriptedTourOptions")
                .def(py::init<>())
                .def_readwrite("robot_radius", &ScriptedTourOptions::robotRadius)
                .def_readwrite("scan_spacing", &ScriptedTourOptions::scanSpacing)
                .def_readwrite("lattice_spacing", &ScriptedTourOptions::latticeSpacing)
                .def_readwrite("use_labels", &ScriptedTourOptions::useLabels);

            // The tour copies what it needs from the world: no reference kept.
            py::class_<ScriptedTour>(m, "_ScriptedTour")
                .def(py::init<const World &, const ScriptedTourOptions &>(), "world"_a,
                     "options"_a = ScriptedTourOptions())
                .def(py::init<const World &, const Pose2D &, const ScriptedTourOptions &>(), "world"_a, "start"_a,
                     "options"_a = ScriptedTourOptions())
                .def(
                    "poses",
                    [](const ScriptedTour &t) {
                        const auto &poses = t.poses();
                        py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{3}});
                        auto a = out.mutable_unchecked<2>();
                        for (std::size_t i = 0; i < poses.size(); ++i)
                        {
                            const auto k = static_cast<py::ssize_t>(i);
                            a(k, 0) = poses[i].x;
                            a(k, 1) = poses[i].y;
                            a(k, 2) = poses[i].yaw;
                        }
                        return out;
                    },
                    "Poses (x, y, yaw) as float64 (k, 3), start first.")
                .def(
                    "path",
                    [](const ScriptedTour &t) {
                        const auto &path = t.path();
                        py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{2}});
                        auto a = out.mutable_unchecked<2>();
                        for (std::size_t i = 0; i < path.size(); ++i)
                        {
                            const auto k = static_cast<py::ssize_t>(i);
                            a(k, 0) = path[i].x();
                            a(k, 1) = path[i].y();
                        }
                        return out;
                    },
                    "The path polyline [m] as float64 (k, 2).")
                .def_property_readonly("length", &ScriptedTour::length)
                .def_property_readonly("world_name", &ScriptedTour::worldName)
                .def_property_readonly("uses_lattice", &ScriptedTour::usesLattice)
                .def("pose_count_at", &ScriptedTour::poseCountAt, "fraction"_a);

            py::class_<TourRecorderOptions>(m, "TourRecorderOptions")
                .def(py::init<>())
                .def_readwrite("laser", &TourRecorderOptions::laser)
                .def_readwrite("seed", &TourRecorderOptions::seed)
                .def_readwrite("sensor_model", &TourRecorderOptions::sensorModel)
                .def_readwrite("field_truncation", &TourRecorderOptions::fieldTruncation)
                .def_readwrite("robot_radius", &TourRecorderOptions::robotRadius)
                .def_readwrite("growth_margin", &TourRecorderOptions::growthMargin)
                .def_readwrite("road_map", &TourRecorderOptions::roadMap);

            // The recorder refers to the world: keep it alive as long as the recorder (keep_alive<1, 2>).
            py::class_<TourRecorder>(m, "_TourRecorder")
                .def(py::init<const World &, const ScriptedTour &, const TourRecorderOptions &>(), "world"_a,
                     "tour"_a, "options"_a = TourRecorderOptions(), py::keep_alive<1, 2>())
                .def("step", &TourRecorder::step, py::call_guard<py::gil_scoped_release>())
                .def("run_to", &TourRecorder::runTo, "fraction"_a, py::call_guard<py::gil_scoped_release>())
                .def("done", &TourRecorder::done)
                .def("steps_done", &TourRecorder::stepsDone)
                .def("fraction", &TourRecorder::fraction)
                .def("pose", &TourRecorder::pose)
                .def("grid", &TourRecorder::grid, py::return_value_policy::reference_internal)
                .def("field", &TourRecorder::field, py::return_value_policy::reference_internal)
                .def("road_map", py::overload_cast<>(&TourRecorder::roadMap),
                     py::return_value_policy::reference_internal)
                .def("tour", &TourRecorder::tour, py::return_value_policy::reference_internal)
                .def("last_scan", &TourRecorder::lastScan)
                .def(
                    "segment_checker",
                    [](const TourRecorder &r) { return SegmentCheckerHandle{r.segmentChecker()}; },
                    py::keep_alive<0, 1>(), "The growth's checker (partial map, Unknown free).");
        }
    }  // namespace

    void initEvaluation(py::module_ &m)
    {
        initMaps(m);
        initWorld(m);
        initLaser(m);
        initTour(m);
    }
}  // namespace srm::python
