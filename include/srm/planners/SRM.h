/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_SRM_H
#define SRM_PLANNERS_SRM_H

#include <atomic>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/util/ClassForward.h>
#include <ompl/util/RandomNumbers.h>

#include "srm/RoadMap.h"

namespace srm
{
    namespace planners
    {
        /// @cond IGNORE
        OMPL_CLASS_FORWARD(SRM);
        /// @endcond

        /**
           @anchor gSRM
           @par Short description
           SRM (Semantic Road Map) answers queries with A* on a sparse road map whose vertices are sampled
           inside sensor coverage (Alg. 1 of the paper): for every ray of a scan, a random point on
           [0, range of that ray] becomes a candidate vertex; it connects to the nearest vertex reachable by a
           collision-free straight motion, and is dropped when that vertex is nearer than a minimum distance.
           Edges are validated lazily: the edges of a found path that were never checked are checked with the
           problem's motion validator, invalid ones are deleted and the search repeats.

           The planner works in two ways:
           - **given a road map** (setRoadMap()), e.g. one built during an exploration: it answers queries on it,
             and clear() returns to that road map (ompl::tools::Benchmark calls clear() before every run);
           - **standalone** (no road map given): solve() grows a road map by Alg. 1 from *virtual scans*: from
             a road-map vertex it casts rays through the problem's motion validator, takes the free length of
             each ray as its range, and adds the candidates. This makes SRM comparable with any OMPL planner on
             static problems.

           Every collision check goes through the SpaceInformation (state validity checker and motion
           validator), never through a private view of the map, so that paths satisfy the application's own
           checker. States are read and written as (x, y) for RealVectorStateSpace (dimension >= 2) and
           SE2StateSpace (yaw ignored: road-map states get yaw 0, the start and goal states keep theirs).

           Edge costs are the optimization objective's motion costs (path length by default), on a given road map too
           (its costs are recomputed at setup() and clear(), RoadMap::setEdgeCost()); the objective must
           give non-negative costs. A* uses the Euclidean heuristic with the path-length objective, Dijkstra
           (heuristic 0) with any other.

           @par External documentation
           C. Wang, D. Zhu, T. Li, M. Q.-H. Meng, C. W. de Silva, SRM: An Efficient Framework for Autonomous
           Robotic Exploration in Indoor Environments, preprint, 2018.
        */
        class SRM : public ompl::base::Planner
        {
        public:
            /** \brief Constructor (standalone mode until setRoadMap() is called). */
            explicit SRM(const ompl::base::SpaceInformationPtr &si);
            ~SRM() override;

            /** \brief Answer queries on \a roadMap; clear() returns to it. Must be called before setup() or
                after clear(); an empty road map means standalone mode. */
            void setRoadMap(const RoadMap &roadMap);
            /** \brief Return to standalone mode (forget the given road map). */
            void clearGivenRoadMap();
            /** \brief True when a road map was given. */
            bool hasGivenRoadMap() const
            {
                return given_ != nullptr;
            }
            /** \brief The current road map (grown or given, with the query vertices and repairs applied). */
            const RoadMap &getRoadMap() const
            {
                return roadMap_;
            }

            /** \brief Length of the rays of a virtual scan [m]; 0 means a tenth of the space's maximum extent. */
            void setRange(double range)
            {
                range_ = range;
            }
            double getRange() const
            {
                return range_;
            }
            /** \brief Rays per virtual scan. */
            void setRaysPerScan(unsigned int rays)
            {
                raysPerScan_ = rays;
            }
            unsigned int getRaysPerScan() const
            {
                return raysPerScan_;
            }
            /** \brief Alg. 1's minimum distance between a candidate and the vertex it connects to [m]. */
            void setMinVertexDistance(double d)
            {
                params_.minVertexDistance = d;
            }
            double getMinVertexDistance() const
            {
                return params_.minVertexDistance;
            }
            /** \brief Nearest vertices tried per candidate before it is dropped. */
            void setMaxConnectionAttempts(unsigned int n)
            {
                params_.maxConnectionAttempts = static_cast<int>(n);
            }
            unsigned int getMaxConnectionAttempts() const
            {
                return static_cast<unsigned int>(params_.maxConnectionAttempts);
            }
            /** \brief Number of nearest road-map vertices a start or goal state tries to connect to (all valid
                ones among them are connected). */
            void setQueryConnections(unsigned int k)
            {
                queryConnections_ = k;
            }
            unsigned int getQueryConnections() const
            {
                return queryConnections_;
            }
            /** \brief Radius within which a vertex added by a virtual scan also connects to the nearest vertex of each
                other connected component (RoadMapParams::bridgeRadius) [m]; 0 turns bridging off (Alg. 1 exactly). */
            void setBridgeRadius(double r)
            {
                bridgeRadius_ = r;
            }
            double getBridgeRadius() const
            {
                return bridgeRadius_;
            }
            /** \brief Radius of the reconnection after lazy deletions (RoadMap::setReconnection()) [m]; 0 turns it off
                (the paper's rule: delete and search again). */
            void setReconnectRadius(double r)
            {
                reconnectRadius_ = r;
            }
            double getReconnectRadius() const
            {
                return reconnectRadius_;
            }
            /** \brief Whether solve() may grow the road map by virtual scans (always in standalone mode; with a
                given road map only when this is true). */
            void setGrowGivenRoadMap(bool grow)
            {
                growGiven_ = grow;
            }
            bool getGrowGivenRoadMap() const
            {
                return growGiven_;
            }

            /** \brief Edges found invalid and deleted by lazy validation since the last clear(). */
            std::size_t getRepairCount() const
            {
                return repairs_.load();
            }

            ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
            void clear() override;
            void clearQuery() override;
            void setup() override;
            void getPlannerData(ompl::base::PlannerData &data) const override;

        protected:
            /** \brief (x, y) of a state. */
            Position positionOf(const ompl::base::State *state) const;
            /** \brief Write (x, y) into a state (yaw 0 for SE2). */
            void setPosition(ompl::base::State *state, const Position &p) const;
            /** \brief Make the road map's edge costs the objective's motion costs (RoadMap::setEdgeCost()). */
            void applyObjective();
            /** \brief The state of a vertex (its own copy for start and goal vertices). */
            const ompl::base::State *vertexState(std::size_t v) const;
            /** \brief Add a start or goal state, connected to its nearest valid vertices; with \a mustConnect, only
                when at least one motion is valid. */
            std::optional<std::size_t> addQueryVertex(const ompl::base::State *state, bool mustConnect);
            /** \brief Connect \a state at \a position (vertex \a v, or a new vertex made only when a motion is valid)
                to up to queryConnections_ nearest vertices; returns the number of edges made. */
            std::size_t connectState(const ompl::base::State *state, const Position &position,
                                     std::optional<std::size_t> v);
            /** \brief One virtual scan of Alg. 1 from a road-map vertex. */
            void growOnce();
            bool checkSegment(const ompl::base::State *a, const ompl::base::State *b) const;
            void updateProgress();
            void freeQueryStates();
            void freePlannerDataStates() const;

            RoadMap roadMap_;
            std::unique_ptr<RoadMap> given_;
            ompl::base::OptimizationObjectivePtr opt_;
            RoadMapParams params_;
            double range_{0.0};
            double effectiveRange_{0.0};
            double bridgeRadius_{0.0};
            double reconnectRadius_{0.0};
            unsigned int raysPerScan_{36};
            unsigned int queryConnections_{5};
            bool growGiven_{false};

            // States of the start and goal vertices, by vertex id.
            std::map<std::size_t, ompl::base::State *> queryStates_;
            std::vector<std::size_t> startVertices_;
            std::vector<std::size_t> goalVertices_;
            // Goal states not connected to the road map yet.
            std::vector<ompl::base::State *> pendingGoals_;
            std::size_t lastConnected_{0};
            // Vertices in the order they await a virtual scan; then uniform random choice.
            std::size_t nextScanVertex_{0};

            mutable std::vector<ompl::base::State *> plannerDataStates_;
            mutable ompl::base::State *scratchA_{nullptr};
            mutable ompl::base::State *scratchB_{nullptr};
            ompl::RNG rng_;
            bool se2_{false};
            bool euclideanHeuristic_{true};

            std::atomic<std::size_t> vertexCount_{0};
            std::atomic<std::size_t> edgeCount_{0};
            std::atomic<std::size_t> repairs_{0};
            std::atomic<std::size_t> virtualScans_{0};
            std::atomic<std::size_t> searches_{0};
        };
    }  // namespace planners
}  // namespace srm

#endif
