/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_H
#define SRM_EVALUATION_EXPLORATION_H

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/SemanticMap.h"
#include "srm/Types.h"
#include "srm/evaluation/Laser.h"
#include "srm/evaluation/World.h"

namespace srm
{
    namespace evaluation
    {
        class MapCanvas;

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
            /** \brief Road-map growth (Alg. 1), with bridging (bridgeRadius 2 m) and neighbour edges (up to 4 within
                2.5 m) on: Alg. 1 alone grows a tree, whose paths detour through its branches and which lazy deletions
                of edges found blocked split for good, stranding the places beyond. */
            RoadMapParams roadMap = []
            {
                RoadMapParams p;
                p.bridgeRadius = 2.0;
                p.neighbourRadius = 2.5;
                p.maxNeighbours = 4;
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
            /** \brief lambda of the path reward and of the SRM strategy [1/m], >= 0. */
            double lambda{0.2};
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

        /** \brief One sample of the time series, taken after every scan. */
        struct ExplorationSample
        {
            double missionTime{0.0};  ///< [s]
            double travelTime{0.0};   ///< [s]
            double pathLength{0.0};   ///< executed so far [m]
            double entropy{0.0};      ///< H(M_o) [bits]
            double exploredArea{0.0}; ///< known cells (free or occupied) [m^2]
            double coverage{0.0};     ///< reachable free cells of the ground truth that are known (Free or Occupied) in M_o / reachable free cells
        };

        /** \brief One pose of the executed trajectory (at each scan and each path vertex). */
        struct TrajectoryPoint
        {
            double travelTime{0.0};
            Pose2D pose;
        };

        /** \brief One decision and its timings. */
        struct DecisionRecord
        {
            double missionTime{0.0};   ///< when it was taken [s]
            Position robot{0.0, 0.0};  ///< [m]
            Position goal{0.0, 0.0};   ///< [m]
            std::size_t candidates{0}; ///< candidates offered to the strategy
            std::size_t clusters{0};   ///< frontier clusters detected
            std::string reason;        ///< the strategy's reason
            bool planned{false};       ///< a path was found
            double plannedLength{0.0}; ///< [m], after optimization
            double detectionTime{0.0}; ///< frontier detection [s]
            double decisionTime{0.0};  ///< candidates and strategy, including its path optimizations [s]
            double planningTime{0.0};  ///< path planning [s]
            double optimizationTime{0.0}; ///< CEM on the chosen path [s]
        };

        /** \brief Final figures of a run (DESIGN.md section 5). */
        struct ExplorationMetrics
        {
            std::string strategy, planner, labeller, map;
            std::uint_fast32_t seed{0};
            bool optimize{false};
            double pathLength{0.0};     ///< executed [m]
            double travelTime{0.0};     ///< at the robot's speed and turn-rate limits [s]
            double computeTime{0.0};    ///< measured time of every decision [s]
            double missionTime{0.0};    ///< travel + compute (compute when countComputeTime) [s]
            double mappingTime{0.0};    ///< per-scan map, road-map and label updates, reported apart [s]
            double wallTime{0.0};       ///< the whole simulation [s]
            double coverage{0.0};       ///< final coverage in [0, 1]
            double finalEntropy{0.0};   ///< [bits]
            double exploredArea{0.0};   ///< [m^2]
            double reachableFreeArea{0.0}; ///< the coverage's denominator [m^2]
            std::size_t decisions{0};
            std::size_t replans{0};     ///< path abandoned because it was blocked, its target explored or a room appeared
            std::size_t replansBlocked{0}, replansExplored{0}, replansNewRoom{0};  ///< the three reasons
            std::size_t blacklisted{0};
            std::size_t planningFailures{0};
            std::size_t collisions{0};  ///< executed motions overlapping ground-truth obstacles (should be 0)
            std::size_t edgesInvalidated{0};  ///< road-map edges found blocked before decisions (srm planner)
            std::size_t clustersBlocked{0};   ///< frontier clusters given up: the robot reached its goal and scanned,
                                              ///< yet the goal still promised half its information (not observable)
            std::size_t scans{0};
            std::size_t roadMapVertices{0};
            bool finished{false};       ///< no reachable frontier cluster of the minimum size remains
            std::string stopReason;     ///< "explored", "time_limit", "decision_limit" or "stuck"
        };

        /** \brief Everything a run records. */
        struct ExplorationResult
        {
            ExplorationMetrics metrics;
            std::vector<ExplorationSample> timeSeries;
            std::vector<TrajectoryPoint> trajectory;
            std::vector<DecisionRecord> decisions;
        };

        /** \brief The default start of a world without one: the free cell nearest the centre of the largest
            connected region of cells where the robot fits (ties: lowest row, then column), yaw 0.
            \throw InvalidArgument when the robot fits nowhere. */
        Pose2D defaultStart(const World &world, double robotRadius);

        /** \brief The start of a run: ExplorationOptions::start, else the world's start, else defaultStart() for the
            radius the road map grows with (robot radius plus the clearance margins and one cell, so that planning and
            growth work from the first scan), or for the robot's own radius when nothing that wide fits. */
        Pose2D explorationStart(const World &world, const ExplorationOptions &options);

        /** \brief An exploration of a simulated world (paper Sec. IV and V).
            @par Short description
            Each decision: detect the frontier clusters (FrontierDetector on M_o and G), turn every cluster of at least
            minClusterSize cells into a candidate goal (with the SRM planner, the road-map vertex seeing the cluster
            nearest to the robot on G; otherwise the cluster cell nearest to the robot on the grid where the robot
            fits), drop blacklisted goals, let the strategy choose, plan a path (and refine it with CEM), and execute
            it: the robot turns in place at maxTurnRate and drives at maxSpeed, scanning every 1 / scanRate s of
            travel. After every scan M_o, its distance field, M_s and G are updated and the remaining path is checked;
            the loop decides again when the path is done or blocked, the target's cluster is explored (fewer than
            minClusterSize of its cells are still frontier cells), or (for the SRM strategy) a new room appears.
            A goal the planner cannot reach, or that keeps failing to make the map grow (maxAttempts), is
            blacklisted. The run ends when no candidate is left (finished), at the mission time or decision limit,
            or when stuckDecisions decisions in a row did not make the map grow.
            Runs are reproducible: equal worlds, options and seeds give equal trajectories (planners run a fixed
            number of iterations; only the measured times differ). */
        class Exploration
        {
        public:
            /** \brief Set up a run in \a world (which must outlive it) and take the first scan.
                \throw InvalidArgument for invalid options, an unknown strategy, planner or labeller, a ground-truth
                labeller on a world without labels, or a start outside the map or where the robot does not fit. */
            Exploration(const World &world, const ExplorationOptions &options);
            ~Exploration();
            Exploration(const Exploration &) = delete;
            Exploration &operator=(const Exploration &) = delete;

            /** \brief One decision and the execution of its path. \return false when the run has ended. */
            bool step();
            /** \brief step() until the end; \a onDecision (optional) is called after every decision. */
            const ExplorationResult &run(const std::function<void(const Exploration &)> &onDecision = {});
            /** \brief True when the run has ended. */
            bool done() const;

            /** \brief What was recorded so far (metrics are final once done()). */
            const ExplorationResult &result() const;
            const OccupancyGrid &grid() const;
            const RoadMap &roadMap() const;
            const SemanticMap &semanticMap() const;
            const Pose2D &pose() const;
            const World &world() const;
            const ExplorationOptions &options() const;
            /** \brief Frontier clusters of the last detection. */
            const FrontierResult &frontiers() const;
            /** \brief The path being followed (or last followed) [m]. */
            const std::vector<Position> &currentPath() const;
            /** \brief Reachable free cells of the ground truth, the coverage's denominator (reachableFreeCells(),
                Oracle.h). */
            const std::vector<std::uint8_t> &reachableCells() const;

        private:
            struct Impl;
            std::unique_ptr<Impl> impl_;
        };

        /** \brief Picture of a run's state: the partial map, G (vertices coloured by label: rooms blue, connections
            orange, unlabelled grey; closed vertices smaller), frontier clusters (red), the trajectory (green), the
            current path (magenta) and the robot. */
        MapCanvas renderExploration(const Exploration &exploration, int scale = 2);

        /** \brief Write metrics as JSON (keys: path_length_m, mission_time_s, travel_time_s, compute_time_s,
            mapping_time_s, wall_time_s, coverage, final_entropy_bits, explored_area_m2, reachable_free_area_m2,
            decisions, replans, blacklisted, planning_failures, collisions, scans, road_map_vertices, finished,
            stop_reason, strategy, planner, labeller, optimize, map, seed, oracle_path_length_m (when \a oracleLength
            is given), and per-decision timing summaries). Atomic (temporary file, then rename).
            \throw FileError naming the file. */
        void writeMetricsJson(const std::string &path, const ExplorationResult &result,
                              std::optional<double> oracleLength = {});
        /** \brief CSV: mission_time_s,travel_time_s,path_length_m,entropy_bits,explored_area_m2,coverage. Atomic. */
        void writeTimeSeriesCsv(const std::string &path, const ExplorationResult &result);
        /** \brief CSV: travel_time_s,x_m,y_m,yaw_rad. Atomic. */
        void writeTrajectoryCsv(const std::string &path, const ExplorationResult &result);
        /** \brief CSV of the decisions with their timings. Atomic. */
        void writeDecisionsCsv(const std::string &path, const ExplorationResult &result);

        /** \brief Number of trajectory motions that overlap ground-truth obstacles, checked independently every
            \a step metres with World::discFits(). */
        std::size_t countTrajectoryCollisions(const World &world, const std::vector<TrajectoryPoint> &trajectory,
                                              double radius, double step = 0.01);
    }  // namespace evaluation
}  // namespace srm

#endif
