/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/
// Bindings of one path query (evaluation/PathQuery.h): plan with SRM or an OMPL planner, refine with CEM.
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.h"
#include "field_names.h"
#include "srm/evaluation/PathQuery.h"

namespace srm::python
{
    using namespace pybind11::literals;
    using namespace srm::evaluation;

    void initPlanning(py::module_ &m)
    {
        const PathQueryOptions o0;
        py::class_<PathQueryOptions>(m, "PathQueryOptions", "Settings of plan_path().")
            .def(py::init(
                     [](const std::string &planner, double robotRadius, double margin, double planningTime,
                        unsigned int iterations, std::uint_fast32_t seed, bool optimize, double lambda,
                        unsigned int cemIterations, unsigned int cemSamples, double optimizationTime)
                     {
                         PathQueryOptions o;
                         o.planner = planner;
                         o.robotRadius = robotRadius;
                         o.margin = margin;
                         o.planningTime = planningTime;
                         o.iterations = iterations;
                         o.seed = seed;
                         o.optimize = optimize;
                         o.lambda = lambda;
                         o.cemIterations = cemIterations;
                         o.cemSamples = cemSamples;
                         o.optimizationTime = optimizationTime;
                         return o;
                     }),
                 py::kw_only(), "planner"_a = o0.planner, "robot_radius"_a = o0.robotRadius, "margin"_a = o0.margin,
                 "planning_time"_a = o0.planningTime, "iterations"_a = o0.iterations, "seed"_a = o0.seed,
                 "optimize"_a = o0.optimize, "lambda_"_a = o0.lambda, "cem_iterations"_a = o0.cemIterations,
                 "cem_samples"_a = o0.cemSamples, "optimization_time"_a = o0.optimizationTime)
            .def_readwrite("planner", &PathQueryOptions::planner, "'srm', 'rrtstar', 'rrtconnect', 'rrt' or 'prmstar'.")
            .def_readwrite("robot_radius", &PathQueryOptions::robotRadius, "[m], > 0.")
            .def_readwrite("margin", &PathQueryOptions::margin, "Extra clearance [m], >= 0.")
            .def_readwrite("planning_time", &PathQueryOptions::planningTime, "Wall-clock cap [s], > 0.")
            .def_readwrite("iterations", &PathQueryOptions::iterations, "Termination checks of RRT*, RRTConnect, RRT.")
            .def_readwrite("seed", &PathQueryOptions::seed)
            .def_readwrite("optimize", &PathQueryOptions::optimize, "Refine the path with CEM.")
            .def_readwrite("lambda_", &PathQueryOptions::lambda, "CEM's reward I exp(-lambda l) [1/m], >= 0.")
            .def_readwrite("cem_iterations", &PathQueryOptions::cemIterations)
            .def_readwrite("cem_samples", &PathQueryOptions::cemSamples)
            .def_readwrite("optimization_time", &PathQueryOptions::optimizationTime, "Wall-clock cap of CEM [s].")
            .def(
                "validate", [](const PathQueryOptions &o) { withPythonFieldNames(false, [&] { o.validate(); }); },
                "Raise InvalidArgument (a ValueError) naming the first invalid field.");

        py::class_<PathQueryResult>(m, "PathQueryResult", "What plan_path() found.")
            .def_readonly("solved", &PathQueryResult::solved)
            .def_property_readonly(
                "path", [](const PathQueryResult &r) { return positionsArray(r.path); }, "(N, 2) [m], start to goal.")
            .def_readonly("length", &PathQueryResult::length, "[m]")
            .def_readonly("information_before", &PathQueryResult::informationBefore,
                          "With optimize: expected information along the planner's path [bits].")
            .def_readonly("information_after", &PathQueryResult::informationAfter,
                          "With optimize: along the refined path [bits].")
            .def_readonly("planning_time", &PathQueryResult::planningTime, "[s]")
            .def_readonly("optimization_time", &PathQueryResult::optimizationTime, "[s]");

        m.def(
            "plan_path",
            [](const OccupancyGrid &grid, const Position &start, const Position &goal, const PathQueryOptions &o)
            {
                return withPythonFieldNames(false, [&] { return planPath(grid, start, goal, o); });
            },
            "grid"_a, "start"_a, "goal"_a, "options"_a = PathQueryOptions());
    }
}  // namespace srm::python
