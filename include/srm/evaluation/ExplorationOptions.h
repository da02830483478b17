/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_OPTIONS_H
#define SRM_EVALUATION_EXPLORATION_OPTIONS_H

#include <cstdint>
#include <optional>
#include <string>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/Types.h"
#include "srm/evaluation/Laser.h"

namespace srm
{
    namespace evaluation
    {
        /** \brief The simulated robot: a disc that turns in place and drives straight, scanning at a fixed rate. */
        struct RobotModel
        {
            /** \brief Radius of the disc [m], > 0. */
            double radius{0.2};
            /** \brief Linear speed [m/s], > 0. */
            double maxSpeed{0.5};
            /** \brief Turn rate [rad/s], > 0. */
            double maxTurnRate{1.0};
            /** \brief Laser scans per second of travel (turning included) [Hz], > 0. */
            double scanRate{2.0};
            /** \brief \throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        /** \brief Settings of an exploration run. Every default is documented at its field. */
        struct ExplorationOptions
        {
            /** \brief "srm", "nearest", "maxent" or "combined" (planners::createStrategy()). */
            std::string strategy{"srm"};
            /** \brief Path planner: "srm" (the SRM planner on the road map G, distances on G), "grid" (Dijkstra on
                the grid's known free cells where the robot fits, then shortcut by line of sight: the navfn-like
                planner of explore_lite's stack), or an OMPL planner on the occupancy grid ("rrtstar", "rrtconnect",
                "prmstar"; distances from the grid Dijkstra). Empty: the strategy's default ("srm" for srm,
                "grid" for nearest and maxent, "rrtstar" for combined). */
            std::string planner;
            /** \brief Refine paths with the CEM optimizer; nothing: the strategy's default (on for srm only). */
            std::optional<bool> optimize;
            /** \brief Seed of everything random (laser noise, road-map sampling, planners, CEM). */
            std::uint_fast32_t seed{1};
            /** \brief The robot. */
            RobotModel robot;
            /** \brief The laser (720 beams, 8 m, 1 cm noise by default). */
            LaserConfig laser;
            /** \brief Sensor model of the occupancy grid. */
            SensorModel sensorModel;
            /** \brief Frontier detector (the same for every strategy): the SRM detector with pruning by default. */
            FrontierMethod frontierMethod{FrontierMethod::Srm};
            /** \brief Frontier options; a cluster smaller than minClusterSize is no target. */
            FrontierOptions frontier;
            /** \brief Road-map growth (Alg. 1), with bridging (bridgeRadius 2 m) and neighbour edges (up to 12 within
                6 m) on: Alg. 1 alone grows a tree, whose paths detour through its branches and which lazy deletions
                of edges found blocked split for good, stranding the places beyond. The neighbour edges make
                distances on G close to the shortest paths, which is what the decisions rank goals by: nearest frontier
                on G drove 1.07 / 1.04 / 1.14 / 1.07 x nearest frontier on the grid on map1..map4 (medians of 10
                seeds) with up to 4 edges within 2.5 m, 0.94 / 1.02 / 1.04 / 1.02 x with these (issue 11). */
            RoadMapParams roadMap = []
            {
                RoadMapParams p;
                p.bridgeRadius = 2.0;
                p.neighbourRadius = 6.0;
                p.maxNeighbours = 12;
                return p;
            }();
            /** \brief Clearances. The motions the robot executes are checked on the partial map with the robot radius
                plus half a cell diagonal (the grid checkers measure to obstacle cell centres; this keeps the disc off
                the cells' squares, which is what the ground truth's World::discFits() checks). Planning adds
                planningMargin [m] to that (range noise thickens a wall by about a cell, which should not make the
                robot's place invalid: one cell at the default 0.05 m/cell), and the road map's growth growthMargin
                [m] more, both >= 0. At 0.05 m/cell that is 0.235 / 0.285 / 0.335 m for the 0.2 m robot; a 0.9 m door
                admits them. Coarser grids need the margins scaled to their cells, or doors close. */
            double planningMargin{0.05};
            double growthMargin{0.05};
            /** \brief "ground-truth" (the world's label layer), "geometric" (GeometricLabeller), or empty: the
                ground truth when the world has a label layer, else geometric. */
            std::string labeller;
            /** \brief Misclassification rate of the ground-truth labeller, in [0, 1]. */
            double misclassificationRate{0.0};
            /** \brief Wall-clock cap of one planning query [s], > 0. */
            double planningTime{1.0};
            /** \brief Iterations of the sampling-based OMPL planners per query (a fixed count makes runs
                reproducible; planningTime still caps them), >= 1. */
            unsigned int plannerIterations{2000};
            /** \brief CEM iterations per optimized path, >= 1, and samples per iteration, >= 2. */
            unsigned int cemIterations{12};
            unsigned int cemSamples{32};
            /** \brief Wall-clock cap of one path optimization [s], > 0. */
            double optimizationTime{0.5};
            /** \brief lambda of the path reward I exp(-lambda l) the CEM optimizer maximises [1/m], >= 0 (the paper's
                0.2). */
            double lambda{0.2};
            /** \brief lambda of the SRM strategy's Case 2 decision, I(P_opt) exp(-lambda l(P_opt)) [1/m], >= 0
                (SrmStrategyOptions::lambda). Apart from the optimizer's: at 0.2 a far corridor goal with much
                information beats a near one (a kilobit is worth 5 m), and the robot drives back and forth. */
            double decisionLambda{1.0};
            /** \brief A goal within this distance of a blacklisted goal is no candidate [m], >= 0. */
            double blacklistRadius{0.5};
            /** \brief A goal chosen this many times without the map growing by minClusterSize cells while going there
                is blacklisted, >= 1. */
            unsigned int maxAttempts{3};
            /** \brief Stop as stuck after this many executed decisions in a row without the map growing, >= 1 (a
                decision whose planning fails blacklists its goal and does not count). */
            unsigned int stuckDecisions{10};
            /** \brief Stop at this mission time [s], > 0. */
            double missionTimeLimit{3600.0};
            /** \brief Stop after this many decisions, >= 1. */
            unsigned int maxDecisions{2000};
            /** \brief Add the measured computation time of the decisions to the mission time (DESIGN.md section 5). */
            bool countComputeTime{true};
            /** \brief Start pose; nothing: the world's start, else defaultStart(). */
            std::optional<Pose2D> start;
            /** \brief \throw InvalidArgument naming the field and its value. */
            void validate() const;
        };
    }  // namespace evaluation
}  // namespace srm

#endif
