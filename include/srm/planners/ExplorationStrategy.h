/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_PLANNERS_EXPLORATION_STRATEGY_H
#define SRM_PLANNERS_EXPLORATION_STRATEGY_H

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "srm/LabelMap.h"
#include "srm/SemanticMap.h"
#include "srm/Types.h"

namespace srm
{
    namespace planners
    {
        /** \brief One place the robot could go next: a goal position that observes a frontier cluster. The
            exploration loop fills these in (evaluation::Exploration); strategies only rank them. */
        struct TargetCandidate
        {
            /** \brief Index of the frontier cluster in the detector's result. */
            std::size_t cluster{0};
            /** \brief Goal position of the robot [m] (a place where it fits, from which the cluster is seen). */
            Position position{0.0, 0.0};
            /** \brief The road-map vertex through which the goal is reached (the goal joins it by a straight motion),
                when the goal is measured on the road map. */
            std::optional<std::size_t> vertex;
            /** \brief Path distance from the robot to the goal [m] (on the road map or the grid, as the loop
                computes it), finite. */
            double distance{0.0};
            /** \brief Expected information at the goal [bits]: the entropy reduction of one scan there
                (OccupancyGrid::informationGain()). */
            double information{0.0};
            /** \brief Number of frontier cells of the cluster. */
            std::size_t frontierCells{0};
            /** \brief The cluster's semantic label, when the semantic map has one. */
            std::optional<PlaceLabel> label;
        };

        /** \brief Path information and length of the optimized path to a candidate, I(P_opt) [bits] and
            l(P_opt) [m] (the exploration loop plans and runs the CEM optimizer); nothing when no path exists. */
        struct PathEstimate
        {
            double information{0.0};
            double length{0.0};
        };

        /** \brief What a strategy decides from. */
        struct DecisionContext
        {
            /** \brief The robot's position [m]. */
            Position robot{0.0, 0.0};
            /** \brief Candidates (never empty when decide() is called; blacklisted ones already removed). */
            std::vector<TargetCandidate> candidates;
            /** \brief Travel distance between two candidates [m] (the loop's estimate, e.g. on the road map); when
                empty, the straight-line distance. Used by the SRM strategy's room ordering. */
            std::function<double(const TargetCandidate &, const TargetCandidate &)> distanceBetween;
            /** \brief Plans and optimizes the path to a candidate (SRM strategy, Case 2); when empty, the
                candidate's information and distance stand in for I(P_opt) and l(P_opt). */
            std::function<std::optional<PathEstimate>(const TargetCandidate &)> optimizedPath;
        };

        /** \brief A strategy's choice: the candidate's index in DecisionContext::candidates, and a short reason for
            logs ("room 3 (tsp 1/4)", "nearest", ...). */
        struct Decision
        {
            std::size_t index{0};
            std::string reason;
        };

        /** \brief The next-best-target decision of an exploration (paper Sec. IV-D and its baselines), one
            interface. A strategy ranks the candidates the loop gives it; reachability, blacklisting and
            planning are the loop's, the same for every strategy. */
        class ExplorationStrategy
        {
        public:
            virtual ~ExplorationStrategy();
            /** \brief Choose one candidate. \throw InvalidArgument when there is none. */
            virtual Decision decide(const DecisionContext &context) = 0;
            /** \brief Short name: "srm", "nearest", "maxent" or "combined". */
            virtual std::string name() const = 0;
            /** \brief True when the loop should decide again as soon as a new room appears (the SRM strategy's
                Case 1 replans then). */
            virtual bool replanOnNewRoom() const
            {
                return false;
            }
            /** \brief Forget the state kept between decisions (a new exploration). */
            virtual void reset()
            {
            }
            /** \brief The planner the strategy plans with by default (ExplorationOptions::planner): "srm" for srm,
                "grid" for nearest and maxent, "rrtstar" for combined. */
            virtual std::string defaultPlanner() const
            {
                return "srm";
            }
            /** \brief Whether the strategy's paths are refined by the CEM optimizer by default. */
            virtual bool defaultOptimize() const
            {
                return false;
            }
        };

        /** \brief Nearest frontier (Yamauchi 1997): the candidate with the shortest path distance (ties: more
            frontier cells). */
        class NearestFrontierStrategy final : public ExplorationStrategy
        {
        public:
            Decision decide(const DecisionContext &context) override;
            std::string name() const override
            {
                return "nearest";
            }
            /** \brief "grid": shortest paths on the grid, as explore_lite's navfn stack plans them. */
            std::string defaultPlanner() const override
            {
                return "grid";
            }
        };

        /** \brief Max entropy: the candidate with the largest expected information (ties: the nearer one). */
        class MaxEntropyStrategy final : public ExplorationStrategy
        {
        public:
            Decision decide(const DecisionContext &context) override;
            std::string name() const override
            {
                return "maxent";
            }
            /** \brief "grid", as the nearest-frontier baseline. */
            std::string defaultPlanner() const override
            {
                return "grid";
            }
        };

        /** \brief Settings of the combined strategy. */
        struct CombinedOptions
        {
            /** \brief gamma_1, weight of the information [1/bit], >= 0. The default, 3 per m^2 of unknown space at
                one bit per cell and 0.05 m cells (3 / 400 per bit), follows rrt_exploration's revenue
                3 I - distance with I an area in m^2. */
            double gamma1{3.0 / 400.0};
            /** \brief gamma_2, weight of the path cost [1/m], >= 0. */
            double gamma2{1.0};
            /** \brief \throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        /** \brief The combined method: maximise gamma_1 I - gamma_2 cost (cost = path distance); planned with
            OMPL's RRTstar on the occupancy grid by default, as in the paper. */
        class CombinedStrategy final : public ExplorationStrategy
        {
        public:
            explicit CombinedStrategy(const CombinedOptions &options = CombinedOptions());
            Decision decide(const DecisionContext &context) override;
            std::string name() const override
            {
                return "combined";
            }
            std::string defaultPlanner() const override
            {
                return "rrtstar";
            }

        private:
            CombinedOptions options_;
        };

        /** \brief Settings of the SRM strategy. */
        struct SrmStrategyOptions
        {
            /** \brief lambda of the path reward I exp(-lambda l) of Case 2 [1/m], >= 0 (PathRewardOptions::lambda). */
            double lambda{0.2};
            /** \brief Case 2: how many candidates, best first by information exp(-lambda distance), get an optimized
                path (DecisionContext::optimizedPath) before the best reward is taken, >= 1. */
            unsigned int optimizedCandidates{3};
            /** \brief Case 1 counts a room as one with frontiers only when one of its candidates promises at least this
                much information [bits], >= 0; below it a room's slivers compete in Case 2 by information and distance.
                0 (default) is the paper's rule. (Measured on the four test maps: 100 bits made paths longer, as
                Case 2's I exp(-lambda l) then sends the robot to far informative places.) */
            double minRoomInformation{0.0};
            /** \brief \throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        /** \brief The paper's hierarchical decision (Sec. IV-D).
            Case 1, some candidates lie in rooms (label Room) and promise at least minRoomInformation: those rooms are
            visited in an order that
            minimises travel: a TSP path over one target per room (the room's nearest candidate), starting at the
            robot, by nearest neighbour and 2-opt (tspOrder()), with the robot-to-room distances the candidates'
            path distances and the room-to-room distances DecisionContext::distanceBetween. The order is kept
            between decisions and solved again only when the room being visited has no frontier left (the paper's
            rule); meanwhile rooms finished elsewhere leave it and new rooms are inserted where they lengthen the tour
            least, behind the current one. A new room does not abort the path being followed (replanOnNewRoom() is
            false). The target is the current room's nearest candidate.
            Case 2, otherwise (only connections, unlabelled places or room slivers have frontiers): the candidate
            maximising
            I(P_opt) exp(-lambda l(P_opt)) among the optimizedCandidates best by information exp(-lambda distance)
            (candidates without an optimized path are skipped; when none has one, the best by information
            exp(-lambda distance)).
            Paths are planned on the road map with the SRM planner and refined by CEM (the loop's defaults). */
        class SrmStrategy final : public ExplorationStrategy
        {
        public:
            explicit SrmStrategy(const SrmStrategyOptions &options = SrmStrategyOptions());
            Decision decide(const DecisionContext &context) override;
            std::string name() const override
            {
                return "srm";
            }
            void reset() override;
            bool defaultOptimize() const override
            {
                return true;
            }
            /** \brief The room order of the last Case 1 decision (region ids, current room first). */
            const std::vector<int> &roomOrder() const
            {
                return order_;
            }
            /** \brief True when the last decision was Case 1. */
            bool lastWasRoomCase() const
            {
                return lastRoomCase_;
            }

        private:
            SrmStrategyOptions options_;
            std::vector<int> order_;
            bool lastRoomCase_{false};
        };

        /** \brief Order of an open TSP path that starts at a fixed node: node 0 is the start, nodes 1..n-1 the
            places to visit; \a distance(i, j) is symmetric, finite and >= 0. Nearest neighbour from node 0, then
            2-opt moves (segment reversals not touching node 0) until none shortens the path. Returns a permutation
            of 0..n-1 beginning with 0. Exact for n <= 3. */
        std::vector<std::size_t> tspOrder(std::size_t n, const std::function<double(std::size_t, std::size_t)> &distance);

        /** \brief Length of an open path visiting \a order with \a distance. */
        double tourLength(const std::vector<std::size_t> &order,
                          const std::function<double(std::size_t, std::size_t)> &distance);

        /** \brief The strategies by name: "srm", "nearest", "maxent" or "combined" (default options).
            \throw InvalidArgument naming the unknown name and listing the known ones. */
        std::unique_ptr<ExplorationStrategy> createStrategy(const std::string &name);

        /** \brief The names createStrategy() knows. */
        std::vector<std::string> strategyNames();
    }  // namespace planners
}  // namespace srm

#endif
