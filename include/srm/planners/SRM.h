/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_SRM_H
#define SRM_PLANNERS_SRM_H

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include <ompl/base/Planner.h>
#include <ompl/util/ClassForward.h>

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
           problem's motion validator, invalid ones are deleted (and, with a reconnection radius, the road map is
           rejoined locally around them) and the search repeats. A start or goal state joins its nearest vertex by
           a checked motion and its next nearest by lazy edges; each start also gets the straight motion to each
           goal when it is free.

           The planner works in three ways:
           - **given a road map** (setRoadMap()), e.g. one built during an exploration: it answers queries on a copy
             of it. Every change a query makes (start and goal vertices, lazy deletions, edges found valid, growth)
             is recorded, and clear() undoes exactly those changes, in time proportional to them: every run of
             ompl::tools::Benchmark (which calls clear() before each) starts from the given road map.
           - **borrowing a road map** (useRoadMap()), e.g. the exploration's road map G, which keeps growing between
             queries: nothing is copied per query. The planner mirrors G once, then applies only G's changes (its
             change journal, RoadMap::changesSince()) at each clear() or solve(), and commitToRoadMap() writes what a
             query learnt into G; both cost O(changes), not O(|G|). A query on a borrowed G behaves exactly as on a
             copy (setRoadMap(G), solve(), G = getRoadMap()).
           - **standalone** (no road map given): solve() grows a road map by Alg. 1 from *virtual scans* from both
             ends of the query: the start and goal states are roots of two trees; a virtual scan from a vertex casts
             rays through the problem's motion validator and draws each candidate uniformly on the free part of its
             ray. A candidate connects to its nearest vertex with a free motion and is dropped when that vertex is
             nearer than the minimum distance, unless that vertex belongs to the other tree: then it is kept as the
             bridge that joins the trees. Every new vertex also tries one motion to the nearest vertex of the other
             tree. The smaller tree grows first; in each tree the vertex nearest the other tree's root is scanned first
             (greedy best-first growth), its first scan covering the half plane towards that root. A tree whose every
             vertex was scanned while the trees do not meet scans again with twice the rays (up to 16 times), then
             with half the minimum distance, so that a narrow passage cannot stop the growth for good.

           The planner follows OMPL's planner contract: setProblemDefinition() clears the query; solve() takes new
           start and goal states through the planner's input states on every call; a goal that changed is never
           answered with the old goal's vertices (an exact solution always ends in a state that satisfies the
           current goal); PlannerData states are the planner's own and stay valid until clear(); clear(),
           clearQuery() and solve() may be called in any order and any number of times; the termination condition
           is checked inside every loop (searches, lazy repair, growth, connection of the query states).

           Costs go through the problem's optimization objective only (path length when it has none): edge costs
           are motionCost() (computed when a search first needs them), path costs combineCosts(), comparisons
           isCostBetterThan(), and the search's heuristic motionCostHeuristic() to the goal vertices, which OMPL
           requires to be admissible: the search is then A* and returns a best path of the road map for the
           objective (objectives that keep the default heuristic, identityCost(), make it Dijkstra; set
           "heuristic" to false for an objective whose heuristic is not admissible). Any objective whose
           combineCosts() never makes a cost better (path length, state-cost integrals, max-min clearance, SRM's
           InformationObjective) gives optimal paths on the road map.

           When no exact path exists within the time, the approximate solution is, as PRM's, the path to the vertex
           nearest the goal (Goal::isSatisfied() distance) among all vertices connected to a start.

           Every collision check goes through the SpaceInformation (state validity checker and motion
           validator), so that paths satisfy the application's own checker. States are planar: (x, y) of a
           RealVectorStateSpace (dimension >= 2; further coordinates 0 in road-map states) or of an SE2StateSpace
           (road-map states get yaw 0; start and goal states keep theirs). Other spaces are refused by setup().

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

            /** \brief Answer queries on \a roadMap (copied); clear() returns to it. Calls clear(). An empty road map
                means standalone mode. Ends a borrowing (useRoadMap()). */
            void setRoadMap(const RoadMap &roadMap);
            /** \brief Answer queries on \a roadMap without copying it: the planner keeps a reference, and the caller
                keeps \a roadMap alive (and at the same address) until clearGivenRoadMap(), setRoadMap(), another
                useRoadMap() or the planner's destruction; the planner never changes it except in commitToRoadMap().

                The planner mirrors \a roadMap in its own graph (once, O(|V| + |E|), at the next setup(), clear() or
                solve()) and from then on follows it by its change journal: clear() undoes the query's changes and
                applies the road map's changes since the last synchronisation (vertices and edges added, edges removed
                or with a new validity; writes through RoadMap::edge() pointers included, see RoadMap), O(changes). A
                solve() on a road map that changed since (or after commitToRoadMap()) starts the query over, as after
                clear(). The road map replaced as a whole (assigned, cleared, loaded, setEdgeCost(),
                invalidateChecks()) is mirrored again in full. Edge costs come from the problem's objective and are
                computed again after every synchronisation (as after setRoadMap()).

                Calling it again with the same road map costs only its changes. Calls clear(). While the road map has
                no vertex, queries grow a road map as in standalone mode. */
            void useRoadMap(RoadMap &roadMap);
            /** \brief Write what the queries since the last clear() learnt into the borrowed road map, O(changes),
                in the order getRoadMap() applies them: the vertices they added (the start and goal vertices only
                with \a queryVertices; the others, e.g. of growth, always) with the next ids, the road map's edges
                found invalid (removed) or valid, and the new live edges between written vertices (reconnections,
                connections of the query vertices, growth) with the road map's default costs. With \a queryVertices,
                the road map is afterwards exactly what setRoadMap(G); solve(); G = getRoadMap(); would make of it
                (same vertex ids, edges, validities, costs and neighbour order).

                Not automatic: without it, the next clear() forgets the query's findings. Once committed, the
                changes belong to the road map: a second call returns 0, getRoadMap() returns a copy of the road map,
                and the planner's states (PlannerData) stay valid until the next clear() or solve(), which start
                from the road map. \return the changes written.
                \throw ompl::Exception when no road map is borrowed, or it was replaced as a whole since the query. */
            std::size_t commitToRoadMap(bool queryVertices);
            /** \brief Return to standalone mode (forget the given or borrowed road map). Calls clear(). */
            void clearGivenRoadMap();
            /** \brief True when a road map was given (setRoadMap()) or is borrowed (useRoadMap()). */
            bool hasGivenRoadMap() const;
            /** \brief True when a road map is borrowed (useRoadMap()). */
            bool isRoadMapBorrowed() const;
            /** \brief The current road map as a srm::RoadMap: the given (or borrowed) one with its vertex attributes,
                and the changes of the queries since the last clear() (new vertices and edges, deletions, edges found
                valid) unless they were committed. Edge costs are lengths (or the given road map's edge cost
                function). Built on each call, O(|V| + |E|). */
            RoadMap getRoadMap() const;

            /** \brief Seed the planner's own generator (sampling of the growth), for runs that repeat exactly; by
                default it takes a seed from OMPL's process-wide sequence (ompl::RNG). */
            void setLocalSeed(std::uint_fast32_t seed);

            /** \brief Length of the rays of a virtual scan [m]; 0 (default) means a fifth of the space's maximum
                extent (RRTConnect's default range). */
            void setRange(double range);
            double getRange() const;
            /** \brief Rays per virtual scan (default 8). */
            void setRaysPerScan(unsigned int rays);
            unsigned int getRaysPerScan() const;
            /** \brief Alg. 1's minimum distance between a candidate and the vertex it connects to [m]; 0 (default)
                means a fifth of the range. */
            void setMinVertexDistance(double d);
            double getMinVertexDistance() const;
            /** \brief Nearest vertices tried per candidate before it is connected to the scan's origin (whose motion
                is known to be free). */
            void setMaxConnectionAttempts(unsigned int n);
            unsigned int getMaxConnectionAttempts() const;
            /** \brief Number of road-map vertices a start or goal state connects to (default 5): the nearest one
                with a free motion (checked), and the next ones by unchecked edges that the searches validate lazily.
                Each start also gets the straight motion to each goal when it is free. */
            void setQueryConnections(unsigned int k);
            unsigned int getQueryConnections() const;
            /** \brief Radius within which a vertex added by a virtual scan also tries a motion to the nearest vertex
                of another connected component [m]; 0 (default) means unlimited. */
            void setBridgeRadius(double r);
            double getBridgeRadius() const;
            /** \brief Radius of the reconnection after a lazy deletion [m]: unless the deleted edge's ends are still
                joined by live edges inside the discs of this radius around them, the parts reached from either end
                inside the discs are joined by the shortest free motion between them (a split road map is rejoined,
                a long detour gets a short cut); 0 (default) turns it off (the paper's rule: delete and search
                again). */
            void setReconnectRadius(double r);
            double getReconnectRadius() const;
            /** \brief Whether solve() may grow a given road map by virtual scans (standalone mode always grows). */
            void setGrowGivenRoadMap(bool grow);
            bool getGrowGivenRoadMap() const;
            /** \brief Use the objective's motionCostHeuristic() (A*, default) or none (Dijkstra). */
            void setHeuristic(bool use);
            bool getHeuristic() const;

            /** \brief Edges found invalid and deleted by lazy validation since the last clear(). */
            std::size_t getRepairCount() const;
            /** \brief Virtual scans since the last clear(). */
            std::size_t getVirtualScanCount() const;
            /** \brief Searches (A* or Dijkstra runs) since the last clear(). */
            std::size_t getSearchCount() const;
            /** \brief Vertices of the current road map. */
            std::size_t getVertexCount() const;
            /** \brief Edges of the current road map (deleted ones not counted). */
            std::size_t getEdgeCount() const;
            /** \brief Changes recorded since the last clear() (what clear() undoes): added vertices, added edges and
                changed edges of the given road map. */
            std::size_t getChangeCount() const;

            void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;
            ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
            void clear() override;
            void clearQuery() override;
            void setup() override;
            void getPlannerData(ompl::base::PlannerData &data) const override;

        private:
            struct Impl;
            std::unique_ptr<Impl> impl_;

            std::atomic<std::size_t> vertexCount_{0};
            std::atomic<std::size_t> edgeCount_{0};
            std::atomic<std::size_t> repairs_{0};
            std::atomic<std::size_t> virtualScans_{0};
            std::atomic<std::size_t> searches_{0};
        };
    }  // namespace planners
}  // namespace srm

#endif
