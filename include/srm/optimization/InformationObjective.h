/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OPTIMIZATION_INFORMATION_OBJECTIVE_H
#define SRM_OPTIMIZATION_INFORMATION_OBJECTIVE_H

#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/ClassForward.h>

#include "srm/Types.h"
#include "srm/optimization/PathReward.h"
#include "srm/planners/GridValidityChecker.h"

namespace srm
{
    namespace optimization
    {
        /** \brief Parameters of InformationObjective. */
        struct InformationObjectiveOptions
        {
            /** \brief epsilon: the least cost of a metre of travel, in (0, 1] [1]. Also the factor of the admissible
                heuristic epsilon * distance, so a small epsilon makes A*'s and informed planners' heuristics weak. */
            double epsilon{0.05};
            /** \brief nu_0: the novelty density that divides the cost of a metre by e [bits/m], > 0; 0 means "derive
                it from a reference path" (the constructor taking one; the other one then throws). */
            double informationScale{0.0};
            /** \brief Step of the midpoint rule of the cost integral along a motion [m], > 0; 0 means the reward's
                lattice spacing (PathReward::latticeSpacing()), below which the fast scans do not change. */
            double integrationStep{0.0};
            /** \brief Directions of travel distinguished by the novelty cache, >= 4. */
            int directionBins{16};
            /** \brief The cost threshold (isSatisfied(c): c < threshold) [m], >= 0. Default 0: since every motion
                cost is >= epsilon * length > 0, no path satisfies it, and optimizing planners (RRT*, PRM*) keep
                improving until their termination condition instead of stopping at the first solution. */
            double costThreshold{0.0};

            /** \brief Check every field. @throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        OMPL_CLASS_FORWARD(InformationObjective);

        /**
           @anchor gInformationObjective
           @par Short description
           SRM's information-aware path cost for OMPL planners (RRT*, PRM*, SRM's A*): an additive, non-negative
           line integral of a cost per metre that falls where travelling reveals much,
           \f[ J(P) = \int_P w(x, u)\,ds, \qquad w(x, u) = \max\left(\epsilon,\; e^{-\nu(x, u)/\nu_0}\right), \f]
           where nu(x, u) is the *novelty density* of moving along direction u at x [bits/m]: the information of the
           scan at x that the scan Delta s behind (at x - Delta s u) does not reveal, divided by Delta s
           (PathReward::scanNovelty(), fast lattice cache, directions in directionBins bins, cached). A motion's
           cost is the midpoint rule of the integral over its straight segment in the plane, averaged over the two
           directions of travel so that costs are symmetric (undirected road maps, SRM's and PRM's, store one cost
           per edge), in metres: its length where moving reveals nothing, less where it reveals much, never below
           epsilon times it.
           motionCostHeuristic() is epsilon times the straight distance, and the cost-to-go epsilon times the
           distance to the goal state(s) minus the goal threshold; both are admissible, since w >= epsilon and no
           path is shorter than the straight line. The cost threshold is explicit
           (InformationObjectiveOptions::costThreshold).

           @par Relation to the exact reward C(P) = -I(P, t) exp(-lambda l(P))
           Ranking paths by C is ranking them by -log(-C) = lambda l - log I, which is not additive: I counts the
           union of the cells the scans reveal, so a scan's worth depends on the scans before it (the time
           dependence), and the log couples all motions. J is an additive stand-in built in two steps:
           - I is replaced by I^(P) = integral of nu along P (information()), the sum of what each step newly
             reveals over the step before it: for a path that does not turn back this approximates the union
             well (the sum of the scans' own information would count the overlap of consecutive scans, several
             times I);
           - log I^ is linearised around a reference path P_ref. A change that adds dl of length and dnu ds of
             novelty changes lambda l - log I^ by lambda dl - dnu ds / I^_ref; J changes by w (dl - dnu ds / nu_0)
             (since d log w = -dnu / nu_0). With nu_0 = lambda * I^(P_ref) (the constructor with a reference
             path) both trade one metre for the same information, everywhere along the path.
           So J orders paths near P_ref as C does, best when P_ref is representative of the candidates (a first
           solution of the planner rather than the straight line: with an uninformative reference nu_0 is small and
           every informative stretch saturates). It departs from C, and no additive, non-negative cost can do much
           better (DESIGN.md section 4), where:
           - a path turns back or lingers: the novelty of a return trip is counted again;
           - information comes in spikes (a short stretch that reveals a lot, e.g. passing an opening): J is
             linear in novelty where C is logarithmic in I, and w saturates, so such a stretch can at best become
             nearly free and never pay for the rest of the path; on a corridor whose only information lies behind
             three openings, J's ranking of 7 paths agrees with C's for 2 pairs in 3 only (Kendall tau 0.33);
           - paths shorter than 1/lambda, which C would lengthen for the same information density while J never
             rewards length.
           The unit test (RanksLikeTheExactReward) shows the agreement where information is spread along the
           routes: two equally long routes around a block, one along unexplored space, and five variants; J and C
           order all seven the same way (tau 1), which is not the order by length.
           Plan with J to get a sparse path P_hat that leans toward information; judge whole paths with PathReward
           (CEMPathOptimizer).

           Not thread-safe (the caches). Works with RealVectorStateSpace (dimension >= 2) and SE2StateSpace; costs
           use the (x, y) positions only.

           @par External documentation
           C. Wang, D. Zhu, T. Li, M. Q.-H. Meng, C. W. de Silva, SRM: An Efficient Framework for Autonomous
           Robotic Exploration in Indoor Environments, preprint, 2018 (Sec. IV-C).
        */
        class InformationObjective : public ompl::base::OptimizationObjective
        {
        public:
            /** \brief An objective with options.informationScale given.
                @throw InvalidArgument when \a reward is null, the options are invalid or informationScale is 0, or
                the space is not planar. */
            InformationObjective(const ompl::base::SpaceInformationPtr &si, PathRewardConstPtr reward,
                                 const InformationObjectiveOptions &options);

            /** \brief An objective whose nu_0, when options.informationScale is 0, is lambda * information() of
                \a referencePath (e.g. the straight line or a first path from start to goal).
                @throw InvalidArgument as the other constructor, or when that gives 0 (no information or
                lambda = 0). */
            InformationObjective(const ompl::base::SpaceInformationPtr &si, PathRewardConstPtr reward,
                                 const ompl::geometric::PathGeometric &referencePath,
                                 const InformationObjectiveOptions &options = InformationObjectiveOptions());

            /** \brief Identity: states have no cost. */
            ompl::base::Cost stateCost(const ompl::base::State *s) const override;

            /** \brief J of the straight motion s1 -> s2 [m], in [epsilon, 1] times its planar length. */
            ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;

            /** \brief epsilon * planar distance [m]: a lower bound on the cost of any path from s1 to s2. */
            ompl::base::Cost motionCostHeuristic(const ompl::base::State *s1,
                                                 const ompl::base::State *s2) const override;

            /** \brief nu(x, u): novelty density of moving along \a heading [rad] at \a position [bits/m]. */
            double noveltyDensity(const Position &position, double heading) const;

            /** \brief w(x, u), the cost of a metre of travel along \a heading [rad] at \a position, in
                [epsilon, 1]. */
            double costPerMetre(const Position &position, double heading) const;

            /** \brief J of the straight segment a -> b [m] (the mean of both directions' integrals: symmetric). */
            double segmentCost(const Position &a, const Position &b) const;

            /** \brief J of a polyline [m] (the sum of its segments' costs). */
            double pathCost(const std::vector<Position> &path) const;

            /** \brief I^(P): the integral of the novelty density along a polyline [bits], J's additive estimate of
                the information I(P, t). */
            double information(const std::vector<Position> &path) const;

            /** \brief nu_0 [bits/m]. */
            double informationScale() const
            {
                return scale_;
            }
            /** \brief epsilon [1]. */
            double epsilon() const
            {
                return options_.epsilon;
            }
            /** \brief The options (informationScale as given, 0 when derived). */
            const InformationObjectiveOptions &options() const
            {
                return options_;
            }
            /** \brief The reward model whose scans the cost uses. */
            const PathRewardConstPtr &reward() const
            {
                return reward_;
            }

        private:
            void init();
            /** \brief Midpoint-rule integral of f(novelty density) along a -> b, times the length. */
            template <class F>
            double integrate(const Position &a, const Position &b, F &&f) const;

            PathRewardConstPtr reward_;
            InformationObjectiveOptions options_;
            double scale_{0.0};
            double step_{0.0};
            planners::PlanarSpaceType type_{planners::PlanarSpaceType::RealVector};
            // Novelty density per (lattice cell, direction bin), NaN until computed; allocated at first use.
            mutable std::vector<float> novelty_;
        };
    }  // namespace optimization
}  // namespace srm

#endif
