/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OPTIMIZATION_NLOPT_PATH_OPTIMIZER_H
#define SRM_OPTIMIZATION_NLOPT_PATH_OPTIMIZER_H

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/ClassForward.h>

#include "srm/optimization/PathOptimizer.h"
#include "srm/optimization/PathReward.h"

namespace srm
{
    namespace optimization
    {
        /** \brief Parameters of NLoptPathOptimizer. */
        struct NLoptOptions
        {
            /** \brief Most objective evaluations, >= 1. */
            unsigned int maxEvaluations{1500};
            /** \brief COBYLA's initial trust-region radius, the first step of every coordinate [m], > 0. */
            double initialStep{0.5};
            /** \brief Stop when a step changes no coordinate by more than this [m], >= 0. */
            double xtolAbs{1e-3};
            /** \brief Stop when a step changes the objective by less than this, relative, >= 0. */
            double ftolRel{1e-6};
            /** \brief Largest turning angle at an interior via-point [rad], in [0, pi] (as CEMOptions). */
            double maxTurningAngle{2.356194490192345};
            /** \brief Spacing of the clearance samples along every segment for the collision constraints [m], >= 0;
                0 means half a cell of the reward's map. */
            double clearanceStep{0.0};
            /** \brief When > 0, the input is first subdivided (subdividePath()) so that no segment is longer [m]. */
            double maxSegmentLength{0.0};
            /** \brief How the objective is evaluated. Feasible points that improve on it are evaluated exactly, and
                only exact rewards decide what is returned. */
            Evaluation evaluation{Evaluation::Fast};
            /** \brief Optional: called for every evaluated point that satisfies the constraints. */
            CandidateObserver observer;

            /** \brief Check every field. @throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        OMPL_CLASS_FORWARD(NLoptPathOptimizer);

        /**
           @anchor gNLoptPathOptimizer
           @par Short description
           The NLopt baseline of CEMPathOptimizer: the same variables (the interior via-points of the input path,
           start and goal fixed), the same reward C(P) (PathReward) and the same constraints (PathConstraints),
           solved by NLopt's COBYLA (LN_COBYLA, Powell's Constrained Optimization BY Linear Approximations).

           Why COBYLA: the reward is a sum over discrete cells, piecewise constant in the via-points, so it has no
           useful gradient (gradient-based methods such as SLSQP or MMA would stall) and finite differences of it
           are noise; the constraints are nonlinear inequalities (length, turning, clearance), which COBYLA handles
           natively, whereas NLopt's other local derivative-free methods (BOBYQA, NEWUOA, Nelder-Mead, Sbplx) take
           bound constraints only and would need an augmented-Lagrangian or penalty wrapper.

           Constraints passed to COBYLA (each <= 0):
           - length: l(P) - l(P_hat) [m];
           - turning: theta_i - maxTurningAngle at every interior via-point [rad];
           - collisions: for every segment, minus the smallest clearance of the validity checker
             (StateValidityChecker::clearance(), e.g. GridValidityChecker: distance to the nearest obstacle minus
             the robot radius) at samples every clearanceStep along it [m]; when the checker computes no clearance,
             an invalid sample counts as -1 m and a valid one as +1 m instead;
           - bounds: the via-points stay inside the state space's bounds.
           COBYLA may visit infeasible points, and sampled clearance can miss a corner: every evaluated point is
           therefore also checked with PathConstraints (the motion validator), and only points that pass are
           candidates for the result. The best feasible point by the objective's evaluation is re-evaluated exactly
           whenever it improves; the path is replaced only by a candidate whose exact reward beats the input's.

           The termination condition is checked at every evaluation and stops NLopt (force_stop). COBYLA is
           deterministic: no seed.

           @par External documentation
           M. J. D. Powell, A direct search optimization method that models the objective and constraint functions
           by linear interpolation, in Advances in Optimization and Numerical Analysis, Kluwer, 1994, pp. 51-67.
           DOI: [10.1007/978-94-015-8330-5_4](https://doi.org/10.1007/978-94-015-8330-5_4)

           S. G. Johnson, The NLopt nonlinear-optimization package, https://github.com/stevengj/nlopt
        */
        class NLoptPathOptimizer : public PathOptimizer
        {
        public:
            /** \brief An optimizer for paths of \a si with the reward model \a reward.
                @throw InvalidArgument when \a si or \a reward is null, the options are invalid or the space is not
                planar. */
            NLoptPathOptimizer(ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward,
                               const NLoptOptions &options = NLoptOptions());

            /** \brief The options. */
            const NLoptOptions &options() const
            {
                return options_;
            }
            /** \brief Replace the options. @throw InvalidArgument when they are invalid. */
            void setOptions(const NLoptOptions &options);

        protected:
            double maxSegmentLength() const override
            {
                return options_.maxSegmentLength;
            }
            double maxTurningAngle() const override
            {
                return options_.maxTurningAngle;
            }
            /** PathOptimizationResult::iterations counts objective evaluations, samplesAccepted / samplesRejected the
                evaluated points that passed / failed PathConstraints, converged that NLopt met its xtol or ftol
                test. */
            bool search(const PathConstraints &constraints, const ompl::base::PlannerTerminationCondition &ptc,
                        PathOptimizationResult &r, std::vector<Position> &best) override;

        private:
            NLoptOptions options_;
        };
    }  // namespace optimization
}  // namespace srm

#endif
