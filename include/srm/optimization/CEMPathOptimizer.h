/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

#ifndef SRM_OPTIMIZATION_CEM_PATH_OPTIMIZER_H
#define SRM_OPTIMIZATION_CEM_PATH_OPTIMIZER_H

#include <cstdint>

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
        /** \brief Parameters of CEMPathOptimizer. */
        struct CEMOptions
        {
            /** \brief Accepted (constraint-satisfying) candidates drawn per iteration, >= 2. */
            unsigned int samplesPerIteration{64};
            /** \brief Draws allowed per iteration, as a multiple of samplesPerIteration, >= 1: an iteration ends with
                fewer accepted candidates when most draws violate a constraint. */
            unsigned int maxDrawsFactor{8};
            /** \brief rho: the elite set is the best ceil(rho * accepted) candidates (at least 2 when 2 were
                accepted), in (0, 1]. */
            double eliteFraction{0.1};
            /** \brief alpha: the refitted parameters are blended as alpha * fit + (1 - alpha) * previous, in (0, 1]. */
            double smoothing{0.7};
            /** \brief Maximum number of iterations, >= 1. */
            unsigned int iterations{30};
            /** \brief Least variance of each component along any direction [m^2], > 0: keeps the mixture from
                collapsing before the elites agree. */
            double varianceFloor{0.0025};
            /** \brief Standard deviation of every component at the start (isotropic) [m], > 0. */
            double initialStdDev{0.5};
            /** \brief Converged when every component's largest standard deviation is below this [m], >= 0. */
            double convergenceStdDev{0.06};
            /** \brief ... or when the best reward improved by less than convergenceTolerance (relative) for this many
                iterations in a row, >= 1. */
            unsigned int stallIterations{6};
            /** \brief Relative improvement of the best reward that counts as progress, >= 0. */
            double convergenceTolerance{1e-3};
            /** \brief Largest turning angle at an interior via-point [rad], in [0, pi]: the robot's motion limit
                (PathConstraints). The default, 3 pi / 4, forbids near U-turns; pi disables the limit. */
            double maxTurningAngle{2.356194490192345};
            /** \brief When > 0, the input is first subdivided (subdividePath()) so that no segment is longer [m]:
                more via-points, hence more mixture components, for sparse paths with long edges. */
            double maxSegmentLength{0.0};
            /** \brief Sweeps of the collision-checked relaxation that places the mixture's initial means, >= 0; 0 starts
                them at the input's via-points. A sweep moves every interior via-point halfway to the midpoint of its
                neighbours when the point and its two segments stay valid (each move shortens the path and flattens
                its turns). Sparse road-map paths zigzag and often violate the turning limit themselves: sampled
                around the input, nearly every candidate is then rejected (turning limit, or longer than l(P_hat),
                since isotropic noise lengthens a polyline). Started from the relaxed via-points (same count, one
                component each) the candidates have length to spare for information. The relaxed path is itself a
                candidate (accepted when it satisfies the constraints). Measured by bench_path_optimization (60
                road-map paths on the four test maps, lambda 0.2 /m): half the inputs exceed the turning limit; with
                0 sweeps CEM accepted no candidate at all on 17 of them and improved 43/60 inputs, with 30 sweeps it
                improves 60/60 and its median reward C goes from -25.9 to -54.9 bits (the shortest path: -40.2). */
            unsigned int relaxationSweeps{30};
            /** \brief How candidates are ranked. The best candidate of every iteration is then evaluated exactly,
                and only exact rewards decide what is returned. */
            Evaluation evaluation{Evaluation::Fast};
            /** \brief Seed of the optimizer's ompl::RNG (reset at every optimize() call). */
            std::uint_fast32_t seed{1};
            /** \brief Optional: called for every accepted candidate. */
            CandidateObserver observer;

            /** \brief Check every field. @throw InvalidArgument naming the field and its value. */
            void validate() const;
        };

        OMPL_CLASS_FORWARD(CEMPathOptimizer);

        /**
           @anchor gCEMPathOptimizer
           @par Short description
           Refines a sparse path P_hat (e.g. SRM's A* path) by the cross-entropy method into a path with a better
           reward C(P) = -I(P, t) exp(-lambda l(P)) (PathReward), subject to the constraints F of the paper
           (PathConstraints): collision-free through the SpaceInformation's validity checker and motion validator,
           a turning limit at the via-points, and l(P) <= l(P_hat).

           The path is parameterised by its interior via-points (start and goal stay fixed). The sampling density
           is a Gaussian mixture with one component per via-point of P_hat: a 2D Gaussian (mean, covariance) for
           each interior via-point, initially centred on it, or on its place on the input after a collision-checked
           relaxation (CEMOptions::relaxationSweeps, the default) that shortens the path and flattens its turns. Every iteration draws candidates (one point from each
           component), rejects those that violate a constraint, ranks the others by their reward, takes the best
           rho-quantile as elites, refits each component's mean and covariance to the elites (maximum likelihood,
           the paper's update of theta), blends with the previous parameters by the smoothing factor, and floors
           the covariance. It stops after the iteration limit, at convergence (CEMOptions) or when the termination
           condition fires (checked before every draw).

           Candidates are ranked by Evaluation::Fast by default; each iteration's best is evaluated exactly, and the
           path is replaced only by a candidate whose exact reward beats the input's: the result is never worse than
           the input and always satisfies the constraints when it differs from it.

           Constructed like ompl::geometric::PathSimplifier. OMPL's SimpleSetup never calls a custom simplifier
           (PathSimplifier has no virtual methods): run optimize() on the solution yourself (or in a Benchmark's
           post-run event). Not thread-safe.

           @par External documentation
           C. Wang, D. Zhu, T. Li, M. Q.-H. Meng, C. W. de Silva, SRM: An Efficient Framework for Autonomous
           Robotic Exploration in Indoor Environments, preprint, 2018 (Sec. IV-C).

           M. Kobilarov, Cross-entropy motion planning, The International Journal of Robotics Research 31(7),
           2012. DOI: [10.1177/0278364912444543](https://doi.org/10.1177/0278364912444543)
        */
        class CEMPathOptimizer : public PathOptimizer
        {
        public:
            /** \brief An optimizer for paths of \a si with the reward model \a reward.
                @throw InvalidArgument when \a si or \a reward is null, the options are invalid or the space is not
                planar. */
            CEMPathOptimizer(ompl::base::SpaceInformationPtr si, PathRewardConstPtr reward,
                             const CEMOptions &options = CEMOptions());

            /** \brief The options. */
            const CEMOptions &options() const
            {
                return options_;
            }
            /** \brief Replace the options. @throw InvalidArgument when they are invalid. */
            void setOptions(const CEMOptions &options);

        protected:
            double maxSegmentLength() const override
            {
                return options_.maxSegmentLength;
            }
            double maxTurningAngle() const override
            {
                return options_.maxTurningAngle;
            }
            bool search(const PathConstraints &constraints, const ompl::base::PlannerTerminationCondition &ptc,
                        PathOptimizationResult &r, std::vector<Position> &best) override;

        private:
            CEMOptions options_;
        };
    }  // namespace optimization
}  // namespace srm

#endif
