/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_EVALUATION_EXPLORATION_H
#define SRM_EVALUATION_EXPLORATION_H

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "srm/FrontierDetector.h"
#include "srm/OccupancyGrid.h"
#include "srm/RoadMap.h"
#include "srm/SemanticMap.h"
#include "srm/Types.h"
#include "srm/evaluation/ExplorationOptions.h"
#include "srm/evaluation/ExplorationResult.h"
#include "srm/evaluation/ExplorationStart.h"
#include "srm/evaluation/World.h"

namespace srm
{
    namespace evaluation
    {
        class MapCanvas;

        /** \brief An exploration of a simulated world (paper Sec. IV and V).
            @par Short description
            The loop sense -> update -> detect -> decide -> plan -> execute, whose parts are each a class of their own:
            - sense and update (ExplorationMaps): a laser scan into M_o, its distance field, G (Alg. 1) and M_s;
            - detect: the frontier clusters (FrontierDetector on M_o and G, the same for every strategy);
            - candidates (frontierCandidates()): every cluster of at least minClusterSize cells not given up
              (GoalBook) whose goal the planner backend finds (PlannerBackend::goalFor(): with the SRM planner, the
              road-map vertex seeing the cluster nearest to the robot on G; otherwise the cluster cell nearest to the
              robot on the grid where the robot fits), blacklisted goals dropped;
            - decide: the strategy (planners::ExplorationStrategy) chooses;
            - plan: the backend's path (PlannerBackend::plan(): SRM on G, the grid's shortest path, or an OMPL
              sampling planner), refined with CEM when optimizing;
            - execute (PathFollower): the robot turns in place at maxTurnRate and drives at maxSpeed, scanning every
              1 / scanRate s of travel. After every scan the remaining path is checked; the loop decides again when
              the path is done or blocked, the target no longer promises information, or (for the SRM strategy) a
              new room appears.
            When the planner offers no candidate, the grid offers them: at the planning clearance, then at the
            execution clearance ("grid-recovery"), then through cells not yet observed ("grid-unknown", the last
            resort for clusters reachable only that way: GridBackend::Clearance::ThroughUnknown).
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
                ReferenceTour.h). */
            const std::vector<std::uint8_t> &reachableCells() const;

        private:
            struct Impl;
            std::unique_ptr<Impl> impl_;
        };

        /** \brief Picture of a run's state: the partial map, G (vertices coloured by label: rooms blue, connections
            orange, unlabelled grey; closed vertices smaller), frontier clusters (red), the trajectory (green), the
            current path (magenta) and the robot. */
        MapCanvas renderExploration(const Exploration &exploration, int scale = 2);
    }  // namespace evaluation
}  // namespace srm

#endif
